//! Header stamps given by a user: RFC 3339 (`2026-12-20T21:00:00Z`,
//! `2026-12-20T22:00:00.25+01:00`) or seconds since the Unix epoch (`1797800400`,
//! `1797800400.5`).

use std::time::{Duration, SystemTime, UNIX_EPOCH};

use super::messages::Time;

/// The most seconds a `builtin_interfaces/Time` holds (its `sec` is an `int32`).
const MAX_SECS: u64 = i32::MAX as u64;

/// Parses a stamp (see the [module docs](self)).
///
/// # Errors
/// A sentence naming `text` when it is neither form, or lies before 1970 or after 2038-01-19
/// (what a ROS 2 time holds).
pub fn parse_stamp(text: &str) -> Result<SystemTime, String> {
    let t = text.trim();
    let parsed = if t.contains('T') || t.contains('t') {
        rfc3339(t)
    } else {
        seconds(t)
    };
    let d = parsed.ok_or_else(|| {
        format!(
            "'{text}' is not a time: give RFC 3339 (2026-12-20T21:00:00Z) or seconds since 1970"
        )
    })?;
    if d.as_secs() > MAX_SECS {
        return Err(format!(
            "'{text}' is after 2038-01-19, past what a ROS 2 time holds"
        ));
    }
    Ok(UNIX_EPOCH + d)
}

/// A time as a ROS 2 `Time` (0 before 1970, the largest time after 2038-01-19).
pub fn ros_time(t: SystemTime) -> Time {
    let d = super::super::unix_time(t);
    match i32::try_from(d.as_secs()) {
        Ok(sec) => Time {
            sec,
            nanosec: d.subsec_nanos(),
        },
        Err(_) => Time {
            sec: i32::MAX,
            nanosec: 999_999_999,
        },
    }
}

fn seconds(t: &str) -> Option<Duration> {
    let (whole, frac) = t.split_once('.').unwrap_or((t, ""));
    if whole.is_empty() || !whole.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some(Duration::new(whole.parse().ok()?, nanos(frac)?))
}

/// Nanoseconds of a decimal fraction's digits (`"25"` → 250 000 000), at most 9 digits.
fn nanos(frac: &str) -> Option<u32> {
    if frac.len() > 9 || !frac.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let padded = format!("{frac:0<9}");
    padded.parse().ok()
}

fn number(s: &str, digits: usize) -> Option<u64> {
    (s.len() == digits && s.bytes().all(|b| b.is_ascii_digit()))
        .then(|| s.parse().ok())
        .flatten()
}

fn rfc3339(t: &str) -> Option<Duration> {
    let (date, rest) = t.split_at_checked(10)?;
    let rest = rest.strip_prefix(['T', 't'])?;
    let (y, m, d) = (
        number(date.get(0..4)?, 4)?,
        number(date.get(5..7)?, 2)?,
        number(date.get(8..10)?, 2)?,
    );
    if date.get(4..5)? != "-"
        || date.get(7..8)? != "-"
        || !(1..=12).contains(&m)
        || !(1..=31).contains(&d)
    {
        return None;
    }
    let (clock, offset) = split_offset(rest)?;
    let (hms, frac) = clock.split_once('.').unwrap_or((clock, ""));
    let parts: Vec<&str> = hms.split(':').collect();
    let [h, mi, s] = parts.as_slice() else {
        return None;
    };
    let (h, mi, s) = (number(h, 2)?, number(mi, 2)?, number(s, 2)?);
    if h > 23 || mi > 59 || s > 60 {
        return None;
    }
    let local = days_from_civil(y, m, d)? * 86_400 + h * 3600 + mi * 60 + s;
    let utc = i64::try_from(local).ok()? - offset;
    Some(Duration::new(u64::try_from(utc).ok()?, nanos(frac)?))
}

/// The clock and the offset east of UTC in seconds (`Z` is 0).
fn split_offset(rest: &str) -> Option<(&str, i64)> {
    if let Some(clock) = rest.strip_suffix(['Z', 'z']) {
        return Some((clock, 0));
    }
    let at = rest.rfind(['+', '-'])?;
    let (clock, off) = rest.split_at(at);
    let sign = if off.starts_with('-') { -1 } else { 1 };
    let (oh, om) = off.get(1..)?.split_once(':')?;
    let (oh, om) = (number(oh, 2)?, number(om, 2)?);
    Some((clock, sign * i64::try_from(oh * 3600 + om * 60).ok()?))
}

/// Days from 1970-01-01 to a proleptic Gregorian date on or after it.
fn days_from_civil(y: u64, m: u64, d: u64) -> Option<u64> {
    let y = if m <= 2 { y.checked_sub(1)? } else { y };
    let era = y / 400;
    let yoe = y % 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    (era * 146_097 + doe).checked_sub(719_468)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn secs(text: &str) -> f64 {
        parse_stamp(text)
            .unwrap()
            .duration_since(UNIX_EPOCH)
            .unwrap()
            .as_secs_f64()
    }

    #[test]
    fn both_forms_give_the_same_time() {
        assert_eq!(secs("1970-01-01T00:00:00Z"), 0.0);
        assert_eq!(secs("2000-02-29T01:01:01Z"), 951_786_061.0);
        assert_eq!(secs("951786061"), 951_786_061.0);
        assert_eq!(secs("2000-02-29T02:01:01.5+01:00"), 951_786_061.5);
        assert_eq!(secs("2000-02-28T20:01:01-05:00"), 951_786_061.0);
        assert_eq!(secs("1.25"), 1.25);
    }

    #[test]
    fn other_text_is_refused_in_a_sentence() {
        for bad in [
            "",
            "yesterday",
            "-5",
            "2000-13-01T00:00:00Z",
            "2000-01-01T00:00Z",
            "1e9",
            "3000000000",
        ] {
            let e = parse_stamp(bad).unwrap_err();
            assert!(e.contains(&format!("'{bad}'")), "{e}");
        }
    }

    #[test]
    fn ros_times_split_seconds_and_nanoseconds() {
        let t = UNIX_EPOCH + Duration::new(12, 5);
        assert_eq!(
            ros_time(t),
            Time {
                sec: 12,
                nanosec: 5
            }
        );
        let far = UNIX_EPOCH + Duration::from_secs(1 << 40);
        assert_eq!(ros_time(far).sec, i32::MAX);
    }
}
