//! Hazard clearance: an exact Euclidean dilation of the blocked set.
//!
//! A free cell is within the clearance radius `R` of a blocked cell when the distance between
//! their *closed squares* is at most `R`. For squares `Δr` rows and `Δc` columns apart that
//! distance is `√((g(Δc)·w)² + (g(Δr)·h)²)` with `g(Δ) = max(0, |Δ| − 1)` and `w`, `h` the
//! cell's width and height in metres. The squared distance separates into a row pass and a
//! column pass, each a min-convolution with `s·g(Δ)²`; since `g(Δ)² = min over t ∈ {−1, 0, 1}
//! of (Δ − t)²` for integer `Δ`, each pass is a three-cell erosion followed by the
//! Felzenszwalb–Huttenlocher lower envelope of parabolas (Theory of Computing 8, 2012). Both
//! passes are linear in the number of cells, whatever the radius, and track the nearest
//! blocked cell so each newly blocked cell can say which danger it keeps clear of.

use rayon::prelude::*;

const NONE: u32 = u32::MAX;
/// Columns per task in the column pass.
const BLOCK: usize = 32;

/// Erodes `f` (3-cell minimum, tracking the argument) into `g`.
fn erode(f: &[f64], arg: &[u32], g: &mut [f64], garg: &mut [u32]) {
    let n = f.len();
    for i in 0..n {
        let mut best = (f[i], arg[i]);
        if i > 0 && f[i - 1] < best.0 {
            best = (f[i - 1], arg[i - 1]);
        }
        if i + 1 < n && f[i + 1] < best.0 {
            best = (f[i + 1], arg[i + 1]);
        }
        g[i] = best.0;
        garg[i] = best.1;
    }
}

/// Scratch space of the 1-D transform.
#[derive(Default)]
struct Scratch {
    v: Vec<usize>,
    z: Vec<f64>,
    f: Vec<f64>,
    arg: Vec<u32>,
}

/// 1-D transform: `d[i] = min_j f[j] + s·(i − j)²` with the argument carried from `arg[j]`.
/// Values above `cap` become infinite (and their argument [`NONE`]).
fn transform(
    f: &[f64],
    arg: &[u32],
    s: f64,
    cap: f64,
    d: &mut [f64],
    darg: &mut [u32],
    sc: &mut Scratch,
) {
    let n = f.len();
    sc.v.clear();
    sc.z.clear();
    for q in 0..n {
        if !f[q].is_finite() {
            continue;
        }
        let fq = f[q] + s * (q * q) as f64;
        loop {
            let Some(&p) = sc.v.last() else {
                sc.v.push(q);
                sc.z.push(f64::NEG_INFINITY);
                break;
            };
            let fp = f[p] + s * (p * p) as f64;
            let x = (fq - fp) / (2.0 * s * (q - p) as f64);
            // cannot fail: z has one entry per parabola in v.
            if x <= *sc.z.last().unwrap_or(&f64::NEG_INFINITY) {
                sc.v.pop();
                sc.z.pop();
            } else {
                sc.v.push(q);
                sc.z.push(x);
                break;
            }
        }
    }
    if sc.v.is_empty() {
        d.fill(f64::INFINITY);
        darg.fill(NONE);
        return;
    }
    let mut k = 0;
    for i in 0..n {
        let x = i as f64;
        while k + 1 < sc.v.len() && sc.z[k + 1] < x {
            k += 1;
        }
        let p = sc.v[k];
        let di = (x - p as f64) * (x - p as f64) * s + f[p];
        if di <= cap {
            d[i] = di;
            darg[i] = arg[p];
        } else {
            d[i] = f64::INFINITY;
            darg[i] = NONE;
        }
    }
}

/// For every cell, the value (reason) of the nearest nonzero cell of `cells` whose closed
/// square lies within `radius` metres, or 0. `cell_w`, `cell_h`: metres per column and per
/// row. Cells already nonzero map to themselves (distance 0).
pub(crate) fn nearest_within(
    cells: &[u32],
    w: usize,
    h: usize,
    cell_w: f64,
    cell_h: f64,
    radius: f64,
) -> Vec<u32> {
    field(cells, w, h, cell_w, cell_h, radius).0
}

/// For every cell, the distance in metres between its closed square and that of the nearest
/// nonzero cell of `cells`, when at most `radius`; infinity beyond (0 for a nonzero cell and
/// its 8 neighbours).
pub(crate) fn distances_within(
    cells: &[u32],
    w: usize,
    h: usize,
    cell_w: f64,
    cell_h: f64,
    radius: f64,
) -> Vec<f32> {
    field(cells, w, h, cell_w, cell_h, radius).1
}

/// The nearest nonzero value within `radius` (0 for none) and its distance (infinity for
/// none) of every cell.
fn field(
    cells: &[u32],
    w: usize,
    h: usize,
    cell_w: f64,
    cell_h: f64,
    radius: f64,
) -> (Vec<u32>, Vec<f32>) {
    if w == 0 || h == 0 {
        return (Vec::new(), Vec::new());
    }
    // Distances on the edge of the radius are kept (closed disk), with room for rounding.
    let cap = radius * radius * (1.0 + 1e-9);
    let (sx, sy) = (cell_w * cell_w, cell_h * cell_h);
    // Row pass: distance² along the row to the nearest blocked cell, and its reason.
    let mut d1 = vec![f64::INFINITY; w * h];
    let mut r1 = vec![NONE; w * h];
    d1.par_chunks_mut(w)
        .zip(r1.par_chunks_mut(w))
        .zip(cells.par_chunks(w))
        .for_each_init(
            || {
                (
                    Scratch::default(),
                    vec![0.0; w],
                    vec![NONE; w],
                    vec![0.0; w],
                    vec![NONE; w],
                )
            },
            |(sc, f, a, g, ga), ((drow, rrow), crow)| {
                for ((fv, av), &c) in f.iter_mut().zip(a.iter_mut()).zip(crow) {
                    (*fv, *av) = if c != 0 {
                        (0.0, c)
                    } else {
                        (f64::INFINITY, NONE)
                    };
                }
                erode(f, a, g, ga);
                transform(g, ga, sx, cap, drow, rrow, sc);
            },
        );
    // Column pass, BLOCK columns per task, results column-major per block.
    let blocks: Vec<(Vec<u32>, Vec<f32>)> = (0..w.div_ceil(BLOCK))
        .into_par_iter()
        .map_init(
            || {
                let sc = Scratch {
                    f: vec![0.0; h],
                    arg: vec![NONE; h],
                    ..Scratch::default()
                };
                (sc, vec![0.0; h], vec![NONE; h], vec![0.0; h])
            },
            |(sc, g, ga, dcol), b| {
                let c0 = b * BLOCK;
                let c1 = (c0 + BLOCK).min(w);
                let mut out = vec![0u32; (c1 - c0) * h];
                let mut dist = vec![f32::INFINITY; (c1 - c0) * h];
                let mut f = std::mem::take(&mut sc.f);
                let mut a = std::mem::take(&mut sc.arg);
                for c in c0..c1 {
                    for r in 0..h {
                        f[r] = d1[r * w + c];
                        a[r] = r1[r * w + c];
                    }
                    erode(&f, &a, g, ga);
                    let col = &mut out[(c - c0) * h..(c - c0 + 1) * h];
                    transform(g, ga, sy, cap, dcol, col, sc);
                    let dc = &mut dist[(c - c0) * h..(c - c0 + 1) * h];
                    for ((v, d), &d2) in col.iter_mut().zip(dc.iter_mut()).zip(dcol.iter()) {
                        if *v == NONE {
                            *v = 0;
                        } else {
                            *d = d2.sqrt() as f32;
                        }
                    }
                }
                sc.f = f;
                sc.arg = a;
                (out, dist)
            },
        )
        .collect();
    let mut out = vec![0u32; w * h];
    let mut dist = vec![f32::INFINITY; w * h];
    out.par_chunks_mut(w)
        .zip(dist.par_chunks_mut(w))
        .enumerate()
        .for_each(|(r, (row, drow))| {
            for (c, (v, d)) in row.iter_mut().zip(drow.iter_mut()).enumerate() {
                let (b, k) = (&blocks[c / BLOCK], (c % BLOCK) * h + r);
                *v = b.0[k];
                *d = b.1[k];
            }
        });
    (out, dist)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the smallest square-to-square distance to any blocked cell.
    fn brute(cells: &[u32], w: usize, h: usize, cw: f64, ch: f64, radius: f64) -> Vec<bool> {
        let g = |d: isize| (d.unsigned_abs().saturating_sub(1)) as f64;
        (0..w * h)
            .map(|i| {
                let (r, c) = ((i / w) as isize, (i % w) as isize);
                (0..w * h).any(|j| {
                    let (br, bc) = ((j / w) as isize, (j % w) as isize);
                    cells[j] != 0 && {
                        let (dx, dy) = (g(c - bc) * cw, g(r - br) * ch);
                        dx * dx + dy * dy <= radius * radius
                    }
                })
            })
            .collect()
    }

    #[test]
    fn matches_brute_force_on_a_random_grid() {
        let (w, h) = (37, 23);
        let mut x = 12345u64;
        let cells: Vec<u32> = (0..w * h)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                u32::from((x >> 33) % 40 == 0) * 7
            })
            .collect();
        for (cw, ch, radius) in [
            (50.0, 50.0, 120.0),
            (30.0, 55.0, 100.0),
            (50.0, 50.0, 50.0),
            (10.0, 10.0, 0.0),
        ] {
            let got = nearest_within(&cells, w, h, cw, ch, radius);
            let want = brute(&cells, w, h, cw, ch, radius);
            for i in 0..w * h {
                assert_eq!(
                    got[i] != 0,
                    want[i],
                    "cell {i} at {cw}×{ch} m, radius {radius}"
                );
                if got[i] != 0 {
                    assert_eq!(got[i], 7);
                }
            }
        }
    }
}
