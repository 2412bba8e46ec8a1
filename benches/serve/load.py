"""A bounded load test of `plan serve` on loopback: N plan requests, K at a time, drawn at
random from valid and invalid pairs on US4MD81M at 50 m.

Each distinct pair is asked once first, one at a time: that answer is the reference. Then
every answer under load must equal it (route and metrics but the search's time; the same
status and sentence for an invalid pair). Prints throughput, latency percentiles and the
server's resident memory after the first grid and at the end, as JSON and as a table row.

    ENCROUTE_PLAN=target/release/plan python benches/serve/load.py [--requests 500] [--concurrency 16]
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests/python"))
from serve_server import VESSEL, Server  # noqa: E402

VALID = [
    ("38.990,-76.370", "38.410,-76.349"), ("38.95,-76.40", "38.60,-76.42"),
    ("38.80,-76.38", "38.45,-76.35"), ("38.70,-76.42", "38.99,-76.37"),
    ("38.55,-76.40", "38.90,-76.39"), ("38.85,-76.39", "38.75,-76.41"),
]
INVALID = [
    ("38.990,-76.500", "38.410,-76.349"),  # start on land
    ("38.990,-76.370", "40.0,-76.0"),  # goal outside the charts
    ("north", "38.410,-76.349"),  # not a position
]


def strip(doc):
    return {k: v for k, v in doc.items() if k not in ("time_ms", "grid")}


def tile_times(server) -> dict:
    """Chart tiles over the bay at zooms 11 to 13, drawn (first ask) and from the cache."""
    import math

    def tile(lat, lon, z):
        n = 2 ** z
        return int((lon + 180) / 360 * n), int((1 - math.asinh(math.tan(math.radians(lat))) / math.pi) / 2 * n)

    paths = []
    for z in (11, 12, 13):
        (x0, y0), (x1, y1) = tile(39.05, -76.62, z), tile(38.35, -76.0, z)
        paths += [f"/tiles/chart/{z}/{x}/{y}.png?safety_depth=3" for x in range(x0, x1 + 1) for y in range(y0, y1 + 1)]
    paths = paths[:120]
    out = {"tiles": len(paths)}
    for name in ("tile_drawn_ms", "tile_cached_ms"):
        t0 = time.perf_counter()
        for p in paths:
            assert server.request("GET", p)[0] == 200
        out[name] = round((time.perf_counter() - t0) * 1000 / len(paths), 2)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--requests", type=int, default=500)
    ap.add_argument("--concurrency", type=int, default=16)
    args = ap.parse_args()
    server = Server()
    body = lambda p: {"from": p[0], "to": p[1], "vessel": VESSEL}  # noqa: E731
    try:
        t0 = time.perf_counter()
        server.json("POST", "/api/grid", VESSEL)
        grid_s = time.perf_counter() - t0
        rss_grid = server.rss_kib()
        reference = {p: server.json("POST", "/api/plan", body(p)) for p in VALID + INVALID}
        rss_warm = server.rss_kib()
        rng = random.Random(20261220)
        asks = [rng.choice(VALID + INVALID) for _ in range(args.requests)]

        def one(p):
            start = time.perf_counter()
            status, doc = server.json("POST", "/api/plan", body(p))
            return p, status, doc, time.perf_counter() - start

        t0 = time.perf_counter()
        answers, rss_rounds = [], []
        fifth = max(1, len(asks) // 5)
        with concurrent.futures.ThreadPoolExecutor(args.concurrency) as pool:
            for k in range(0, len(asks), fifth):
                answers += list(pool.map(one, asks[k:k + fifth]))
                rss_rounds.append(round(server.rss_kib() / 1024, 1))
        wall = time.perf_counter() - t0
        wrong = failed = 0
        for p, status, doc, _ in answers:
            ref_status, ref = reference[p]
            if status != ref_status:
                failed += 1
            elif strip(doc) != strip(ref):
                wrong += 1
        lat = sorted(a[3] * 1000 for a in answers)
        valid_n = sum(1 for a in answers if a[0] in VALID)
        tiles = tile_times(server)
        result = {
            "requests": args.requests, "concurrency": args.concurrency, "valid": valid_n,
            "failed": failed, "wrong": wrong, "wall_s": round(wall, 2),
            "throughput_rps": round(args.requests / wall, 1),
            "p50_ms": round(statistics.median(lat), 1),
            "p95_ms": round(lat[int(0.95 * (len(lat) - 1))], 1),
            "max_ms": round(lat[-1], 1), "grid_build_s": round(grid_s, 2),
            "rss_after_grid_mib": round(rss_grid / 1024, 1), "rss_after_reference_mib": round(rss_warm / 1024, 1),
            "rss_by_fifth_mib": rss_rounds,
            "rss_end_mib": round(server.rss_kib() / 1024, 1),
            "jobs": server.json("GET", "/api/status")[1]["jobs"],
            **tiles,
        }
    finally:
        server.stop()
    print(json.dumps(result, indent=1))
    print(
        f"| {result['requests']} | {result['concurrency']} | {result['valid']} | {result['failed']} | {result['wrong']} "
        f"| {result['throughput_rps']} | {result['p50_ms']} | {result['p95_ms']} | {result['rss_after_grid_mib']} "
        f"| {result['rss_end_mib']} |"
    )
    if failed or wrong:
        sys.exit(1)


if __name__ == "__main__":
    main()
