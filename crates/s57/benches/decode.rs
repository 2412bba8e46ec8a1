//! Decoding speed on real NOAA cells: the raw ISO 8211 record walk, S-57 record decoding with
//! the update chain applied, and the whole cell with every geometry assembled; and, for the
//! 124 cells of the Great Lakes exchange set, a cell summary (what a portfolio index needs)
//! against a full load.
//!
//! Files are read into memory once; throughput is the bytes of the base cell plus its updates.
//! Each bench's result is checked once, outside the timed loop.
//!
//! `cargo bench -p encroute-s57 --bench decode`

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use encroute_s57::iso8211::Reader;
use encroute_s57::{decode_cell, decode_records, discover, find_updates, load, summarise};
use encroute_s57::{CellSource, OpenOptions};

/// A base cell and its updates, in memory.
struct Cell {
    name: &'static str,
    base: (PathBuf, Vec<u8>),
    updates: Vec<(PathBuf, Vec<u8>)>,
}

impl Cell {
    fn load(name: &'static str) -> Self {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/data/noaa")
            .join(name)
            .join(format!("{name}.000"));
        let read = |p: &Path| std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let updates = find_updates(&path)
            .expect("the cell's directory lists")
            .into_iter()
            .map(|p| {
                let bytes = read(&p);
                (p, bytes)
            })
            .collect();
        Cell {
            name,
            base: (path.clone(), read(&path)),
            updates,
        }
    }

    fn bytes(&self) -> u64 {
        let updates: usize = self.updates.iter().map(|(_, b)| b.len()).sum();
        (self.base.1.len() + updates) as u64
    }

    fn update_refs(&self) -> Vec<(&Path, &[u8])> {
        self.updates
            .iter()
            .map(|(p, b)| (p.as_path(), b.as_slice()))
            .collect()
    }
}

/// Walks every record and field of the base and its updates; returns (records, field bytes).
fn walk(cell: &Cell) -> (usize, usize) {
    let (mut records, mut bytes) = (0, 0);
    let files = std::iter::once(&cell.base).chain(&cell.updates);
    for (_, data) in files {
        let reader = Reader::new(data).expect("the file is ISO 8211");
        for rec in reader.records() {
            let rec = rec.expect("the record reads");
            records += 1;
            for field in rec.fields() {
                bytes += field.data().len();
            }
        }
    }
    (records, bytes)
}

fn bench(c: &mut Criterion) {
    // Feature counts with the updates applied (US4MD81M: its 3 updates; US5AK5QG has none).
    let cells = [
        (Cell::load("US4MD81M"), 7_339),
        (Cell::load("US5AK5QG"), 527),
    ];
    let mut group = c.benchmark_group("decode");
    for (cell, features) in &cells {
        let updates = cell.update_refs();
        let base = (cell.base.0.as_path(), cell.base.1.as_slice());
        group.throughput(Throughput::Bytes(cell.bytes()));

        let (records, _) = walk(cell);
        assert!(records > 1_000, "{}: {records} records", cell.name);
        group.bench_with_input(
            BenchmarkId::new("iso8211_walk", cell.name),
            cell,
            |b, cell| {
                b.iter(|| walk(black_box(cell)));
            },
        );

        let decode = || {
            let mut problems = Vec::new();
            let decoded = decode_records(base.0, black_box(base.1), &updates, &mut problems)
                .expect("the cell decodes");
            (decoded, problems)
        };
        let (decoded, problems) = decode();
        assert_eq!(decoded.records.features.len(), *features, "{}", cell.name);
        assert_eq!(decoded.updates.len(), cell.updates.len(), "{problems:?}");
        group.bench_function(BenchmarkId::new("decode_records", cell.name), |b| {
            b.iter(decode);
        });

        let open = || decode_cell(base.0, black_box(base.1), &updates).expect("the cell decodes");
        let chart = open();
        assert_eq!(chart.features.len(), *features, "{}", cell.name);
        group.bench_function(BenchmarkId::new("open_with_geometry", cell.name), |b| {
            b.iter(open);
        });
    }
    group.finish();
}

/// Summarise against load, every cell of the Great Lakes exchange set, one thread. Both read
/// the files, so the difference is the decoding left out.
fn portfolio(c: &mut Criterion) {
    let root =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/noaa-great-lakes/ENC_ROOT");
    let options = OpenOptions::default();
    let found = discover(&[&root], &options).expect("the exchange set is found");
    let sources: &[CellSource] = found.cells();
    assert_eq!(sources.len(), 124);
    let bytes: u64 = sources
        .iter()
        .flat_map(CellSource::files)
        .map(|p| std::fs::metadata(p).map_or(0, |m| m.len()))
        .sum();
    for s in sources {
        let info = summarise(s, &options).expect("the cell summarises").info;
        let chart = load(s, &options).expect("the cell loads");
        assert_eq!(chart.cells, [info], "{}", s.name);
    }
    let mut group = c.benchmark_group("great_lakes_124_cells");
    group.sample_size(10);
    group.throughput(Throughput::Bytes(bytes));
    group.bench_function("summarise", |b| {
        b.iter(|| {
            for s in sources {
                black_box(summarise(black_box(s), &options).expect("the cell summarises"));
            }
        });
    });
    group.bench_function("load", |b| {
        b.iter(|| {
            for s in sources {
                black_box(load(black_box(s), &options).expect("the cell loads"));
            }
        });
    });
    group.finish();
}

criterion_group!(benches, bench, portfolio);
criterion_main!(benches);
