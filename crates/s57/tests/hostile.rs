//! Hostile bytes: real cells truncated, with bytes flipped, inserted and deleted (fixed
//! seeds, more than 10,000 mutants in all). Decoding must return `Ok` or `Err`, never panic,
//! never hang, and never produce more than a small multiple of the input's size.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use encroute_s57::iso8211::Reader;
use encroute_s57::{decode_cell, Chart, Geometry};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/noaa")
        .join(rel)
}

/// A small deterministic generator (xorshift64*), so every run sees the same mutants.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// A size for everything the chart holds, to compare with the input's size.
fn output_size(chart: &Chart) -> usize {
    let geometry: usize = chart
        .features
        .iter()
        .map(|f| match &f.geometry {
            Geometry::None | Geometry::Point(_) => 1,
            Geometry::Soundings(s) => s.len(),
            Geometry::Line(l) => l.iter().map(Vec::len).sum(),
            Geometry::Area(a) => a
                .iter()
                .map(|p| p.exterior.len() + p.holes.iter().map(Vec::len).sum::<usize>())
                .sum(),
        })
        .sum();
    let attributes: usize = chart.features.iter().map(|f| f.attributes.len()).sum();
    chart.features.len() + geometry + attributes + chart.problems.len()
}

/// Decodes one mutant, checking the invariants.
fn check(base: &[u8], updates: &[(&Path, &[u8])]) {
    let start = Instant::now();
    let r = catch_unwind(AssertUnwindSafe(|| {
        decode_cell(Path::new("mutant.000"), base, updates)
    }));
    let elapsed = start.elapsed();
    let total = base.len() + updates.iter().map(|u| u.1.len()).sum::<usize>();
    let r = r.unwrap_or_else(|_| panic!("decoding panicked on a mutant of {} bytes", base.len()));
    if let Ok(chart) = r {
        // Each coordinate takes 8 bytes in the file but may appear in up to a few polygons
        // and lines: 4 output items per input byte is a generous bound.
        assert!(
            output_size(&chart) <= 4 * total + 64,
            "{} > 4 × {total}",
            output_size(&chart)
        );
    }
    assert!(
        elapsed < Duration::from_secs(5),
        "a mutant took {elapsed:?}"
    );
}

/// Byte ranges of the DDR and of each record, read with the crate's own reader.
fn records(bytes: &[u8]) -> (usize, Vec<std::ops::Range<usize>>) {
    let reader = Reader::new(bytes).unwrap();
    let offsets: Vec<usize> = reader.records().map(|r| r.unwrap().offset()).collect();
    let mut ranges = Vec::new();
    for (i, &o) in offsets.iter().enumerate() {
        ranges.push(o..offsets.get(i + 1).copied().unwrap_or(bytes.len()));
    }
    (offsets[0], ranges)
}

/// A small valid cell from a real one: its DDR, DSID, DSPM, the first `vectors` vector
/// records and the last `features` feature records (pointers to missing vectors included,
/// which the decoder must report, not trip on).
fn mini_cell(bytes: &[u8], vectors: usize, features: usize) -> Vec<u8> {
    let (ddr, recs) = records(bytes);
    let mut out = bytes[..ddr].to_vec();
    let n = recs.len();
    for r in recs[..2 + vectors].iter().chain(&recs[n - features..]) {
        out.extend_from_slice(&bytes[r.clone()]);
    }
    out
}

fn mutate(rng: &mut Rng, src: &[u8], out: &mut Vec<u8>) {
    out.clear();
    out.extend_from_slice(src);
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(out.len());
        match rng.below(6) {
            0 => out[at] = rng.next() as u8,
            1 => out[at] ^= 1 << rng.below(8),
            2 => out[at] = [0x1E, 0x1F, b'0', b'9', b' ', 0xFF, b'R'][rng.below(7)],
            3 => out.insert(at, rng.next() as u8),
            4 => {
                out.remove(at);
            }
            _ => out.truncate(at),
        }
        if out.is_empty() {
            break;
        }
    }
}

#[test]
fn truncated_cells_never_panic() {
    let full = std::fs::read(data("US5AK5QG/US5AK5QG.000")).unwrap();
    let mini = mini_cell(&full, 300, 120);
    assert!(decode_cell(Path::new("mini.000"), &mini, &[]).is_ok());
    let mut n = 0;
    // Every cut of the first 3 kB (leaders, DDR, DSID, DSPM), then every 7th byte.
    for cut in (0..mini.len()).filter(|&c| c < 3000 || c % 7 == 0) {
        check(&mini[..cut], &[]);
        n += 1;
    }
    // The full cell cut at 40 places.
    for k in 1..40 {
        check(&full[..full.len() * k / 40], &[]);
        n += 1;
    }
    assert!(n > 3000, "{n}");
}

#[test]
fn mutated_cells_never_panic() {
    let full = std::fs::read(data("US5AK5QG/US5AK5QG.000")).unwrap();
    let mini = mini_cell(&full, 300, 120);
    let mut rng = Rng(0x5EED_0057);
    let mut m = Vec::new();
    for _ in 0..6000 {
        mutate(&mut rng, &mini, &mut m);
        check(&m, &[]);
    }
    for _ in 0..60 {
        mutate(&mut rng, &full, &mut m);
        check(&m, &[]);
    }
}

#[test]
fn mutated_updates_never_panic() {
    let base = std::fs::read(data("US4MD81M/US4MD81M.000")).unwrap();
    let mini = mini_cell(&base, 400, 300);
    let upd: Vec<Vec<u8>> = (1..=3)
        .map(|i| std::fs::read(data(&format!("US4MD81M/US4MD81M.00{i}"))).unwrap())
        .collect();
    let names: Vec<PathBuf> = (1..=3)
        .map(|i| PathBuf::from(format!("mini.00{i}")))
        .collect();
    let mut rng = Rng(0xC0FF_EE11);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..2500 {
        mutate(&mut rng, &upd[0], &mut a);
        mutate(&mut rng, &upd[1], &mut b);
        check(
            &mini,
            &[(&names[0], &a), (&names[1], &b), (&names[2], &upd[2])],
        );
    }
}
