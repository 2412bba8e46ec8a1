//! Reads the input as a `plan batch` pairs file (a CSV table or JSON lines): every row is a
//! pair or an error with its line, and rows never merge, whatever the bytes.
#![no_main]

use encroute::batch::parse_pairs;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(pairs) = parse_pairs(data, "fuzz.csv") else {
        return;
    };
    let lines = data.iter().filter(|&&b| b == b'\n').count() as u64 + 1;
    let mut last = 0;
    for row in &pairs.rows {
        // One row per line at most, in order: a malformed row cannot swallow the next.
        assert!(row.line > last && row.line <= lines, "{row:?}");
        last = row.line;
    }
});
