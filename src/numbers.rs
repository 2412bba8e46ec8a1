//! Numbers as a mariner reads them: counts with thousands separators, chart scales.
//!
//! ```
//! use encroute::numbers::{scale, thousands};
//! assert_eq!(thousands(1_234_567), "1,234,567");
//! assert_eq!(scale(80_000), "1:80,000");
//! assert_eq!(scale(0), "scale unknown");
//! ```

/// A count with thousands separators: 1234567 → `"1,234,567"`.
pub fn thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::with_capacity(s.len() + s.len() / 3);
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// A compilation scale from its denominator: 80000 → `"1:80,000"`; 0 (not given in the cell)
/// → `"scale unknown"`.
pub fn scale(denominator: u32) -> String {
    match denominator {
        0 => "scale unknown".to_string(),
        d => format!("1:{}", thousands(d as usize)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separators_fall_every_three_digits_from_the_right() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(12_345), "12,345");
        assert_eq!(thousands(123_456), "123,456");
        assert_eq!(scale(1_500), "1:1,500");
        assert_eq!(scale(u32::MAX), "1:4,294,967,295");
    }
}
