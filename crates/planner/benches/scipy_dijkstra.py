"""Exact weighted Dijkstra with scipy on a grid dumped by `examples/speed.rs`, for comparison.

    cargo run --release -p encroute-planner --example speed -- improved-astar 50 1 /tmp/g50
    python3 crates/planner/benches/scipy_dijkstra.py /tmp/g50

Same graph as the planner: 8-connected, no corner cutting, move cost = metric length x safety
weight of the cell entered (paper eq. 1). Prints CPU and wall time per pair (single-source
Dijkstra with early exit at the goal is not available in scipy, so it solves the whole
component, as in the issue's figure) and checks the costs against ours.
"""
import sys
import time

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

d = sys.argv[1]
lines = open(f"{d}/meta.txt").read().split("\n")
w, h, dx, dy = lines[0].split()
w, h, dx, dy = int(w), int(h), float(dx), float(dy)
pairs = [tuple(x.split()) for x in lines[1:] if x.strip()]
wt = np.fromfile(f"{d}/weights.f32", dtype="<f4").astype(np.float64).reshape(h, w)
free = np.isfinite(wt)
rows, cols, vals = [], [], []
idx = np.arange(w * h).reshape(h, w)
for dr, dc in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)]:
    r0, r1 = max(0, -dr), h - max(0, dr)
    c0, c1 = max(0, -dc), w - max(0, dc)
    a = free[r0:r1, c0:c1]
    b = free[r0 + dr : r1 + dr, c0 + dc : c1 + dc]
    ok = a & b
    if dr and dc:
        ok &= free[r0 + dr : r1 + dr, c0:c1] & free[r0:r1, c0 + dc : c1 + dc]
    length = np.hypot(dr * dy, dc * dx)
    rows.append(idx[r0:r1, c0:c1][ok])
    cols.append(idx[r0 + dr : r1 + dr, c0 + dc : c1 + dc][ok])
    vals.append(length * wt[r0 + dr : r1 + dr, c0 + dc : c1 + dc][ok])
g = csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(w * h, w * h))
cpu, wall = 0.0, 0.0
for s, t, ours in pairs:
    s, t, ours = int(s), int(t), float(ours)
    c0, t0 = time.process_time(), time.perf_counter()
    dist = dijkstra(g, indices=s)
    cpu += time.process_time() - c0
    wall += time.perf_counter() - t0
    assert abs(dist[t] - ours) <= 1e-9 * ours, (dist[t], ours)
n = len(pairs)
print(f"scipy dijkstra {w}x{h}: {cpu / n * 1e3:.2f} ms CPU, {wall / n * 1e3:.2f} ms wall per pair; costs match ours to 1e-9")
