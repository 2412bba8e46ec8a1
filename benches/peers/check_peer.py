"""`plan check` against GDAL (pyogrio) and shapely doing the same route check in Python.

Run by hand (not in CI), from anywhere:

    python3 benches/peers/check_peer.py                    # plan from --plan, $PLAN or target/
    python3 benches/peers/check_peer.py --runs 2 --no-doc  # a quick look

The route is the criterion bench's (crates/check/benches/check.rs): 51 waypoints, longitude
alternating 76.40° W / 76.42° W, latitude 38.40° N + 0.0112° × i (50 legs of about 2.1 km),
checked on US4MD81M with its updates for a vessel of draft 2.5 m, UKC 0.5 m and a 30 m
clearance, which is also each leg's corridor either side.

1. `plan check ROUTE US4MD81M.000 --draft 2.5 --ukc 0.5 --clearance 30 --json`: best wall
   time of --runs runs, process start and decoding the whole cell included, and its JSON;
   and the same for leg 1 alone (it crosses land, so the clearance search stops at once):
   what the process spends whatever the route.
2. The same check in this process (imports excluded), best of --runs for each stage:
   - read: pyogrio reads every layer of the danger table the cell holds (GDAL's S-57 driver,
     updates applied);
   - select: the danger table's rules on GDAL's attributes, and WKB to shapely;
   - check: an STRtree of the dangers; per leg, every danger within the corridor and its
     distance; the nearest danger to the whole route (the true clearance).
3. Cross-checks: per leg, the set of (class, RCID) equals `plan check`'s and each distance
   agrees within 1 m; the clearance agrees within 1 m. On this route nearly every danger in a
   30 m corridor is crossed (distance 0) and the clearance is 0 (leg 1 crosses land), so two
   more comparisons are made, untimed: the whole route with a 2 km corridor
   (`--corridor 2000`), where most dangers lie off the leg, and the stretch of legs 3–17
   (waypoints 3–18), which no danger comes within 30 m of, for a clearance that is not 0.

The danger rules mirror DANGER_TABLE in crates/grid/src/dangers.rs for this vessel (safety
depth 3 m, unknown depth dangerous, no air draft, default restricted-area policy):
- always dangerous: LNDARE, SLCONS, CAUSWY, DAMCON, DYKCON, GATCON, PONTON, FLODOC, HULKES,
  OFSPLF, PILPNT, PYLONS, MORFAC, FSHFAC, UNSARE;
- UWTROC, WRECKS, OBSTRN: WATLEV 1, 2, 4 or 5; else VALSOU < 3 m; else, without VALSOU,
  dangerous unless a wreck of CATWRK 1 (taken as 20 m deep);
- DEPARE, DRGARE: DRVAL1 < 3 m or unknown;
- SOUNDG: each sounding shallower than 3 m is a danger of its own (GDAL's Z);
- RESARE: RESTRN 7 (entry prohibited) or 14 (area to be avoided).
Not mirrored, because they cannot apply here: BRIDGE, CBLOHD, PIPOHD, CONVYR (judged only with an air
draft, which the check is not given). Coverage (M_COVR) is not a danger and is not compared.

Geometry, as `plan check` measures: a leg is a rhumb line (straight in World Mercator,
EPSG:3395), densified every ≤ 50 m; a chart edge is straight in longitude/latitude
(segmentized every 0.0005°). Per leg, the dangers' parts near the leg are projected with
pyproj into an azimuthal equidistant projection centred on the leg's midpoint, where shapely
finds the closest points; the distance reported is pyproj.Geod's geodesic (WGS-84) between
those two points, 0 when the leg meets the danger.

Results: target/bench-results/check-peer.json and the generated section `check-peer` of
docs/BENCHMARKS.md (`--no-doc` to skip). Exit status 1 when a cross-check fails.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pyogrio
import pyogrio.raw
import pyproj
import shapely
from pyproj import Geod, Transformer

sys.path.insert(0, str(Path(__file__).resolve().parent))
import doctools  # noqa: E402  (the helpers beside this script)
from peers import CHART, find_plan  # noqa: E402  (the same cell and `plan` lookup)

DRAFT, UKC, CLEARANCE = 2.5, 0.5, 30.0
SAFETY_DEPTH = DRAFT + UKC
WIDE_CORRIDOR = 2000.0
CLEAN_STRETCH = slice(2, 18)  # waypoints 3–18: legs 3–17, no danger within 30 m
CLEARANCE_SEARCH_M = 18_520.0  # encroute_check::CLEARANCE_SEARCH_M
TOLERANCE_M = 1.0
LEG_STEP_M = 50.0
EDGE_STEP_DEG = 0.0005
GDAL_OPTIONS = {"UPDATES": "APPLY"}  # GDAL's default; said rather than relied on

# DANGER_TABLE's classes in its order (the order of precedence) and the test of each.
ALWAYS = ["LNDARE", "SLCONS", "CAUSWY", "DAMCON", "DYKCON", "GATCON", "PONTON", "FLODOC",
          "HULKES", "OFSPLF", "PILPNT", "PYLONS", "MORFAC", "FSHFAC", "UNSARE"]
VALUE_OF_SOUNDING = ["UWTROC", "WRECKS", "OBSTRN"]
DEPTH_RANGE = ["DEPARE", "DRGARE"]
TABLE = ALWAYS + VALUE_OF_SOUNDING + DEPTH_RANGE + ["SOUNDG", "RESARE"]
AWASH_WATLEV = {1, 2, 4, 5}
REFUSED_RESTRN = {7, 14}
NON_DANGEROUS_WRECK_DEPTH = 20.0

GEOD = Geod(ellps="WGS84")
TO_MERCATOR = Transformer.from_crs("EPSG:4326", "EPSG:3395", always_xy=True)


def log(msg: str) -> None:
    """A progress line on stderr."""
    print(msg, file=sys.stderr, flush=True)


def timed(fn: Callable[[], object]) -> float:
    """Wall seconds of one call of fn."""
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


# --------------------------------------------------------------------------------------------
# The route and `plan check`
# --------------------------------------------------------------------------------------------


def waypoints() -> list[tuple[float, float]]:
    """The bench's 51 waypoints as (lon, lat)."""
    return [(-76.40 if i % 2 == 0 else -76.42, 38.40 + 0.0112 * i) for i in range(51)]


def write_route(path: Path, points: list[tuple[float, float]]) -> Path:
    """The route as a GeoJSON Feature with a LineString; returns the path."""
    feature = {"type": "Feature", "properties": {"name": "check bench"},
               "geometry": {"type": "LineString", "coordinates": [list(p) for p in points]}}
    path.write_text(json.dumps(feature))
    return path


def plan_check(plan: Path, route: Path, corridor: float | None = None) -> tuple[float, float, dict]:
    """One `plan check --json` run: wall seconds, CPU seconds of the child, and its report."""
    cmd = [str(plan), "check", str(route), str(CHART), "--draft", str(DRAFT), "--ukc", str(UKC),
           "--clearance", str(CLEARANCE), "--json"]
    if corridor is not None:
        cmd += ["--corridor", str(corridor)]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode not in (0, 7):  # 7: the check found a danger
        raise SystemExit(f"{' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, json.loads(out.stdout)


# --------------------------------------------------------------------------------------------
# The same check with GDAL and shapely
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Danger:
    """One danger as GDAL reads it: class, RCID, row of the table, index in its layer."""

    cls: str
    rcid: int
    rank: int
    order: int
    geometry: shapely.Geometry


Layers = dict[str, tuple[list[str], list[np.ndarray], np.ndarray]]


def read_layers() -> Layers:
    """Field names, field arrays and WKB of every layer of the danger table in the cell."""
    out: Layers = {}
    for layer in table_layers():
        meta, _fids, wkb, fields = pyogrio.raw.read(CHART, layer=layer, **GDAL_OPTIONS)
        out[layer] = (list(meta["fields"]), fields, wkb)
    return out


def table_layers() -> list[str]:
    """The danger table's classes the cell has a layer of (one GDAL open of the cell)."""
    present = {name for name, _ in pyogrio.list_layers(CHART)}
    return [c for c in TABLE if c in present]


def known(value: Any) -> float | None:
    """A number GDAL gives, or None where the chart leaves it unknown."""
    if value is None:
        return None
    v = float(value)
    return None if math.isnan(v) else v


def codes(value: Any) -> set[int]:
    """The values of an enumerated or list attribute (GDAL: a number or a list of strings)."""
    if value is None:
        return set()
    if isinstance(value, (list, tuple, np.ndarray)):
        return {int(v) for v in value}
    v = known(value)
    return set() if v is None else {int(v)}


def value_of_sounding_danger(cls: str, attr: dict[str, Any]) -> bool:
    """UWTROC, WRECKS, OBSTRN: dries, covers and uncovers or awash; or too shallow; or of
    unknown depth (a non-dangerous wreck, CATWRK 1, is taken as 20 m deep)."""
    if codes(attr.get("WATLEV")) & AWASH_WATLEV:
        return True
    depth = known(attr.get("VALSOU"))
    if depth is None and cls == "WRECKS" and codes(attr.get("CATWRK")) == {1}:
        depth = NON_DANGEROUS_WRECK_DEPTH
    return depth is None or depth < SAFETY_DEPTH


def is_danger(cls: str, attr: dict[str, Any]) -> bool:
    """The danger table's test of one feature (SOUNDG is judged per sounding elsewhere)."""
    if cls in ALWAYS:
        return True
    if cls in VALUE_OF_SOUNDING:
        return value_of_sounding_danger(cls, attr)
    if cls in DEPTH_RANGE:
        depth = known(attr.get("DRVAL1"))
        return depth is None or depth < SAFETY_DEPTH
    if cls == "RESARE":
        return bool(codes(attr.get("RESTRN")) & REFUSED_RESTRN)
    raise ValueError(f"{cls} is not in the danger table")


def shallow_soundings(geometry: shapely.Geometry) -> list[shapely.Geometry]:
    """The soundings of a SOUNDG multipoint shallower than the safety depth (depth in Z)."""
    xyz = shapely.get_coordinates(geometry, include_z=True)
    return list(shapely.points(xyz[xyz[:, 2] < SAFETY_DEPTH, :2]))


def select_dangers(layers: Layers) -> list[Danger]:
    """Every danger of the cell for the vessel, in the table's order, then GDAL's order."""
    out = []
    for rank, cls in enumerate(TABLE):
        if cls not in layers:
            continue
        names, fields, wkb = layers[cls]
        rcids = fields[names.index("RCID")]
        for order, (g, rcid) in enumerate(zip(shapely.from_wkb(wkb), rcids)):
            if g is None or g.is_empty:
                continue
            if cls == "SOUNDG":
                out += [Danger(cls, int(rcid), rank, order, p) for p in shallow_soundings(g)]
            elif is_danger(cls, {n: fields[k][order] for k, n in enumerate(names)}):
                out.append(Danger(cls, int(rcid), rank, order, g))
    return out


@dataclass(frozen=True)
class Hit:
    """A danger within reach of a leg: leg (0-based), index into the dangers, metres."""

    leg: int
    danger: int
    distance_m: float


def rhumb_line(a: tuple[float, float], b: tuple[float, float]) -> shapely.LineString:
    """The loxodrome from a to b in lon/lat: straight in World Mercator, ≤ 50 m pieces."""
    (xa, xb), (ya, yb) = TO_MERCATOR.transform([a[0], b[0]], [a[1], b[1]])
    n = max(1, math.ceil(GEOD.line_length([a[0], b[0]], [a[1], b[1]]) / LEG_STEP_M))
    t = np.linspace(0.0, 1.0, n + 1)
    lon, lat = TO_MERCATOR.transform(xa + t * (xb - xa), ya + t * (yb - ya),
                                     direction="INVERSE")
    return shapely.LineString(np.column_stack([lon, lat]))


def search_box(line: shapely.LineString, reach_m: float) -> tuple[float, float, float, float]:
    """The line's box widened by at least reach_m on every side, in degrees."""
    x0, y0, x1, y1 = line.bounds
    dlat = reach_m / 110_000.0  # a degree of latitude is at least 110.57 km
    top = math.radians(max(abs(y0), abs(y1)) + dlat)
    dlon = reach_m / (110_000.0 * math.cos(top))
    return x0 - dlon, y0 - dlat, x1 + dlon, y1 + dlat


def local_projection(lon: float, lat: float) -> Transformer:
    """Lon/lat in degrees to an azimuthal equidistant projection centred on (lon, lat), in
    metres on WGS-84. An explicit PROJ pipeline: `from_crs` with EPSG:4326 costs about 30 ms
    a leg in PROJ's database, more than the geometry."""
    return Transformer.from_pipeline(
        "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad "
        f"+step +proj=aeqd +lat_0={lat!r} +lon_0={lon!r} +ellps=WGS84")


def projected(geoms: np.ndarray, transformer: Transformer) -> np.ndarray:
    """The geometries through a pyproj transformer (2D)."""

    def move(xy: np.ndarray) -> np.ndarray:
        return np.column_stack(transformer.transform(xy[:, 0], xy[:, 1]))

    return shapely.transform(geoms, move)


class RouteChecker:
    """The dangers in an STRtree, measured against legs in geodesic metres."""

    def __init__(self, dangers: list[Danger], route: list[tuple[float, float]]):
        self.dangers = dangers
        self.geoms = np.array([d.geometry for d in dangers], dtype=object)
        self.tree = shapely.STRtree(self.geoms)
        self.legs = [rhumb_line(a, b) for a, b in zip(route, route[1:])]

    def near_leg(self, leg: int, reach_m: float) -> list[Hit]:
        """Every danger within reach_m of one leg, nearest first."""
        line = self.legs[leg]
        box = search_box(line, reach_m)
        idx = self.tree.query(shapely.box(*box))
        if len(idx) == 0:
            return []
        # Clipping to the box keeps every part within reach_m of the leg.
        parts = shapely.segmentize(shapely.clip_by_rect(self.geoms[idx], *box), EDGE_STEP_DEG)
        mid = line.interpolate(0.5, normalized=True)
        aeqd = local_projection(mid.x, mid.y)
        local_leg = projected(np.array([line], dtype=object), aeqd)[0]
        local = projected(parts, aeqd)
        plane = shapely.distance(local_leg, local)
        near = np.flatnonzero(plane <= reach_m + TOLERANCE_M)  # NaN (clipped away) drops out
        metres = self.geodesic(local_leg, local[near], plane[near], aeqd)
        hits = [Hit(leg, int(idx[k]), float(m)) for k, m in zip(near, metres) if m <= reach_m]
        return sorted(hits, key=lambda h: h.distance_m)

    @staticmethod
    def geodesic(leg: shapely.Geometry, parts: np.ndarray, plane: np.ndarray,
                 aeqd: Transformer) -> np.ndarray:
        """Geodesic metres between the closest points of the leg and each part (found in the
        plane); 0 where they meet."""
        if len(parts) == 0:
            return np.zeros(0)
        ends = shapely.get_coordinates(shapely.shortest_line(leg, parts))
        lon, lat = aeqd.transform(ends[:, 0], ends[:, 1], direction="INVERSE")
        _, _, metres = GEOD.inv(lon[0::2], lat[0::2], lon[1::2], lat[1::2])
        return np.where(plane == 0.0, 0.0, metres)

    def near(self, reach_m: float) -> list[list[Hit]]:
        """Every leg's dangers within reach_m."""
        return [self.near_leg(k, reach_m) for k in range(len(self.legs))]

    def clearance(self, hits: list[list[Hit]], reach_m: float) -> Hit | None:
        """The nearest danger to the route, searched farther out (×4 up to 10 NM) when no leg
        has one within reach, as `plan check` does; ties go to the table's order."""

        def order(h: Hit) -> tuple[float, int, int, int]:
            d = self.dangers[h.danger]
            return h.distance_m, d.rank, d.order, h.leg

        def best(hits: list[list[Hit]]) -> Hit | None:
            return min((h for leg in hits for h in leg), key=order, default=None)

        found, r = best(hits), max(reach_m, 100.0)
        while found is None and r < CLEARANCE_SEARCH_M:
            r = min(r * 4.0, CLEARANCE_SEARCH_M)
            found = best(self.near(r))
        return found


def python_check(reach_m: float, route: list[tuple[float, float]]
                 ) -> tuple[dict[str, float], list[Danger], list[list[Hit]], Hit | None]:
    """The whole check in Python: seconds per stage, the dangers, per-leg hits, clearance."""
    t0 = time.perf_counter()
    layers = read_layers()
    t1 = time.perf_counter()
    dangers = select_dangers(layers)
    t2 = time.perf_counter()
    checker = RouteChecker(dangers, route)
    hits = checker.near(reach_m)
    nearest = checker.clearance(hits, reach_m)
    t3 = time.perf_counter()
    times = {"read": t1 - t0, "select": t2 - t1, "check": t3 - t2, "total": t3 - t0}
    return times, dangers, hits, nearest


# --------------------------------------------------------------------------------------------
# Cross-checks
# --------------------------------------------------------------------------------------------


def per_leg_python(dangers: list[Danger], hits: list[list[Hit]]) -> list[dict[tuple, float]]:
    """Per leg: {(class, RCID): nearest distance} (a SOUNDG's soundings fold into one)."""
    out = []
    for leg in hits:
        found: dict[tuple, float] = {}
        for h in leg:
            key = (dangers[h.danger].cls, dangers[h.danger].rcid)
            found[key] = min(found.get(key, math.inf), h.distance_m)
        out.append(found)
    return out


def per_leg_plan(report: dict) -> list[dict[tuple, float]]:
    """The same from `plan check --json` (legs[].dangers[]: class, rcid, distance_m)."""
    out = []
    for leg in report["legs"]:
        found: dict[tuple, float] = {}
        for d in leg["dangers"]:
            key = (d["class"], d["rcid"])
            found[key] = min(found.get(key, math.inf), d["distance_m"])
        out.append(found)
    return out


def cross_check(report: dict, dangers: list[Danger], hits: list[list[Hit]],
                nearest: Hit | None) -> dict[str, Any]:
    """Per-leg sets and distances, and the clearance, of Python against `plan check`."""
    py, rs = per_leg_python(dangers, hits), per_leg_plan(report)
    differences, max_diff, findings, nonzero = [], 0.0, 0, 0
    for leg, (p, r) in enumerate(zip(py, rs), start=1):
        if set(p) != set(r):
            differences.append({"leg": leg, "only_python": sorted(set(p) - set(r)),
                                "only_plan": sorted(set(r) - set(p))})
        for key in set(p) & set(r):
            diff = abs(p[key] - r[key])
            max_diff = max(max_diff, diff)
            findings += 1
            nonzero += r[key] > 0
            if diff > TOLERANCE_M:
                differences.append({"leg": leg, "danger": key, "python_m": p[key],
                                    "plan_m": r[key]})
    rc = report["clearance"]
    pc = None if nearest is None else {
        "distance_m": nearest.distance_m, "leg": nearest.leg + 1,
        "class": dangers[nearest.danger].cls, "rcid": dangers[nearest.danger].rcid}
    clearance_ok = (rc is None and pc is None) or (
        rc is not None and pc is not None
        and abs(rc["distance_m"] - pc["distance_m"]) <= TOLERANCE_M)
    return {
        "legs": len(rs), "legs_python": len(py), "findings": findings, "nonzero": nonzero,
        "max_distance_diff_m": max_diff, "differences": differences,
        "clearance_plan": None if rc is None else {k: rc[k] for k in
                                                   ("distance_m", "leg", "class", "rcid")},
        "clearance_python": pc,
        "ok": not differences and len(py) == len(rs) and clearance_ok,
    }


def clearance_text(c: dict[str, Any]) -> str:
    """The two clearances, `plan check`'s first."""

    def one(x: dict | None) -> str:
        return "none within 10 NM" if x is None else (
            f"{x['distance_m']:.3f} m ({x['class']} {x['rcid']}, leg {x['leg']})")

    rc, pc = c["clearance_plan"], c["clearance_python"]
    diff = "" if rc is None or pc is None else (
        f", {abs(rc['distance_m'] - pc['distance_m']) * 1e3:.1f} mm apart")
    return f"clearance {one(rc)} by `plan check`, {one(pc)} by Python{diff}"


def cross_check_text(name: str, c: dict[str, Any]) -> str:
    """One sentence for a cross-check."""
    verdict = "agree" if c["ok"] else "**DISAGREE**"
    return (f"{name}: {verdict} on {c['legs']} legs ({len(c['differences'])} differences): "
            f"{c['findings']} (leg, class, RCID) findings, {c['nonzero']} of them off the leg "
            f"(distance > 0), largest distance difference "
            f"{c['max_distance_diff_m'] * 1e3:.1f} mm; {clearance_text(c)}.")


# --------------------------------------------------------------------------------------------
# Run, table, document
# --------------------------------------------------------------------------------------------


def measure(plan: Path, route: Path, first_leg: Path, runs: int) -> dict[str, Any]:
    """Best-of-`runs` times of `plan check` (of the route, and of its first leg alone: what
    the process spends whatever the route), of each Python stage and of one GDAL open of
    the cell (`table_layers`: the S-57 driver ingests the cell and its updates on every open,
    and pyogrio opens it once per layer read), and both results."""
    plan_runs = [plan_check(plan, route) for _ in range(runs)]
    first_leg_s = min(plan_check(plan, first_leg)[0] for _ in range(runs))
    open_s = min(timed(table_layers) for _ in range(runs))
    py_runs = [python_check(CLEARANCE, waypoints()) for _ in range(runs)]
    times = [t for t, *_ in py_runs]
    best = {k: min(t[k] for t in times) for k in times[0]}
    _, dangers, hits, nearest = py_runs[-1]
    return {
        "plan_wall_s": min(w for w, _, _ in plan_runs),
        "plan_walls_s": [w for w, _, _ in plan_runs],
        "plan_cpu_s": min(c for _, c, _ in plan_runs),
        "plan_first_leg_s": first_leg_s,
        "python_best_s": best,
        "gdal_open_s": open_s,
        "python_runs_s": times,
        "dangers": len(dangers),
        "layers": len(table_layers()),
        "report": plan_runs[-1][2],
        "python": (dangers, hits, nearest),
    }


def extra_check(plan: Path, path: Path, route: list[tuple[float, float]],
                corridor: float | None) -> dict[str, Any]:
    """An untimed cross-check of one route (file and waypoints) with a corridor (None: the
    30 m clearance)."""
    _, _, report = plan_check(plan, path, corridor=corridor)
    _, dangers, hits, nearest = python_check(corridor or CLEARANCE, route)
    return cross_check(report, dangers, hits, nearest)


def results_table(m: dict[str, Any], runs: int) -> str:
    """The markdown table: plan check, Python's total and stages, and the ratios."""
    ref, py = m["plan_wall_s"], m["python_best_s"]
    rows = [
        [f"`plan check` (one process: start, decoding the whole cell, check; its CPU time "
         f"{doctools.ms(m['plan_cpu_s'])} ms)", doctools.ms(ref), "1"],
        ["— `plan check` of leg 1 alone (start, decoding, classification, one leg)",
         doctools.ms(m["plan_first_leg_s"]), doctools.ratio(m["plan_first_leg_s"] / ref)],
        ["Python, total (one process, imports excluded)", doctools.ms(py["total"]),
         doctools.ratio(py["total"] / ref)],
        [f"— read: pyogrio, the {m['layers']} danger-table layers the cell holds, updates "
         f"applied (one open per layer; one open alone: {doctools.ms(m['gdal_open_s'])} ms)",
         doctools.ms(py["read"]), doctools.ratio(py["read"] / ref)],
        [f"— select: the danger table on GDAL's attributes, WKB to shapely "
         f"({m['dangers']:,} dangers)", doctools.ms(py["select"]),
         doctools.ratio(py["select"] / ref)],
        ["— check: STRtree, 50 legs' corridors, true clearance", doctools.ms(py["check"]),
         doctools.ratio(py["check"] / ref)],
    ]
    return doctools.table(["what", f"best of {runs} (ms)", "× plan check"], rows)


def section(m: dict[str, Any], checks: list[str], args: argparse.Namespace, started: str,
            load: str) -> str:
    """The generated section of docs/BENCHMARKS.md."""
    command = "python3 benches/peers/check_peer.py" + "".join(f" {a}" for a in sys.argv[1:])
    versions = (f"pyogrio {pyogrio.__version__} (GDAL {pyogrio.__gdal_version_string__}), "
                f"shapely {shapely.__version__} (GEOS {shapely.geos_version_string}), "
                f"pyproj {pyproj.__version__} (PROJ {pyproj.proj_version_str})")
    return (f"Run {started} with `{command}`; load at start: `{load}`. {versions}. Times are "
            f"the best of {args.runs} runs; the ratios, not the milliseconds, are what carries "
            "over to another machine.\n\n" + results_table(m, args.runs) + "\n\n"
            + "\n".join(f"- {c}" for c in checks))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--plan", help="the `plan` binary (default: $PLAN, then target/release/plan)")
    ap.add_argument("--runs", type=int, default=5, help="runs of each side (best of; default 5)")
    ap.add_argument("--no-doc", action="store_true", help="do not touch docs/")
    args = ap.parse_args()
    plan = find_plan(args.plan)
    load = doctools.uptime()
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    log(f"check_peer: {load}")
    doctools.RESULTS.mkdir(parents=True, exist_ok=True)
    route = write_route(doctools.RESULTS / "check-route.geojson", waypoints())

    first_leg = write_route(doctools.RESULTS / "check-leg1.geojson", waypoints()[:2])
    m = measure(plan, route, first_leg, max(1, args.runs))
    crossed = {"timed, 30 m corridor": cross_check(m["report"], *m["python"])}
    crossed[f"{WIDE_CORRIDOR:g} m corridor"] = extra_check(plan, route, waypoints(),
                                                           WIDE_CORRIDOR)
    stretch = waypoints()[CLEAN_STRETCH]
    crossed["legs 3–17 alone (numbered 1–15), 30 m corridor"] = extra_check(
        plan, write_route(doctools.RESULTS / "check-stretch.geojson", stretch), stretch, None)
    checks = [cross_check_text(f"Cross-check, {name}", c) for name, c in crossed.items()]

    table = results_table(m, args.runs)
    print(table + "\n\n" + "\n".join(f"- {c}" for c in checks))
    out = doctools.RESULTS / "check-peer.json"
    out.write_text(json.dumps({
        "started_utc": started, "uptime": load, "machine": doctools.machine(),
        **{k: v for k, v in m.items() if k not in ("report", "python")},
        "cross_check": crossed,
    }, indent=1, default=str))
    log(f"check_peer: wrote {out}; {doctools.uptime()}")
    if not args.no_doc:
        doctools.replace_section("check-peer", section(m, checks, args, started, load))
        log(f"check_peer: updated {doctools.DOC}")
    if not all(c["ok"] for c in crossed.values()):
        sys.exit(1)


if __name__ == "__main__":
    main()
