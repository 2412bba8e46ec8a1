"""Writes the criterion results, the grid bench's GDAL comparison and the goal ratios into
docs/BENCHMARKS.md (generated sections only; see doctools.py).

Reads
- `$CARGO_TARGET_DIR/criterion/**/new/{benchmark,estimates}.json` (default target dir:
  `target/`), left by `cargo bench` of the s57, grid and planner crates;
- `target/bench-results/grid-bench.txt`: the grid bench's output with `ENCROUTE_BENCH_GDAL=1`
  (its closing table: our best of 5 against GDAL's rasteriser plus NumPy weights);
- `target/bench-results/peers.json`: the peers script's results.

    python3 benches/peers/criterion_tables.py [--run-summary START_EPOCH "UPTIME AT START"]

(`--run-summary` also records how long the whole run took, and keeps only the criterion
results written since START_EPOCH; `benches/run_all.sh` passes it.)
"""

from __future__ import annotations

import json
import os
import re
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
import doctools  # noqa: E402

REPO = doctools.REPO


def criterion_dir() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    return target / "criterion"


def load() -> list[dict[str, Any]]:
    """Every criterion benchmark's latest result: group, function, value, median and its
    95 % confidence interval (seconds), throughput, size in metres when the id names one."""
    out = []
    for bench in sorted(criterion_dir().glob("**/new/benchmark.json")):
        est_path = bench.with_name("estimates.json")
        if not est_path.exists():
            continue
        b = json.loads(bench.read_text())
        e = json.loads(est_path.read_text())
        med = e["median"]
        size = None
        for text in (b.get("value_str") or "", b.get("group_id") or ""):
            m = re.search(r"(\d+(?:\.\d+)?)\s*m\b", text) or re.fullmatch(r"(\d+)", text)
            if m:
                size = float(m.group(1))
                break
        out.append({
            "group": b["group_id"],
            "function": b.get("function_id") or "",
            "value": b.get("value_str") or "",
            "size_m": size,
            "median_s": med["point_estimate"] / 1e9,
            "lo_s": med["confidence_interval"]["lower_bound"] / 1e9,
            "hi_s": med["confidence_interval"]["upper_bound"] / 1e9,
            "throughput": b.get("throughput") or {},
            "mtime": bench.stat().st_mtime,
        })
    return out


def ci(b: dict[str, Any]) -> str:
    return f"{doctools.ms(b['median_s'])} ({doctools.ms(b['lo_s'])} – {doctools.ms(b['hi_s'])})"


def decode_section(benches: list[dict[str, Any]]) -> str | None:
    rows = [b for b in benches if b["group"] == "decode"]
    if not rows:
        return None
    body = []
    for b in sorted(rows, key=lambda b: (b["value"], b["median_s"])):
        nbytes = b["throughput"].get("Bytes") or b["throughput"].get("BytesDecimal")
        mbs = f"{nbytes / 1e6 / b['median_s']:.0f}" if nbytes else "–"
        body.append([b["value"], f"`{b['function']}`", ci(b), mbs])
    return doctools.table(["cell", "benchmark", "median ms (95 % CI)", "MB/s"], body)


def grid_section(benches: list[dict[str, Any]]) -> str | None:
    rows = [b for b in benches if b["group"] == "us4md81m_grid"]
    if not rows:
        return None
    body = []
    for b in sorted(rows, key=lambda b: -(b["size_m"] or 0)):
        cells = b["throughput"].get("Elements")
        body.append([f"{b['size_m']:g} m", f"{cells:,}" if cells else "–", ci(b),
                     f"{cells / b['median_s'] / 1e6:.1f}" if cells else "–"])
    return doctools.table(["cell", "cells", "median ms (95 % CI)", "Mcells/s"], body)


def grid_gdal() -> list[dict[str, Any]]:
    """The grid bench's closing comparison lines:
    ` 200 m     89782             109.0 ms                139.0 ms          1.27×  ours 0.7550, GDAL 0.7550`
    """
    path = doctools.RESULTS / "grid-bench.txt"
    if not path.exists():
        return []
    pat = re.compile(r"^\s*(\d+) m\s+(\d+)\s+([\d.]+) ms\s+([\d.]+) ms\s+([\d.]+)×\s+ours ([\d.]+), "
                     r"GDAL ([\d.]+)")
    out = []
    for line in path.read_text(errors="replace").splitlines():
        m = pat.match(line)
        if m:
            out.append({"size_m": float(m.group(1)), "cells": int(m.group(2)),
                        "ours_s": float(m.group(3)) / 1e3, "gdal_s": float(m.group(4)) / 1e3,
                        "ours_share": float(m.group(6)), "gdal_share": float(m.group(7))})
    return out


def grid_gdal_section(rows: list[dict[str, Any]]) -> str | None:
    if not rows:
        return None
    body = [[f"{r['size_m']:g} m", f"{r['cells']:,}", doctools.ms(r["ours_s"]),
             doctools.ms(r["gdal_s"]), doctools.ratio(r["gdal_s"] / r["ours_s"]),
             f"{r['ours_share']:.4f} / {r['gdal_share']:.4f}"] for r in rows]
    return doctools.table(["cell", "cells", "encroute, best of 5 (ms)",
                           "GDAL rasterize + NumPy weights, best of 5 (ms)", "GDAL / encroute",
                           "blocked share (ours / GDAL)"], body)


PLAN_ORDER = ["improved-astar", "astar", "dijkstra", "theta-star", "fast", "fast-landmarks",
              "field-to", "route-from", "route-from-smoothed", "pathfinding-astar",
              "pathfinding-dijkstra"]


def plan_section(benches: list[dict[str, Any]]) -> str | None:
    rows = [b for b in benches if b["group"].startswith("five-pairs/")]
    if not rows:
        return None
    sizes = sorted({b["size_m"] for b in rows if b["size_m"]}, reverse=True)
    header = ["planner (all five pairs per iteration)"] + [f"{s:g} m: median ms (95 % CI)"
                                                           for s in sizes]
    header += [f"{s:g} m: × improved A*" for s in sizes]
    body = []
    fns = sorted({b["function"] for b in rows},
                 key=lambda f: PLAN_ORDER.index(f) if f in PLAN_ORDER else 99)
    for fn in fns:
        cells, rats = [], []
        for s in sizes:
            b = next((b for b in rows if b["function"] == fn and b["size_m"] == s), None)
            ref = next((b for b in rows if b["function"] == "improved-astar" and
                        b["size_m"] == s), None)
            cells.append(ci(b) if b else "–")
            rats.append(doctools.ratio(b["median_s"] / ref["median_s"]) if b and ref else "–")
        body.append([f"`{fn}`"] + cells + rats)
    return doctools.table(header, body)


def goal_row(goal: str, measured: str, target: float, value: float, context: str) -> list[str]:
    met = "–" if value != value else ("met" if value >= target else
                                      f"**missed** ({value / target:.0%} of the goal)")
    return [goal, measured, met, context]


def goals_section(benches: list[dict[str, Any]], gdal: list[dict[str, Any]]) -> str:
    rows: list[list[str]] = []
    peers_path = doctools.RESULTS / "peers.json"
    peers = json.loads(peers_path.read_text()) if peers_path.exists() else {}
    dec = peers.get("decode", {})
    drows = {r["tool"].split(" ")[0] + ("-" + r["kind"]): r for r in dec.get("rows", [])}
    cli, ogr = drows.get("encroute-cli"), next((r for r in dec.get("rows", [])
                                                if r["tool"].startswith("`ogr2ogr")), None)
    if cli and ogr:
        rows.append(goal_row("decode: `plan features` ≥ 20× faster than `ogr2ogr` (GeoJSON to "
                             "/dev/null)", doctools.ratio(ogr["time_s"] / cli["time_s"]), 20,
                             ogr["time_s"] / cli["time_s"],
                             f"{doctools.ms(cli['time_s'])} ms vs {doctools.ms(ogr['time_s'])} ms"))
        rss = cli.get("peak_rss", 0) / dec["bytes"]
        rows.append(["decode: `plan features` peak memory < 10× the files",
                     f"{rss:.1f}× ({cli.get('peak_rss', 0) / 1e6:.0f} MB)",
                     "met" if rss < 10 else f"**missed** ({rss / 10:.1f}× the limit)",
                     f"{dec['bytes'] / 1e6:.2f} MB of .000 + updates"])
    enc = drows.get("encroute-inproc")
    pyo = next((r for r in dec.get("rows", []) if r["tool"].startswith("pyogrio")), None)
    if enc and pyo:
        rows.append(goal_row("Python: `Chart.open` + every geometry ≥ 20× faster than pyogrio "
                             "(every layer)", doctools.ratio(pyo["time_s"] / enc["time_s"]), 20,
                             pyo["time_s"] / enc["time_s"],
                             f"{doctools.ms(enc['time_s'])} ms vs {doctools.ms(pyo['time_s'])} ms"))
    for g in gdal:
        r = g["gdal_s"] / g["ours_s"]
        rows.append(goal_row(f"grid {g['size_m']:g} m faster than GDAL's rasteriser (+ weights)",
                             doctools.ratio(r), 1.0, r,
                             f"{doctools.ms(g['ours_s'])} ms vs {doctools.ms(g['gdal_s'])} ms"))
    for s in peers.get("sizes", []):
        summ = {r["tool"]: r for r in s["summary"]}
        ia = summ.get("encroute improved A*")
        if not ia:
            continue
        rel = f"cost/opt: ours {ia['rel_max']:.6f}"
        for tool, target in (("scipy dijkstra", 10.0), ("skimage MCP_Geometric", 3.0),
                             ("pyastar2d", 3.0)):
            p = summ.get(tool)
            if not p:
                continue
            r = p["time_s"] / ia["time_s"]
            rs = (p["time_s"] / ia["search_s"]) if ia.get("search_s") else float("nan")
            prel = (f"{p['rel_min']:.3f}–{p['rel_max']:.3f}" if abs(p["rel_max"] - 1) > 1e-6
                    else "1 (optimal)")
            extra = "" if not (p["corners_cut"] or p["blocked_entered"]) else \
                f"; its paths cut {p['corners_cut']} corners"
            rows.append(goal_row(
                f"{s['size_m']:g} m: improved A* ≥ {target:g}× faster than {tool}",
                f"{doctools.ratio(r)} (search only: {doctools.ratio(rs)})", target, r,
                f"{rel}, {tool} {prel}{extra}; five pairs {doctools.ms(ia['time_s'])} ms vs "
                f"{doctools.ms(p['time_s'])} ms"))
    plan = [b for b in benches if b["group"].startswith("five-pairs/")]
    for s in sorted({b["size_m"] for b in plan if b["size_m"]}, reverse=True):
        ia = next((b for b in plan if b["size_m"] == s and b["function"] == "improved-astar"), None)
        p = next((b for b in plan if b["size_m"] == s and b["function"] == "pathfinding-astar"),
                 None)
        pd = next((b for b in plan if b["size_m"] == s and b["function"] == "pathfinding-dijkstra"),
                  None)
        if ia and p:
            r = p["median_s"] / ia["median_s"]
            also = (f"; its `dijkstra` {doctools.ms(pd['median_s'])} ms "
                    f"({doctools.ratio(pd['median_s'] / ia['median_s'])})") if pd else ""
            rows.append(goal_row(
                f"{s:g} m: improved A* ≥ 3× faster than the `pathfinding` crate's `astar` "
                "(criterion)", doctools.ratio(r), 3.0, r,
                f"same successors, costs and heuristic, both optimal (asserted in the bench); "
                f"five pairs {doctools.ms(ia['median_s'])} ms vs {doctools.ms(p['median_s'])} ms"
                + also))
    rows += fast_goals(plan, peers)
    mem = doctools.RESULTS / "plan-bench.txt"
    if mem.exists():
        # "50m: 967 × 1481 cells; search buffers 12.00 bytes/cell before a search, 13.56 after …"
        pat = re.compile(r"^(\d+)m: .*search buffers ([\d.]+) bytes/cell before a search, "
                         r"([\d.]+) after")
        for line in mem.read_text(errors="replace").splitlines():
            m = pat.match(line)
            if m:
                after = float(m.group(3))
                rows.append([f"{m.group(1)} m: search memory ≤ 16 bytes per cell",
                             f"{after:.2f} B/cell", "met" if after <= 16 else
                             f"**missed** ({after / 16:.2f}× the limit)",
                             f"{float(m.group(2)):.2f} B/cell before the first search, "
                             f"{after:.2f} after every search of the bench (the fast "
                             "search's byte of directions included)"])
        # "50m: fast search buffers 13.6 bytes/cell after all pairs; 8 landmarks in 2.1 s,
        # 64.00 bytes/cell; 5 fields in 1.0 s, 5.00 bytes/cell each"
        fast = re.compile(r"^(\d+)m: fast search buffers ([\d.]+) bytes/cell after all pairs; "
                          r"8 landmarks in ([\d.]+) s, ([\d.]+) bytes/cell; 5 fields in "
                          r"([\d.]+) s, ([\d.]+) bytes/cell each")
        for line in mem.read_text(errors="replace").splitlines():
            m = fast.match(line)
            if m:
                b = float(m.group(2))
                rows.append([f"{m.group(1)} m: fast search memory ≤ 16 bytes per cell",
                             f"{b:.2f} B/cell", "met" if b <= 16 else
                             f"**missed** ({b / 16:.2f}× the limit)",
                             f"12 B of costs and parents + 1 B of directions + the open list; "
                             f"8 landmarks: {float(m.group(4)):.0f} B/cell, built in "
                             f"{float(m.group(3)):.1f} s; a field: {float(m.group(6)):.0f} B/cell, "
                             f"{float(m.group(5)) / 5 * 1e3:.0f} ms each"])
    if not rows:
        return "No results yet: run `benches/run_all.sh`."
    return doctools.table(["goal (from the issues)", "measured", "verdict", "context"], rows)


def fast_goals(plan: list[dict[str, Any]], peers: dict[str, Any]) -> list[list[str]]:
    """The fast-search issue's goals: against scipy (side by side), the improved A* and
    route_from (criterion)."""
    rows: list[list[str]] = []
    for s in peers.get("sizes", []):
        summ = {r["tool"]: r for r in s["summary"]}
        sc = summ.get("scipy dijkstra")
        for tool, target in (("encroute fast", 10.0), ("encroute fast + 8 landmarks", 20.0)):
            f = summ.get(tool)
            if not (f and sc) or s["size_m"] == 100:
                continue
            r = sc["time_s"] / f["time_s"]
            rs = (sc["time_s"] / f["search_s"]) if f.get("search_s") else float("nan")
            rows.append(goal_row(
                f"{s['size_m']:g} m: {tool.removeprefix('encroute ')} ≥ {target:g}× faster than "
                "scipy dijkstra", f"{doctools.ratio(r)} (search only: {doctools.ratio(rs)})",
                target, r, f"cost/opt: ours {f['rel_max']:.9f}; five pairs "
                f"{doctools.ms(f['time_s'])} ms vs {doctools.ms(sc['time_s'])} ms"))
    for s in sorted({b["size_m"] for b in plan if b["size_m"]}, reverse=True):
        pick = {b["function"]: b for b in plan if b["size_m"] == s}
        ia, f = pick.get("improved-astar"), pick.get("fast")
        if ia and f and s != 100:
            r = ia["median_s"] / f["median_s"]
            rows.append(goal_row(f"{s:g} m: fast ≥ 5× faster than the improved A* (criterion)",
                                 doctools.ratio(r), 5.0, r,
                                 f"five pairs {doctools.ms(f['median_s'])} ms vs "
                                 f"{doctools.ms(ia['median_s'])} ms, the same optimal cost"))
        rf = pick.get("route-from")
        if rf and s == 25:
            per = rf["median_s"] / 5 * 1e3
            rows.append([f"{s:g} m: `route_from` < 1 ms per route once the field exists",
                         f"{per:.3f} ms", "met" if per < 1 else
                         f"**missed** ({per:.2f} ms)",
                         "the five paths read off their fields (criterion `route-from`); with "
                         "smoothing and metrics (`route-from-smoothed`): "
                         + (f"{pick['route-from-smoothed']['median_s'] / 5 * 1e3:.2f} ms"
                            if pick.get("route-from-smoothed") else "–")])
    return rows


def run_summary(start_epoch: float, uptime_start: str) -> str:
    """How long the whole `benches/run_all.sh` took and how loaded the machine was."""
    import time

    took = time.time() - start_epoch
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(start_epoch))
    return (f"Last full run: started {started}, took **{took / 60:.0f} min** (release builds "
            f"included, so a run on a fresh clone takes longer by the first compile).\n\n"
            f"- load at start: `{uptime_start}`\n- load at end: `{doctools.uptime()}`")


def main() -> None:
    since = 0.0
    if len(sys.argv) == 4 and sys.argv[1] == "--run-summary":
        since = float(sys.argv[2])
        doctools.replace_section("run-summary", run_summary(since, sys.argv[3]))
    # Only what this run measured: criterion keeps results of benchmarks since renamed.
    benches = [b for b in load() if b["mtime"] >= since]
    gdal = grid_gdal()
    for name, body in (("criterion-decode", decode_section(benches)),
                       ("criterion-grid", grid_section(benches)),
                       ("grid-gdal", grid_gdal_section(gdal)),
                       ("criterion-plan", plan_section(benches))):
        if body is not None:
            doctools.replace_section(name, body)
            print(f"criterion_tables: wrote section {name}", file=sys.stderr)
    doctools.replace_section("goals", goals_section(benches, gdal))
    m = doctools.machine()
    doctools.replace_section(
        "machine",
        doctools.table(["CPU (/proc/cpuinfo)", "logical CPUs (nproc)", "memory", "kernel",
                        "Python"],
                       [[m["cpu"], m["nproc"], m["memory"], m["kernel"], m["python"]]]))
    print("criterion_tables: wrote sections goals, machine", file=sys.stderr)


if __name__ == "__main__":
    main()
