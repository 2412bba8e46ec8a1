//! Reading positions the way mariners write them.
//!
//! [`parse_position`] accepts latitude first, longitude second, in any of these forms:
//!
//! | form | example |
//! |---|---|
//! | decimal degrees, signed | `38.99,-76.37`, `38.99 -76.37`, `38.99, -76.37` |
//! | decimal degrees, hemispheres | `38.99N 76.37W`, `N38.99 W76.37` |
//! | degrees and minutes | `38°59.4'N 76°22.2'W`, `38 59.4 N, 76 22.2 W` |
//! | degrees, minutes and seconds | `38°59'24"N 76°22'12"W`, `38:59:24N 76:22:12W` |
//!
//! With hemisphere letters the order of the two halves does not matter (`76°22.2'W 38°59.4'N`
//! is read as the same position). Without them the first number is the latitude. Out-of-range
//! values (latitude beyond ±90°, longitude beyond ±180°, minutes or seconds of 60 or more) are
//! refused with a message that says which part is wrong.
//!
//! ```
//! let p = encroute::coords::parse_position("38°59.4'N 76°22.2'W").unwrap();
//! assert!((p.lat - 38.99).abs() < 1e-12 && (p.lon + 76.37).abs() < 1e-12);
//! ```

use std::fmt;

use encroute_s57::{BBox, LonLat};

/// How positions are written, for error messages and `--help`.
pub const POSITION_FORMS: &str =
    "LAT,LON in decimal degrees (38.99,-76.37) or degrees and minutes (38°59.4'N 76°22.2'W)";

/// A position that could not be read: the text given and what was wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseCoordError {
    input: String,
    reason: String,
}

impl ParseCoordError {
    fn new(input: &str, reason: impl Into<String>) -> Self {
        Self {
            input: input.to_owned(),
            reason: reason.into(),
        }
    }

    /// What was wrong, without the input and the hint.
    pub fn reason(&self) -> &str {
        &self.reason
    }
}

impl fmt::Display for ParseCoordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cannot read \"{}\" as a position: {}; write it as {POSITION_FORMS}",
            self.input, self.reason
        )
    }
}

impl std::error::Error for ParseCoordError {}

/// Which axis a half of a position names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    Lat,
    Lon,
}

impl Axis {
    fn name(self) -> &'static str {
        match self {
            Axis::Lat => "latitude",
            Axis::Lon => "longitude",
        }
    }

    fn limit(self) -> f64 {
        match self {
            Axis::Lat => 90.0,
            Axis::Lon => 180.0,
        }
    }
}

/// One half of a position: the angle and, when a hemisphere letter was given, its axis.
#[derive(Debug, Clone, Copy)]
struct Half {
    degrees: f64,
    axis: Option<Axis>,
}

/// Parses a position written latitude first (see the [module docs](self) for the forms).
///
/// # Errors
/// [`ParseCoordError`] naming the input and what was wrong: not two parts, a part that is not
/// a number or an angle, minutes or seconds of 60 or more, a sign together with a hemisphere
/// letter, two latitudes, or a value out of range.
pub fn parse_position(input: &str) -> Result<LonLat, ParseCoordError> {
    let text = input.trim();
    if text.is_empty() {
        return Err(ParseCoordError::new(input, "it is empty"));
    }
    let (a, b) = split_halves(text).map_err(|r| ParseCoordError::new(input, r))?;
    let a = parse_half(a).map_err(|r| ParseCoordError::new(input, r))?;
    let b = parse_half(b).map_err(|r| ParseCoordError::new(input, r))?;
    let (lat, lon) = match (a.axis, b.axis) {
        (Some(Axis::Lon), Some(Axis::Lat)) | (Some(Axis::Lon), None) | (None, Some(Axis::Lat)) => {
            (b, a)
        }
        (Some(x), Some(y)) if x == y => {
            return Err(ParseCoordError::new(
                input,
                format!("both parts are a {}", x.name()),
            ))
        }
        _ => (a, b),
    };
    for (half, axis) in [(lat, Axis::Lat), (lon, Axis::Lon)] {
        if !half.degrees.is_finite() || half.degrees.abs() > axis.limit() {
            return Err(ParseCoordError::new(
                input,
                format!(
                    "{} {} is out of range (−{lim}° to {lim}°)",
                    axis.name(),
                    half.degrees,
                    lim = axis.limit()
                ),
            ));
        }
    }
    Ok(LonLat::new(lon.degrees, lat.degrees))
}

/// Clap value parser for a position (same as [`parse_position`]).
///
/// # Errors
/// As [`parse_position`].
pub fn position_arg(input: &str) -> Result<LonLat, ParseCoordError> {
    parse_position(input)
}

fn is_hemisphere(c: char) -> bool {
    matches!(c.to_ascii_uppercase(), 'N' | 'S' | 'E' | 'W')
}

/// Splits a position into its latitude and longitude halves.
fn split_halves(text: &str) -> Result<(&str, &str), String> {
    // A comma always separates the halves (decimal commas are not accepted: "38,99" is
    // ambiguous with a pair of integers).
    let commas: Vec<usize> = text.match_indices(',').map(|(i, _)| i).collect();
    match commas.as_slice() {
        [i] => {
            let (a, b) = (text[..*i].trim(), text[i + 1..].trim());
            if a.is_empty() || b.is_empty() {
                return Err("one of the two parts around the comma is empty".into());
            }
            return Ok((a, b));
        }
        [] => {}
        _ => return Err("it has more than one comma".into()),
    }
    // Hemisphere letters: split right after the first one when it ends the first half
    // ("38°59.4'N 76°22.2'W"), or right before the second one when letters lead
    // ("N38°59.4' W76°22.2'").
    let letters: Vec<(usize, char)> = text
        .char_indices()
        .filter(|&(_, c)| is_hemisphere(c))
        .collect();
    if !letters.is_empty() {
        let leading = text.starts_with(is_hemisphere);
        let cut = match (leading, letters.first(), letters.get(1)) {
            (true, _, Some(&(i, _))) => i,
            (false, Some(&(i, c)), _) => i + c.len_utf8(),
            _ => return Err("only one part has a hemisphere letter".into()),
        };
        let (a, b) = (text[..cut].trim(), text[cut..].trim());
        if a.is_empty() || b.is_empty() {
            return Err("it needs two parts, a latitude and a longitude".into());
        }
        return Ok((a, b));
    }
    // Two signed angles separated by white space: each half may itself hold spaces only when
    // written with degree/minute marks, so split where a new number starts after a space that
    // follows a complete angle. The simple and unambiguous rule: exactly two space-separated
    // tokens.
    let tokens: Vec<&str> = text.split_whitespace().collect();
    match tokens.as_slice() {
        [a, b] => Ok((a, b)),
        [_] => Err("it needs two parts, a latitude and a longitude".into()),
        _ => Err("without hemisphere letters, separate latitude and longitude with a comma".into()),
    }
}

/// Parses one half: an optional sign or hemisphere letter and an angle in degrees, degrees and
/// minutes, or degrees, minutes and seconds.
fn parse_half(text: &str) -> Result<Half, String> {
    let mut s = text.trim();
    // "NaN" begins and ends with a hemisphere letter; it is not a number, say so.
    if s.trim_start_matches(['-', '−', '+'])
        .eq_ignore_ascii_case("nan")
    {
        return Err(format!("\"{text}\" is not a number"));
    }
    let mut hemisphere = None;
    if let Some(c) = s.chars().next().filter(|&c| is_hemisphere(c)) {
        hemisphere = Some(c.to_ascii_uppercase());
        s = s[c.len_utf8()..].trim_start();
    }
    if let Some(c) = s.chars().last().filter(|&c| is_hemisphere(c)) {
        if hemisphere.is_some() {
            return Err(format!("\"{text}\" has two hemisphere letters"));
        }
        hemisphere = Some(c.to_ascii_uppercase());
        s = s[..s.len() - c.len_utf8()].trim_end();
    }
    let mut negative = false;
    if let Some(rest) = s.strip_prefix(['-', '−', '+']) {
        negative = s.starts_with(['-', '−']);
        s = rest.trim_start();
        if hemisphere.is_some() {
            return Err(format!(
                "\"{text}\" has both a sign and a hemisphere letter; use one of them"
            ));
        }
    }
    // Components: numbers separated by marks (° º ˚ ' ′ ’ " ″ ” :) or white space. Letters are
    // never marks: every N, S, E, W is a hemisphere, so "38.41s" cannot be misread.
    let mut parts: Vec<&str> = Vec::new();
    for piece in s.split(|c: char| {
        c.is_whitespace()
            || matches!(
                c,
                '°' | 'º' | '˚' | '\'' | '"' | '′' | '″' | '’' | '”' | ':'
            )
    }) {
        if !piece.is_empty() {
            parts.push(piece);
        }
    }
    let number = |p: &str| -> Result<f64, String> {
        if !p.chars().all(|c| c.is_ascii_digit() || c == '.') {
            return Err(format!("\"{p}\" in \"{text}\" is not a number"));
        }
        p.parse::<f64>()
            .map_err(|_| format!("\"{p}\" in \"{text}\" is not a number"))
    };
    let (deg, min, sec) = match parts.as_slice() {
        [d] => (number(d)?, 0.0, 0.0),
        [d, m] => (number(d)?, number(m)?, 0.0),
        [d, m, s] => (number(d)?, number(m)?, number(s)?),
        [] => return Err(format!("\"{text}\" has no number")),
        _ => {
            return Err(format!(
                "\"{text}\" has more than degrees, minutes and seconds"
            ))
        }
    };
    if parts.len() > 1 && deg.fract() != 0.0 {
        return Err(format!(
            "\"{text}\" has fractional degrees followed by minutes"
        ));
    }
    if parts.len() > 2 && min.fract() != 0.0 {
        return Err(format!(
            "\"{text}\" has fractional minutes followed by seconds"
        ));
    }
    if min >= 60.0 {
        return Err(format!("minutes {min} in \"{text}\" must be below 60"));
    }
    if sec >= 60.0 {
        return Err(format!("seconds {sec} in \"{text}\" must be below 60"));
    }
    let mut degrees = deg + min / 60.0 + sec / 3600.0;
    let axis = match hemisphere {
        Some('N') => Some(Axis::Lat),
        Some('S') => {
            negative = true;
            Some(Axis::Lat)
        }
        Some('E') => Some(Axis::Lon),
        Some('W') => {
            negative = true;
            Some(Axis::Lon)
        }
        _ => None,
    };
    if negative {
        degrees = -degrees;
    }
    Ok(Half { degrees, axis })
}

/// Parses a box `S,W,N,E` in decimal degrees (south, west, north, east), as `--bbox` takes it.
///
/// # Errors
/// A message when there are not four numbers, a value is out of range, or south ≥ north or
/// west ≥ east.
pub fn parse_bbox(input: &str) -> Result<BBox, ParseBboxError> {
    let err = |reason: String| ParseBboxError {
        input: input.to_owned(),
        reason,
    };
    let values: Vec<&str> = input.split(',').map(str::trim).collect();
    let [s, w, n, e] = values.as_slice() else {
        return Err(err(format!("it has {} values, not 4", values.len())));
    };
    let num = |name: &str, v: &str, limit: f64| -> Result<f64, ParseBboxError> {
        let x: f64 = v
            .parse()
            .map_err(|_| err(format!("{name} \"{v}\" is not a number")))?;
        if !x.is_finite() || x.abs() > limit {
            return Err(err(format!(
                "{name} {x} is out of range (−{limit}° to {limit}°)"
            )));
        }
        Ok(x)
    };
    let (s, w, n, e) = (
        num("south", s, 90.0)?,
        num("west", w, 180.0)?,
        num("north", n, 90.0)?,
        num("east", e, 180.0)?,
    );
    if s >= n {
        return Err(err(format!("south {s} is not below north {n}")));
    }
    if w >= e {
        return Err(err(format!("west {w} is not below east {e}")));
    }
    Ok(BBox::new(w, s, e, n))
}

/// A `--bbox` that could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseBboxError {
    input: String,
    reason: String,
}

impl fmt::Display for ParseBboxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cannot read \"{}\" as a box: {}; write it as S,W,N,E in decimal degrees, e.g. 38.4,-76.6,39.0,-76.2",
            self.input, self.reason
        )
    }
}

impl std::error::Error for ParseBboxError {}

/// Formats a position as degrees and decimal minutes with hemispheres, e.g.
/// `38°59.400'N 076°22.200'W` (three decimals of a minute ≈ 2 m).
pub fn format_dm(p: LonLat) -> String {
    fn part(v: f64, pos: char, neg: char, width: usize) -> String {
        let h = if v < 0.0 { neg } else { pos };
        let total_thousandths = (v.abs() * 60_000.0).round() as u64;
        let deg = total_thousandths / 60_000;
        let min = (total_thousandths % 60_000) as f64 / 1000.0;
        format!("{deg:0width$}°{min:06.3}'{h}")
    }
    format!("{} {}", part(p.lat, 'N', 'S', 2), part(p.lon, 'E', 'W', 3))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(s: &str) -> (f64, f64) {
        let p = parse_position(s).unwrap_or_else(|e| panic!("{s}: {e}"));
        (p.lat, p.lon)
    }

    fn close(a: (f64, f64), b: (f64, f64)) -> bool {
        (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12
    }

    #[test]
    fn decimal_forms() {
        for s in [
            "38.99,-76.37",
            "38.99, -76.37",
            " 38.99 -76.37 ",
            "38.99N 76.37W",
            "N38.99 W76.37",
            "38.99 N, 76.37 W",
            "+38.99,−76.37",
            "76.37W 38.99N",
        ] {
            assert!(close(ok(s), (38.99, -76.37)), "{s} → {:?}", ok(s));
        }
        assert_eq!(ok("0,0"), (0.0, 0.0));
        assert_eq!(ok("-90,180"), (-90.0, 180.0));
        assert_eq!(ok("38.41S 76.349E"), (-38.41, 76.349));
    }

    #[test]
    fn degrees_minutes_and_seconds() {
        let want = (38.0 + 59.4 / 60.0, -(76.0 + 22.2 / 60.0));
        for s in [
            "38°59.4'N 76°22.2'W",
            "38°59.4′N 076°22.2′W",
            "38 59.4 N 76 22.2 W",
            "38 59.4N, 76 22.2W",
            "N 38°59.4' W 76°22.2'",
            "38:59.4N 76:22.2W",
            "38°59.4',-76°22.2'",
        ] {
            assert!(close(ok(s), want), "{s} → {:?}", ok(s));
        }
        let dms = (
            38.0 + 59.0 / 60.0 + 24.0 / 3600.0,
            -(76.0 + 22.0 / 60.0 + 12.0 / 3600.0),
        );
        for s in [
            "38°59'24\"N 76°22'12\"W",
            "38°59′24″N 76°22′12″W",
            "38:59:24N 76:22:12W",
        ] {
            assert!(close(ok(s), dms), "{s} → {:?}", ok(s));
        }
    }

    #[test]
    fn bad_positions_say_why() {
        let reason = |s: &str| parse_position(s).unwrap_err().reason().to_owned();
        assert!(reason("95,10").contains("latitude 95 is out of range"));
        assert!(reason("38,-181").contains("longitude -181 is out of range"));
        assert!(reason("38°61'N 76°W").contains("minutes 61"));
        assert!(reason("38°1'75\"N 76°W").contains("seconds 75"));
        assert!(reason("38N 39N").contains("both parts are a latitude"));
        assert!(reason("-38N 76W").contains("sign and a hemisphere"));
        assert!(reason("abc,def").contains("not a number"));
        assert!(reason("38.99").contains("two parts"));
        assert!(reason("").contains("empty"));
        assert!(reason("1,2,3").contains("more than one comma"));
        assert!(reason("38.5°30'N 76W").contains("fractional degrees"));
        assert!(reason("nan,1").contains("hemisphere") || reason("nan,1").contains("number"));
        assert!(reason("inf,1").contains("not a number"));
        assert!(reason("38d59m,76").contains("not a number"));
        assert!(reason("38.41s").contains("two parts"));
        assert_eq!(reason("NaN,10"), "\"NaN\" is not a number");
        assert_eq!(reason("10,-nan"), "\"-nan\" is not a number");
        let full = parse_position("95,10").unwrap_err().to_string();
        assert!(full.starts_with("cannot read \"95,10\" as a position: latitude 95"));
        assert!(full.contains("38°59.4'N 76°22.2'W"));
    }

    #[test]
    fn bbox() {
        assert_eq!(
            parse_bbox("38.4,-76.6,39.0,-76.2").unwrap(),
            BBox::new(-76.6, 38.4, -76.2, 39.0)
        );
        assert!(parse_bbox("39,-76.6,38.4,-76.2")
            .unwrap_err()
            .to_string()
            .contains("south 39 is not below north 38.4"));
        assert!(parse_bbox("1,2,3")
            .unwrap_err()
            .to_string()
            .contains("3 values"));
        assert!(parse_bbox("1,x,3,4")
            .unwrap_err()
            .to_string()
            .contains("west \"x\""));
        assert!(parse_bbox("1,2,95,4")
            .unwrap_err()
            .to_string()
            .contains("north 95"));
    }

    #[test]
    fn format_dm_round_trips() {
        let p = LonLat::new(-76.37, 38.99);
        let s = format_dm(p);
        assert_eq!(s, "38°59.400'N 076°22.200'W");
        let q = parse_position(&s).unwrap();
        assert!((q.lat - p.lat).abs() < 1e-9 && (q.lon - p.lon).abs() < 1e-9);
    }
}
