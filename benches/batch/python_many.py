"""Many routes from Python: a loop over Grid.plan against Grid.plan_many and encroute.dask.

On US4MD81M at 50 m (draft 2.5 m, under-keel 0.5 m), draws seeded random pairs in the chart's
box and keeps the first N that the grid routes (filtered with plan_many, whose records are
Grid.plan's), so every method plans the same N routes,
then measures routes per second of:

* a Python loop over ``grid.plan`` reading ``route.metrics`` (so the vector check runs, as it
  does in plan_many on a grid with its chart);
* ``grid.plan_many`` with ``threads=1`` and ``threads=2``;
* ``encroute.dask.plan_pairs`` on a LocalCluster of 1 and 2 worker processes (one thread each,
  ``threads=1``), with a pickled grid shipped to the workers (no chart there, so no vector
  check) and with the chart's path (each worker builds its grid): a first run (plan_pairs,
  which scatters a grid, and a compute, which builds a grid from the path on each worker)
  and a second compute of the same routes.

Overheads are reported apart: the time to pickle the grid and its size, and the cluster's
start-up (not counted in any rate). Prints a Markdown table.

    pip install "./py[dask]"
    python benches/batch/python_many.py [--pairs 200] [--seed 7]
"""

from __future__ import annotations

import argparse
import gc
import pickle
import random
import sys
import time
from pathlib import Path
from typing import Any

import encroute

MD = Path(__file__).resolve().parents[2] / "tests/data/noaa/US4MD81M/US4MD81M.000"


def draw_pairs(
    grid: encroute.Grid,
    bbox: tuple[float, float, float, float],
    n: int,
    seed: int,
) -> list[dict[str, Any]]:
    """The first ``n`` seeded random pairs in ``bbox`` that the grid routes."""
    w, s, e, north = bbox
    rng = random.Random(seed)
    kept: list[dict[str, Any]] = []
    while len(kept) < n:
        batch = [
            {"id": len(kept) + i, "from_lat": rng.uniform(s, north), "from_lon": rng.uniform(w, e),
             "to_lat": rng.uniform(s, north), "to_lon": rng.uniform(w, e)}
            for i in range(4 * n)
        ]
        for row, rec in zip(batch, grid.plan_many(batch)):
            if rec["error"] is None and len(kept) < n:
                kept.append({**row, "id": len(kept)})
    return kept


def settle(client: Any) -> None:
    """Waits until the scheduler has let go of the last compute's partitions: computed again
    at once, the same keys would be answered from its memory instead of planned."""
    gc.collect()
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 30:
        held = client.run_on_scheduler(
            lambda dask_scheduler: sum("_plan_partition" in str(k) for k in dask_scheduler.tasks)
        )
        if not held:
            return
        time.sleep(0.05)
    raise RuntimeError("the scheduler still holds the last compute's partitions after 30 s")


def timed(work: Any) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = work()
    return time.perf_counter() - t0, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=200)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--cell", type=float, default=50.0)
    args = ap.parse_args()

    chart = encroute.Chart.open(MD)
    vessel = encroute.Vessel(draft=2.5, ukc=0.5)
    build_s, grid = timed(lambda: chart.grid(vessel, cell=args.cell))
    pairs = draw_pairs(grid, tuple(chart.info["cells"][0]["bbox"]), args.pairs, args.seed)
    n = len(pairs)
    rows: list[tuple[str, float, str]] = []

    def loop() -> list[dict[str, Any]]:
        out = []
        for p in pairs:
            route = grid.plan((p["from_lat"], p["from_lon"]), (p["to_lat"], p["to_lon"]))
            out.append(route.metrics)
        return out

    s, reference = timed(loop)
    rows.append(("Python loop over grid.plan (+ .metrics)", s, ""))
    for threads in (1, 2):
        s, records = timed(lambda: grid.plan_many(pairs, threads=threads))
        assert all(r["error"] is None for r in records)
        assert [r["distance_nm"] for r in records] == [m["distance_nm"] for m in reference]
        rows.append((f"grid.plan_many(threads={threads})", s, ""))

    pickle_s, blob = timed(lambda: pickle.dumps(grid))
    overheads = [
        f"grid build at {args.cell:g} m: {build_s:.2f} s, {grid.height} × {grid.width} cells",
        f"pickle the grid: {pickle_s:.3f} s, {len(blob) / 2**20:.1f} MiB",
    ]

    try:
        import dask.dataframe as dd
        import pandas as pd
        from dask.distributed import Client, LocalCluster

        from encroute.dask import plan_pairs
    except ImportError as e:
        overheads.append(f"Dask skipped: {e}")
    else:
        df = pd.DataFrame(pairs)
        for workers in (1, 2):
            start_s, cluster = timed(
                lambda: LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
            )
            overheads.append(f"LocalCluster of {workers} worker process(es): started in {start_s:.2f} s")
            with cluster, Client(cluster) as client:
                ddf = dd.from_pandas(df, npartitions=4 * workers)
                modes: tuple[tuple[str, Any, dict[str, Any], tuple[str, str]], ...] = (
                    ("pickled grid", grid, {},
                     ("plan_pairs scatters the grid + compute; no vector check", "grid already on the workers")),
                    ("chart path", [MD], {"vessel": vessel, "cell": args.cell},
                     ("each worker builds the grid", "grid cached on the workers")),
                )
                for mode, target, extra, notes in modes:
                    routes = None
                    for run, note in zip(("first", "second"), notes):

                        def once() -> Any:
                            nonlocal routes
                            if routes is None:
                                routes = plan_pairs(ddf, target, threads=1, **extra)
                            return routes.compute()

                        s, got = timed(once)
                        assert got["error"].isna().all() and len(got) == n
                        rows.append((f"Dask plan_pairs, {workers} worker(s), {mode}, {run} compute", s, note))
                        del got
                        settle(client)

    print(f"{n} routes, US4MD81M at {args.cell:g} m, improved-astar; {sys.version.split()[0]}\n")
    print("| method | s | routes/s | note |")
    print("|---|---:|---:|---|")
    for name, s, note in rows:
        print(f"| {name} | {s:.2f} | {n / s:.1f} | {note} |")
    print()
    for line in overheads:
        print(f"- {line}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
