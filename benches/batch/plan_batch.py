"""Routes per second of `plan batch` at 50 m on US4MD81M, with 1 and 2 threads, against one
`plan route` run per pair.

Pairs are drawn in deep water (GDAL's depth areas, `tests/python/pairs.py`); a first batch
keeps the pairs that have a route, so every timed row plans one. Each command is run `--runs`
times and the fastest run is kept (this machine is noisy). The fixed cost of a batch (decoding
the chart, building the grid) is timed with one pair and stated apart; routes per second are
(N - 1) / (time of N pairs - time of one pair). Every route is checked against the chart's
vector geometry, as `plan route` does.

    ENCROUTE_PLAN=target/release/plan python benches/batch/plan_batch.py [--pairs 200] [--runs 3]
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests/python"))
from pairs import CELL, water_points  # noqa: E402

VESSEL = ["--draft", "2.5", "--ukc", "0.5", "--cell", "50"]


def write_pairs(path: Path, pairs: list[tuple[tuple[float, float], tuple[float, float]]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "from_lat", "from_lon", "to_lat", "to_lon"])
        for i, (a, b) in enumerate(pairs):
            w.writerow([f"p{i}", a[0], a[1], b[0], b[1]])


def timed(args: list[str], runs: int) -> tuple[float, str]:
    best, out = float("inf"), ""
    for _ in range(runs):
        start = time.perf_counter()
        done = subprocess.run(args, capture_output=True, text=True, check=True)
        best = min(best, time.perf_counter() - start)
        out = done.stdout
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=200)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--singles", type=int, default=20, help="plan route runs timed one by one")
    ap.add_argument("--algorithm", default="improved-astar")
    a = ap.parse_args()
    plan = os.environ.get("ENCROUTE_PLAN", "target/release/plan")
    rng = random.Random(2026)
    points = water_points(3 * a.pairs, rng)
    drawn = [(points[2 * i], points[2 * i + 1]) for i in range(len(points) // 2)]
    work = Path(tempfile.mkdtemp(prefix="encroute-batch-bench-"))
    every = work / "drawn.csv"
    write_pairs(every, drawn)

    def batch(pairs_file: Path, *extra: str) -> list[str]:
        return [plan, "batch", str(pairs_file), str(CELL), *VESSEL, "--algorithm", a.algorithm, "-q", *extra]

    first = subprocess.run(batch(every), capture_output=True, text=True, check=True)
    routed = [drawn[i] for i, line in enumerate(first.stdout.splitlines()) if "distance_nm" in json.loads(line)]
    pairs = routed[: a.pairs]
    assert len(pairs) == a.pairs, f"only {len(routed)} drawn pairs have a route"
    one, many = work / "one.csv", work / "many.csv"
    write_pairs(one, pairs[:1])
    write_pairs(many, pairs)

    rows = []
    for threads in (1, 2):
        fixed, _ = timed(batch(one, "--threads", str(threads)), a.runs)
        total, out = timed(batch(many, "--threads", str(threads)), a.runs)
        assert sum("distance_nm" in json.loads(x) for x in out.splitlines()) == len(pairs)
        rows.append((f"plan batch --threads {threads}", fixed, total, (len(pairs) - 1) / (total - fixed)))

    singles = pairs[: a.singles]
    start = time.perf_counter()
    for p, q in singles:
        subprocess.run([plan, "route", str(CELL), "--from", f"{p[0]},{p[1]}", "--to", f"{q[0]},{q[1]}", *VESSEL,
                        "--algorithm", a.algorithm, "--json", "-q"], capture_output=True, check=True)
    single_s = (time.perf_counter() - start) / len(singles)
    rows.append((f"plan route, once per pair ({len(singles)} runs)", single_s, single_s * len(pairs), 1 / single_s))

    print(f"{len(pairs)} pairs with a route, {a.algorithm}, 50 m, US4MD81M; best of {a.runs} runs\n")
    print("| command | fixed: decode + grid (s) | all pairs (s) | routes/s | × one plan route per pair |")
    print("|---|---|---|---|---|")
    for name, fixed, total, rate in rows:
        print(f"| {name} | {fixed:.2f} | {total:.2f} | {rate:.1f} | {rate * single_s:.1f} |")


if __name__ == "__main__":
    main()
