"""encroute against the readers and planners people use today, side by side in one run.

Run by hand (not in CI), from anywhere:

    python3 benches/peers/peers.py                      # the full run: 100, 50 and 25 m
    python3 benches/peers/peers.py --sizes 200 --runs 2 --no-doc   # a quick check

What it does, all in this one process:

1. Decoding US4MD81M (base cell + its three updates): `plan features … --format geojson` and
   GDAL's `ogr2ogr -f GeoJSONSeq` to /dev/null as subprocesses (median wall time, peak RSS),
   and, in this process, `encroute.Chart.open` plus every feature's geometry (WKB) against
   `pyogrio` reading every layer (WKB geometries, GDAL's S-57 driver applying the updates).
2. For each cell size: one navigability grid built by encroute (safety depth 3 m: draft 2.5 m +
   UKC 0.5 m), through the Python package `encroute` if it is installed, else through
   `plan grid --npy` (the NumPy export). Every planner below works on that grid's arrays.
3. The five endpoint pairs of the planner issue, planned by encroute's improved A*, A* and
   Dijkstra (safety weights on, no smoothing), scipy's sparse-graph Dijkstra on the same
   8-connected graph with the same move costs (the exact optimum), scikit-image's
   MCP_Geometric, pyastar2d and (coarse grids only) networkx's astar_path.
4. Every returned path is re-priced with encroute's cost model (sum over moves of the metric
   step length × w(next cell)) and checked: moves to non-adjacent cells, entering blocked cells
   and cutting the corner of a blocked cell are counted and flagged.

Results go to target/bench-results/peers.json, to the generated sections of
docs/BENCHMARKS.md (`--no-doc` to skip) and to docs/bench-planners.png.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import doctools  # noqa: E402  (the helper beside this script)

REPO = doctools.REPO
CHART = REPO / "tests" / "data" / "noaa" / "US4MD81M" / "US4MD81M.000"
DRAFT, UKC = 2.5, 0.5
NM = 1852.0

# The five benchmark pairs of the planner issue: (lat N, lon W) → (lat N, lon W).
PAIRS = [
    ((38.990, 76.370), (38.410, 76.349)),
    ((38.960, 76.453), (38.629, 76.146)),
    ((38.760, 76.524), (38.526, 76.312)),
    ((38.859, 76.280), (38.436, 76.429)),
    ((38.701, 76.174), (38.985, 76.400)),
]

# The eight moves (drow, dcol).
MOVES = [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)]


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def median_time(fn: Callable[[], Any], runs: int, warmup: int = 0) -> tuple[float, list[float], Any]:
    """Median wall time of `runs` calls of `fn` (seconds) after `warmup` untimed calls, every
    time, and the last result."""
    for _ in range(warmup):
        fn()
    times, result = [], None
    for _ in range(max(1, runs)):
        t = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), times, result


# --------------------------------------------------------------------------------------------
# The grid, through the Python package or the CLI
# --------------------------------------------------------------------------------------------


@dataclass
class Grid:
    """One encroute grid as arrays, with the way back to positions and to encroute's planner."""

    size_m: float
    blocked: np.ndarray  # bool (rows, cols)
    weights: np.ndarray  # float32 (rows, cols), inf where blocked
    dx: float  # metres per column
    dy: float  # metres per row
    build_s: float  # time to build (package: Chart.grid; CLI: the whole `plan grid` run)
    source: str
    handle: Any = None  # encroute.Grid when built through the package
    sidecar: dict[str, Any] = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, int]:
        return self.blocked.shape  # type: ignore[return-value]

    def cell_of(self, lat: float, lon: float) -> tuple[int, int]:
        if self.handle is not None:
            rc = self.handle.cell_of(lat, lon)
            if rc is None:
                raise ValueError(f"{lat} N {-lon} W lies outside the grid")
            return int(rc[0]), int(rc[1])
        # CLI: the sidecar's geo-transform in its projection.
        from rasterio.crs import CRS
        from rasterio.warp import transform

        frame = self.sidecar["frame"]
        gt = self.sidecar["geotransform"]
        if frame["kind"] == "metric":
            xs, ys = transform(CRS.from_epsg(4326), CRS.from_proj4(frame["proj4"]), [lon], [lat])
            x, y = xs[0], ys[0]
        else:
            x, y = lon, lat
        col = math.floor((x - gt[0]) / gt[1])
        row = math.floor((y - gt[3]) / gt[5])
        if not (0 <= row < self.shape[0] and 0 <= col < self.shape[1]):
            raise ValueError(f"{lat} N {-lon} W lies outside the grid")
        return row, col

    def center_of(self, row: int, col: int) -> tuple[float, float]:
        if self.handle is not None:
            lat, lon = self.handle.center_of(row, col)
            return float(lat), float(lon)
        from rasterio.crs import CRS
        from rasterio.warp import transform

        frame = self.sidecar["frame"]
        gt = self.sidecar["geotransform"]
        x = gt[0] + (col + 0.5) * gt[1]
        y = gt[3] + (row + 0.5) * gt[5]
        if frame["kind"] != "metric":
            return y, x
        lons, lats = transform(CRS.from_proj4(frame["proj4"]), CRS.from_epsg(4326), [x], [y])
        return lats[0], lons[0]


def have_package() -> bool:
    try:
        import encroute  # noqa: F401

        return hasattr(encroute, "Chart")
    except ImportError:
        return False


def find_plan(explicit: str | None) -> Path:
    """The `plan` binary: --plan, $PLAN, the release build of the workspace, or PATH."""
    candidates = [explicit, os.environ.get("PLAN")]
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        candidates.append(str(Path(target) / "release" / "plan"))
    candidates.append(str(REPO / "target" / "release" / "plan"))
    candidates.append(shutil.which("plan"))
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return Path(c)
    raise SystemExit(
        "no `plan` binary: build it with `cargo build --release --bin plan` or pass --plan PATH"
    )


NO_AREA_POLICY = ["MARCUL", "PRDARE", "OFSPLF", "TSEZNE", "TSELNE", "MIPARE", "ISTZNE",
                  "CTNARE", "ACHARE", "ACHBRT", "PRCARE", "TSSCRS", "DMPGRD", "SPLARE", "SUBTLN",
                  "CBLARE", "PIPARE", "RESTRN=7", "RESTRN=14", "RESTRN=8"]


def grid_via_package(chart: Any, size: float) -> Grid:
    import encroute

    # The paper's setting: no area policy (every class and RESTRN value it blocks or prices
    # allowed), so the grid's costs are the weights the peers get.
    vessel = encroute.Vessel(draft=DRAFT, ukc=UKC, allow_areas=NO_AREA_POLICY)
    t = time.perf_counter()
    g = chart.grid(vessel, cell=size)
    build = time.perf_counter() - t
    dx, dy = g.cell_size_m
    return Grid(
        size_m=size,
        blocked=np.asarray(g.blocked, dtype=bool),
        weights=np.asarray(g.weights, dtype=np.float32),
        dx=float(dx),
        dy=float(dy),
        build_s=build,
        source=f"Python package encroute {getattr(encroute, '__version__', '')}".strip(),
        handle=g,
    )


def grid_via_cli(plan: Path, size: float, workdir: Path) -> Grid:
    prefix = workdir / f"grid{int(size)}"
    cmd = [str(plan), "grid", str(CHART), "--draft", str(DRAFT), "--ukc", str(UKC),
           "--cell", str(size), "--npy", str(prefix), "--json", "--quiet"]
    t = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True)
    build = time.perf_counter() - t
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed: {out.stderr.strip()}")
    sidecar = json.loads(Path(f"{prefix}.json").read_text())
    dx, dy = sidecar["cell_size_m"]
    return Grid(
        size_m=size,
        blocked=np.load(f"{prefix}.blocked.npy").astype(bool),
        weights=np.load(f"{prefix}.weights.npy").astype(np.float32),
        dx=float(dx),
        dy=float(dy),
        build_s=build,
        source="CLI `plan grid --npy` (encroute's Python package not installed)",
        sidecar=sidecar,
    )


def endpoints(grid: Grid) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """The pairs' cells; an endpoint in a blocked cell moves to the nearest free cell (by
    metric distance between centres), as the Rust benchmark does."""
    from scipy.ndimage import distance_transform_edt

    _, (near_r, near_c) = distance_transform_edt(
        grid.blocked, sampling=(grid.dy, grid.dx), return_indices=True
    )

    def cell(lat: float, lon_w: float) -> tuple[int, int]:
        r, c = grid.cell_of(lat, -lon_w)
        if grid.blocked[r, c]:
            r, c = int(near_r[r, c]), int(near_c[r, c])
        return r, c

    return [(cell(*a), cell(*b)) for a, b in PAIRS]


# --------------------------------------------------------------------------------------------
# Checking and measuring a path with encroute's cost model
# --------------------------------------------------------------------------------------------


@dataclass
class PathCheck:
    cost: float  # encroute's cost model; inf when the path enters a blocked cell
    distance_nm: float
    route_nodes: int
    turns: int
    hazards: int
    non_adjacent: int  # moves that are not to one of the 8 neighbours
    blocked_entered: int
    corners_cut: int

    @property
    def valid(self) -> bool:
        return self.non_adjacent == 0 and self.blocked_entered == 0 and self.corners_cut == 0

    def flags(self) -> str:
        out = []
        if self.corners_cut:
            out.append(f"cuts {self.corners_cut} corners")
        if self.blocked_entered:
            out.append(f"enters {self.blocked_entered} blocked cells")
        if self.non_adjacent:
            out.append(f"{self.non_adjacent} non-adjacent moves")
        return ", ".join(out)


def check_path(grid: Grid, path: np.ndarray) -> PathCheck:
    """Re-prices and inspects a grid path given as (n, 2) rows and columns, start first.

    cost = Σ over moves of the metric step length × w(next cell) (paper eq. 1), the objective
    every exact planner here minimises. Distance is the metric length in the grid's conformal
    projection (scale error below 1e-5 over this chart, so it equals the geodesic length to
    that precision). Turns are heading changes above 1° between consecutive moves. Potential
    hazards are encroute's: the distinct blocked cells within one cell (8-neighbourhood) of any
    cell the path touches, where a diagonal move also touches the two cells beside its corner.
    """
    h, w = grid.shape
    p = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    inside = (p[:, 0] >= 0) & (p[:, 0] < h) & (p[:, 1] >= 0) & (p[:, 1] < w)
    if not inside.all():
        raise ValueError("path leaves the grid")
    d = np.diff(p, axis=0)
    cheb = np.abs(d).max(axis=1) if len(d) else np.zeros(0, dtype=np.int64)
    non_adjacent = int((cheb != 1).sum())
    blocked = grid.blocked
    blocked_entered = int(blocked[p[:, 0], p[:, 1]].sum())
    diag = (d[:, 0] != 0) & (d[:, 1] != 0) & (cheb == 1)
    a = p[:-1]
    side1 = np.stack([a[:, 0] + d[:, 0], a[:, 1]], axis=1)[diag]
    side2 = np.stack([a[:, 0], a[:, 1] + d[:, 1]], axis=1)[diag]
    corners_cut = int((blocked[side1[:, 0], side1[:, 1]] | blocked[side2[:, 0], side2[:, 1]]).sum())
    steps = np.hypot(d[:, 0] * grid.dy, d[:, 1] * grid.dx)
    wnext = grid.weights[p[1:, 0], p[1:, 1]].astype(np.float64)
    cost = float((steps * wnext).sum())
    # Turns: angle between consecutive move vectors (metric), above 1°.
    v = np.stack([d[:, 1] * grid.dx, -d[:, 0] * grid.dy], axis=1)
    v = v[np.hypot(v[:, 0], v[:, 1]) > 0]
    turns = 0
    if len(v) > 1:
        ang = np.degrees(np.arctan2(v[:, 1], v[:, 0]))
        dang = np.abs((np.diff(ang) + 180.0) % 360.0 - 180.0)
        turns = int((dang > 1.0).sum())
    # Potential hazards.
    touched = np.concatenate([p, side1, side2]) if len(side1) else p
    flat = np.unique(touched[:, 0] * w + touched[:, 1])
    tr, tc = flat // w, flat % w
    found = []
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            rr, cc = tr + dr, tc + dc
            ok = (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
            rr, cc = rr[ok], cc[ok]
            hit = blocked[rr, cc]
            found.append(rr[hit] * w + cc[hit])
    hazards = int(np.unique(np.concatenate(found)).size)
    return PathCheck(
        cost=cost,
        distance_nm=float(steps.sum()) / NM,
        route_nodes=int(len(p)),
        turns=turns,
        hazards=hazards,
        non_adjacent=non_adjacent,
        blocked_entered=blocked_entered,
        corners_cut=corners_cut,
    )


# --------------------------------------------------------------------------------------------
# The planners
# --------------------------------------------------------------------------------------------


@dataclass
class Result:
    tool: str
    size_m: float
    pair: int
    time_s: float  # median wall time of the call, seconds
    times_s: list[float]
    check: PathCheck | None
    expanded: int | None = None
    expanded_note: str = ""
    search_s: float | None = None  # the planner's own search time, when it reports one
    reported_cost: float | None = None
    error: str = ""


def encroute_planner(grid: Grid, algorithm: str) -> Callable[[tuple[int, int], tuple[int, int]], Any]:
    """encroute's planner through the package: weights on, smoothing off (the grid path)."""

    def run(s: tuple[int, int], g: tuple[int, int]) -> Any:
        return grid.handle.plan(
            grid.center_of(*s), grid.center_of(*g), algorithm, smooth=False, weights=True
        )

    return run


def route_result(tool: str, grid: Grid, pair: int, t: float, ts: list[float], route: Any,
                 s: tuple[int, int], g: tuple[int, int]) -> Result:
    path = np.asarray(route.path, dtype=np.int64)
    m = route.metrics
    if tuple(path[0]) != s or tuple(path[-1]) != g:
        raise RuntimeError(f"{tool}: route runs {tuple(path[0])}→{tuple(path[-1])}, asked {s}→{g}")
    return Result(tool, grid.size_m, pair, t, ts, check_path(grid, path),
                  expanded=int(m["nodes_traversed"]), search_s=float(m["time_ms"]) / 1e3,
                  reported_cost=float(route.cost))


class ScipyGraph:
    """The 8-connected graph of the grid's free cells with encroute's move costs, as a CSR
    matrix for scipy.sparse.csgraph (directed: the cost of a move depends on its target)."""

    def __init__(self, grid: Grid) -> None:
        from scipy.sparse import csr_matrix

        h, w = grid.shape
        free = ~grid.blocked
        fp = np.pad(free, 1, constant_values=False)
        self.index = np.full(h * w, -1, dtype=np.int64)
        self.cells = np.flatnonzero(free.ravel())
        self.index[self.cells] = np.arange(self.cells.size)
        src, dst, cost = [], [], []
        rows, cols = np.nonzero(free)
        for dr, dc in MOVES:
            ok = fp[1 + rows + dr, 1 + cols + dc]
            if dr and dc:
                ok &= fp[1 + rows + dr, 1 + cols] & fp[1 + rows, 1 + cols + dc]
            r, c = rows[ok], cols[ok]
            src.append(self.index[r * w + c])
            dst.append(self.index[(r + dr) * w + c + dc])
            step = math.hypot(dr * grid.dy, dc * grid.dx)
            cost.append(step * grid.weights[r + dr, c + dc].astype(np.float64))
        n = self.cells.size
        self.matrix = csr_matrix(
            (np.concatenate(cost), (np.concatenate(src), np.concatenate(dst))), shape=(n, n)
        )
        self.width = w
        self.edges = int(self.matrix.nnz)

    def run(self, s: tuple[int, int], g: tuple[int, int]) -> tuple[np.ndarray, float, int]:
        from scipy.sparse.csgraph import dijkstra

        si = int(self.index[s[0] * self.width + s[1]])
        gi = int(self.index[g[0] * self.width + g[1]])
        dist, pred = dijkstra(self.matrix, directed=True, indices=si, return_predecessors=True)
        if not np.isfinite(dist[gi]):
            raise RuntimeError("scipy: no path")
        nodes = [gi]
        while nodes[-1] != si:
            nodes.append(int(pred[nodes[-1]]))
        flat = self.cells[np.asarray(nodes[::-1])]
        path = np.stack([flat // self.width, flat % self.width], axis=1)
        return path, float(dist[gi]), int(np.isfinite(dist).sum())


def costs_for_peers(grid: Grid) -> np.ndarray:
    """The cost surface the raster peers get: encroute's weights, inf where blocked."""
    c = grid.weights.astype(np.float64)
    c[grid.blocked] = np.inf
    return c


def plan_all(grid: Grid, args: argparse.Namespace) -> tuple[list[Result], dict[str, float]]:
    """Every planner on every pair of one grid."""
    results: list[Result] = []
    setup: dict[str, float] = {}
    pairs = endpoints(grid)
    runs = args.runs

    def record(tool: str, pair: int, fn: Callable[[], Any], convert: Callable[..., Result],
               n: int = runs) -> None:
        # One untimed call before a tool's first pair (imports, first-touch of its arrays),
        # except for networkx, whose calls take seconds and have nothing to warm up.
        warm = 1 if pair == 0 and n == runs else 0
        try:
            t, ts, out = median_time(fn, n, warm)
            results.append(convert(tool, pair, t, ts, out))
        except Exception as e:  # a peer failing is a result, not a crash of the whole run
            results.append(Result(tool, grid.size_m, pair, float("nan"), [], None, error=str(e)))
            log(f"  {tool} pair {pair + 1}: {e}")

    # encroute
    if grid.handle is not None:
        for algorithm, tool in (("improved-astar", "encroute improved A*"),
                                ("astar", "encroute A*"), ("dijkstra", "encroute Dijkstra"),
                                ("fast", "encroute fast")):
            fn = encroute_planner(grid, algorithm)
            for k, (s, g) in enumerate(pairs):
                record(tool, k, lambda: fn(s, g),
                       lambda tool, k, t, ts, r: route_result(tool, grid, k, t, ts, r, s, g))
        # The fast search on a grid with 8 landmarks (computed once, like scipy's graph).
        t = time.perf_counter()
        marked = grid.handle.with_landmarks(8)
        setup["encroute 8 landmarks"] = time.perf_counter() - t
        for k, (s, g) in enumerate(pairs):
            record("encroute fast + 8 landmarks", k,
                   lambda: marked.plan(grid.center_of(*s), grid.center_of(*g), "fast",
                                       smooth=False, weights=True),
                   lambda tool, k, t, ts, r: route_result(tool, grid, k, t, ts, r, s, g))
        del marked
    # scipy
    t = time.perf_counter()
    sg = ScipyGraph(grid)
    setup["scipy graph build"] = time.perf_counter() - t
    log(f"  scipy graph: {sg.cells.size:,} nodes, {sg.edges:,} edges, "
        f"{setup['scipy graph build']:.2f} s")
    for k, (s, g) in enumerate(pairs):
        def conv(tool: str, k: int, t: float, ts: list[float], out: Any) -> Result:
            path, cost, reached = out
            return Result(tool, grid.size_m, k, t, ts, check_path(grid, path), expanded=reached,
                          expanded_note="all reachable", reported_cost=cost)
        record("scipy dijkstra", k, lambda: sg.run(s, g), conv)
    del sg
    # scikit-image
    from skimage.graph import MCP_Geometric

    costs = costs_for_peers(grid)
    t = time.perf_counter()
    mcp = MCP_Geometric(costs, fully_connected=True, sampling=(grid.dy, grid.dx))
    setup["skimage MCP_Geometric()"] = time.perf_counter() - t
    for k, (s, g) in enumerate(pairs):
        def run_mcp(s: tuple[int, int] = s, g: tuple[int, int] = g) -> Any:
            cum, _ = mcp.find_costs([s], [g])
            return np.asarray(mcp.traceback(g)), float(cum[g]), int(np.isfinite(cum).sum())

        def conv_mcp(tool: str, k: int, t: float, ts: list[float], out: Any) -> Result:
            path, cost, reached = out
            return Result(tool, grid.size_m, k, t, ts, check_path(grid, path), expanded=reached,
                          expanded_note="reached", reported_cost=cost)
        record("skimage MCP_Geometric", k, run_mcp, conv_mcp)
    del mcp
    # pyastar2d
    import pyastar2d

    w32 = costs.astype(np.float32)
    for k, (s, g) in enumerate(pairs):
        def run_pa(s: tuple[int, int] = s, g: tuple[int, int] = g) -> Any:
            p = pyastar2d.astar_path(w32, s, g, allow_diagonal=True)
            if p is None:
                raise RuntimeError("pyastar2d: no path")
            return p

        record("pyastar2d", k, run_pa,
               lambda tool, k, t, ts, p: Result(tool, grid.size_m, k, t, ts, check_path(grid, p)))
    # networkx, coarse grids only
    if grid.size_m >= args.networkx_min_cell:
        import networkx as nx

        t = time.perf_counter()
        G = nx.DiGraph()
        h, w = grid.shape
        free = ~grid.blocked
        rows, cols = np.nonzero(free)
        fp = np.pad(free, 1, constant_values=False)
        for dr, dc in MOVES:
            ok = fp[1 + rows + dr, 1 + cols + dc]
            if dr and dc:
                ok &= fp[1 + rows + dr, 1 + cols] & fp[1 + rows, 1 + cols + dc]
            step = math.hypot(dr * grid.dy, dc * grid.dx)
            r, c = rows[ok], cols[ok]
            wt = step * grid.weights[r + dr, c + dc].astype(np.float64)
            G.add_weighted_edges_from(zip(zip(r.tolist(), c.tolist()),
                                          zip((r + dr).tolist(), (c + dc).tolist()), wt.tolist()))
        setup["networkx graph build"] = time.perf_counter() - t
        dx, dy = grid.dx, grid.dy
        for k, (s, g) in enumerate(pairs):
            def heur(a: tuple[int, int], b: tuple[int, int]) -> float:
                return math.hypot((a[0] - b[0]) * dy, (a[1] - b[1]) * dx)

            def run_nx(s: tuple[int, int] = s, g: tuple[int, int] = g) -> Any:
                return np.asarray(nx.astar_path(G, s, g, heuristic=heur, weight="weight"))

            record("networkx astar_path", k, run_nx,
                   lambda tool, k, t, ts, p: Result(tool, grid.size_m, k, t, ts,
                                                    check_path(grid, p)),
                   n=args.networkx_runs)
        del G
    return results, setup


# --------------------------------------------------------------------------------------------
# Decoding
# --------------------------------------------------------------------------------------------


def run_subprocess(cmd: list[str], runs: int) -> dict[str, Any]:
    """Median wall time, median CPU time (user + system) and peak RSS of a command whose
    stdout goes to /dev/null (after one warm-up run)."""
    times, cpu, peak = [], [], 0
    for i in range(runs + 1):
        with open(os.devnull, "wb") as null:
            t = time.perf_counter()
            proc = subprocess.Popen(cmd, stdout=null, stderr=subprocess.PIPE)
            _, status, usage = os.wait4(proc.pid, 0)
            elapsed = time.perf_counter() - t
            err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
            proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {err.strip()[:300]}")
        if i > 0:
            times.append(elapsed)
            cpu.append(usage.ru_utime + usage.ru_stime)
        peak = max(peak, usage.ru_maxrss * 1024)
    return {"time_s": statistics.median(times), "times_s": times,
            "cpu_s": statistics.median(cpu), "peak_rss": peak}


def decode_all(args: argparse.Namespace, plan: Path | None) -> dict[str, Any]:
    chart_files = sorted(CHART.parent.glob("US4MD81M.*"))
    out: dict[str, Any] = {
        "bytes": sum(p.stat().st_size for p in chart_files),
        "files": [p.name for p in chart_files],
        "rows": [],
    }
    runs = args.decode_runs
    if plan is not None:
        r = run_subprocess([str(plan), "features", str(CHART), "--format", "geojson",
                            "--quiet"], runs)
        out["rows"].append({"tool": "encroute `plan features --format geojson`", "kind": "cli",
                            **r})
        log(f"  plan features: {r['time_s'] * 1e3:.1f} ms")
    ogr = shutil.which("ogr2ogr")
    if ogr:
        ver = subprocess.run([ogr, "--version"], capture_output=True, text=True).stdout.strip()
        r = run_subprocess([ogr, "-f", "GeoJSONSeq", "/vsistdout/", str(CHART)], runs)
        out["rows"].append({"tool": f"`ogr2ogr -f GeoJSONSeq` ({ver.split(',')[0]})",
                            "kind": "cli", **r})
        log(f"  ogr2ogr: {r['time_s'] * 1e3:.1f} ms")
    if have_package():
        import encroute

        def enc() -> int:
            chart = encroute.Chart.open(str(CHART))
            n = 0
            for f in chart.features():
                g = f.geometry
                if g is not None:
                    wkb = g.wkb  # a property of bytes
                    assert len(wkb) > 0
                n += 1
            return n

        t, ts, n = median_time(enc, runs)
        out["rows"].append({"tool": "encroute `Chart.open` + every geometry as WKB (in process)",
                            "kind": "inproc", "time_s": t, "times_s": ts, "features": n})
        log(f"  encroute Chart.open: {t * 1e3:.1f} ms ({n} features)")
    try:
        import pyogrio
        import pyogrio.raw

        def ogr_read() -> int:
            n = 0
            for name, _ in pyogrio.list_layers(str(CHART)):
                _, _, geometry, fields = pyogrio.raw.read(str(CHART), layer=name)
                n += len(fields[0]) if fields else (0 if geometry is None else len(geometry))
            return n

        t, ts, n = median_time(ogr_read, runs)
        out["rows"].append({
            "tool": f"pyogrio {pyogrio.__version__} (GDAL {pyogrio.__gdal_version_string__}) "
                    "reading every layer (in process)",
            "kind": "inproc", "time_s": t, "times_s": ts, "features": n})
        log(f"  pyogrio: {t * 1e3:.1f} ms ({n} rows)")
    except ImportError:
        log("  pyogrio not installed: skipped")
    return out


# --------------------------------------------------------------------------------------------
# Tables, plot, document
# --------------------------------------------------------------------------------------------


ORDER = ["encroute improved A*", "encroute A*", "encroute Dijkstra", "encroute fast",
         "encroute fast + 8 landmarks", "scipy dijkstra", "skimage MCP_Geometric", "pyastar2d",
         "networkx astar_path"]


def summarise(results: list[Result], size: float) -> list[dict[str, Any]]:
    """One row per tool for one cell size: sums over the five pairs, cost ratios to the
    scipy optimum per pair (min–max)."""
    opt = {r.pair: r.check.cost for r in results
           if r.size_m == size and r.tool == "scipy dijkstra" and r.check}
    rows = []
    for tool in ORDER:
        rs = [r for r in results if r.size_m == size and r.tool == tool]
        if not rs:
            continue
        ok = [r for r in rs if r.check is not None]
        rel = [r.check.cost / opt[r.pair] for r in ok if r.pair in opt]
        row = {
            "tool": tool,
            "pairs": len(ok),
            "failed": len(rs) - len(ok),
            "time_s": sum(r.time_s for r in ok),
            "search_s": sum(r.search_s for r in ok) if ok and all(r.search_s is not None
                                                                    for r in ok) else None,
            "rel_min": min(rel) if rel else float("nan"),
            "rel_max": max(rel) if rel else float("nan"),
            "distance_nm": sum(r.check.distance_nm for r in ok),
            "route_nodes": sum(r.check.route_nodes for r in ok),
            "turns": sum(r.check.turns for r in ok),
            "hazards": sum(r.check.hazards for r in ok),
            "corners_cut": sum(r.check.corners_cut for r in ok),
            "blocked_entered": sum(r.check.blocked_entered for r in ok),
            "non_adjacent": sum(r.check.non_adjacent for r in ok),
            "expanded": (sum(r.expanded for r in ok) if ok and all(r.expanded is not None
                                                                   for r in ok) else None),
            "expanded_note": ok[0].expanded_note if ok else "",
        }
        rows.append(row)
    return rows


def rel_text(row: dict[str, Any]) -> str:
    lo, hi = row["rel_min"], row["rel_max"]
    if lo != lo:
        return "–"
    if abs(hi - 1) < 1e-9 and abs(lo - 1) < 1e-9:
        return "1 (optimal)"

    def f(x: float) -> str:
        return f"{x:.6f}" if abs(x - 1) < 1e-3 else f"{x:.3f}"

    return f(lo) if abs(hi - lo) < 5e-7 else f"{f(lo)} – {f(hi)}"


def flags_text(row: dict[str, Any]) -> str:
    out = []
    if row["corners_cut"]:
        out.append(f"**cuts {row['corners_cut']} corners**")
    if row["blocked_entered"]:
        out.append(f"**enters {row['blocked_entered']} blocked cells**")
    if row["non_adjacent"]:
        out.append(f"**{row['non_adjacent']} non-adjacent moves**")
    if row["failed"]:
        out.append(f"**{row['failed']} pairs failed**")
    return ", ".join(out) or "valid"


def planner_tables(report: dict[str, Any]) -> str:
    parts = []
    for size_rep in report["sizes"]:
        size = size_rep["size_m"]
        rows = size_rep["summary"]
        ref = next((r for r in rows if r["tool"] == "encroute improved A*"), None)
        h, w = size_rep["shape"]
        parts.append(
            f"**{size:g} m** — {h:,} × {w:,} = {h * w:,} cells, {size_rep['free']:,} free; "
            f"grid from {size_rep['source']} in {size_rep['build_s']:.2f} s. "
            + ", ".join(f"{k}: {v:.2f} s" for k, v in size_rep["setup"].items())
            + " (once per grid, not in the times below)."
        )
        header = ["planner", "time, 5 pairs (ms)", "× improved A*", "cost / optimum",
                  "path check", "distance (NM)", "route nodes", "turns", "potential hazards",
                  "nodes expanded"]
        body = []
        for r in rows:
            t = r["time_s"]
            times = doctools.ms(t)
            if r["search_s"] is not None:
                times += f" (search {doctools.ms(r['search_s'])})"
            rat = "1" if r is ref else (doctools.ratio(t / ref["time_s"]) if ref and
                                        ref["time_s"] > 0 else "–")
            exp = "–" if r["expanded"] is None else f"{r['expanded']:,}"
            if r["expanded"] is not None and r["expanded_note"]:
                exp += f" ({r['expanded_note']})"
            body.append([r["tool"], times, rat, rel_text(r), flags_text(r),
                         f"{r['distance_nm']:.2f}", f"{r['route_nodes']:,}", f"{r['turns']:,}",
                         f"{r['hazards']:,}", exp])
        parts.append(doctools.table(header, body))
    return "\n\n".join(parts)


def pair_tables(report: dict[str, Any]) -> str:
    header = ["cell", "pair", "start cell → goal cell", "planner", "time (ms)", "cost (m)",
              "cost / optimum", "NM", "nodes", "turns", "hazards", "expanded", "check"]
    body = []
    for size_rep in report["sizes"]:
        opt = {r["pair"]: r["check"]["cost"] for r in size_rep["results"]
               if r["tool"] == "scipy dijkstra" and r["check"]}
        for r in sorted(size_rep["results"], key=lambda r: (r["pair"], ORDER.index(r["tool"]))):
            c = r["check"]
            ends = size_rep["endpoints"][r["pair"]]
            if c is None:
                body.append([f"{r['size_m']:g} m", r["pair"] + 1, "", r["tool"], "–", "–", "–",
                             "–", "–", "–", "–", "–", f"failed: {r['error']}"])
                continue
            chk = PathCheck(**c)
            body.append([
                f"{r['size_m']:g} m", r["pair"] + 1, f"{tuple(ends[0])} → {tuple(ends[1])}",
                r["tool"], doctools.ms(r["time_s"]), f"{c['cost']:,.1f}",
                f"{c['cost'] / opt[r['pair']]:.6f}" if r["pair"] in opt else "–",
                f"{c['distance_nm']:.3f}", c["route_nodes"], c["turns"], c["hazards"],
                "–" if r["expanded"] is None else f"{r['expanded']:,}",
                chk.flags() or "valid"])
    return doctools.table(header, body)


def decode_table(dec: dict[str, Any]) -> str:
    mb = dec["bytes"] / 1e6
    header = ["reader", "median wall (ms)", "median CPU (ms)", "MB/s (wall)", "peak RSS (MB)",
              "× slower than encroute"]
    body = []
    by_kind: dict[str, float] = {}
    for r in dec["rows"]:
        if r["tool"].startswith("encroute"):
            by_kind[r["kind"]] = r["time_s"]
    for r in dec["rows"]:
        ref = by_kind.get(r["kind"])
        rat = "1" if r["tool"].startswith("encroute") else (
            doctools.ratio(r["time_s"] / ref) if ref else "–")
        rss = f"{r['peak_rss'] / 1e6:.0f}" if "peak_rss" in r else "(in process)"
        cpu = doctools.ms(r["cpu_s"]) if "cpu_s" in r else "–"
        body.append([r["tool"], doctools.ms(r["time_s"]), cpu, f"{mb / r['time_s']:.0f}", rss,
                     rat])
    return (f"US4MD81M.000 with its updates: {', '.join(dec['files'])}, "
            f"{dec['bytes']:,} bytes together.\n\n" + doctools.table(header, body))


def plot(report: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5), dpi=110)
    for tool in ORDER:
        xs, ys, rels, cuts = [], [], [], 0
        for s in report["sizes"]:
            row = next((r for r in s["summary"] if r["tool"] == tool and not r["failed"]), None)
            if row:
                xs.append(s["shape"][0] * s["shape"][1])
                ys.append(row["time_s"] * 1e3)
                rels += [row["rel_min"], row["rel_max"]]
                cuts += row["corners_cut"] + row["blocked_entered"] + row["non_adjacent"]
        if xs:
            label = tool
            rels = [r for r in rels if r == r]
            if rels and (max(rels) > 1 + 1e-6 or min(rels) < 1 - 1e-6):
                label += f" (cost {min(rels):.2f}–{max(rels):.2f}× optimum)"
            if cuts:
                label += " (breaks the move rules)"
            ax.plot(xs, ys, marker="o", label=label)
    for name, pts in report.get("criterion_points", {}).items():
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="s", linestyle="--", label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("grid cells (US4MD81M at 100, 50, 25 m)")
    ax.set_ylabel("time for the five pairs (ms)")
    ax.set_title("Planners on the same grid and costs (lower is faster)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def criterion_points() -> dict[str, list[tuple[int, float]]]:
    """The pathfinding crate's times from the planner's criterion bench, when it has run:
    {label: [(cells, ms for five pairs)]}; cells from the peers' grids of the same size."""
    import criterion_tables

    out: dict[str, list[tuple[int, float]]] = {}
    for b in criterion_tables.load():
        if b["group"].startswith("five-pairs/") and b["function"].startswith("pathfinding"):
            out.setdefault(f"{b['function']} crate (criterion)", []).append(
                (b["size_m"], b["median_s"] * 1e3))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--sizes", default="100,50,25", help="cell sizes in metres (default 100,50,25)")
    ap.add_argument("--runs", type=int, default=5, help="runs per planner and pair (median)")
    ap.add_argument("--decode-runs", type=int, default=7, help="runs per reader (median)")
    ap.add_argument("--networkx-min-cell", type=float, default=100.0,
                    help="run networkx only on cells at least this large (default 100 m)")
    ap.add_argument("--networkx-runs", type=int, default=3)
    ap.add_argument("--plan", help="the `plan` binary (default: the workspace's release build)")
    ap.add_argument("--cli", action="store_true",
                    help="build the grid through `plan grid --npy` even if the package is there")
    ap.add_argument("--no-decode", action="store_true")
    ap.add_argument("--no-doc", action="store_true", help="do not touch docs/")
    args = ap.parse_args()

    started = time.time()
    report: dict[str, Any] = {
        "machine": doctools.machine(),
        "uptime_start": doctools.uptime(),
        "started_utc": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(started)),
        "sizes": [],
    }
    log(f"peers: {report['uptime_start']}")
    use_package = have_package() and not args.cli
    try:
        plan: Path | None = find_plan(args.plan)
    except SystemExit as e:
        if not use_package:
            raise
        log(f"peers: {e}; decoding through the CLI skipped")
        plan = None
    if not args.no_decode:
        log("decoding US4MD81M")
        report["decode"] = decode_all(args, plan)
    chart = None
    if use_package:
        import encroute

        chart = encroute.Chart.open(str(CHART))
    with tempfile.TemporaryDirectory(prefix="encroute-peers-") as tmp:
        for size in [float(s) for s in args.sizes.split(",") if s.strip()]:
            log(f"grid {size:g} m")
            assert plan is not None or use_package
            grid = grid_via_package(chart, size) if use_package else grid_via_cli(
                plan, size, Path(tmp))  # type: ignore[arg-type]
            if grid.handle is None:
                log("  encroute's planners need the Python package: only the peers run")
            results, setup = plan_all(grid, args)
            ends = endpoints(grid)
            report["sizes"].append({
                "size_m": size,
                "shape": list(grid.shape),
                "free": int((~grid.blocked).sum()),
                "source": grid.source,
                "build_s": grid.build_s,
                "setup": setup,
                "endpoints": [[list(a), list(b)] for a, b in ends],
                "results": [{**asdict(r), "check": asdict(r.check) if r.check else None}
                            for r in results],
                "summary": summarise(results, size),
            })
            for row in report["sizes"][-1]["summary"]:
                log(f"  {row['tool']:24} {row['time_s'] * 1e3:10.1f} ms  cost/opt "
                    f"{rel_text(row):>18}  {flags_text(row)}")
            del grid
    report["uptime_end"] = doctools.uptime()
    report["elapsed_s"] = time.time() - started
    doctools.RESULTS.mkdir(parents=True, exist_ok=True)
    out = doctools.RESULTS / "peers.json"
    out.write_text(json.dumps(report, indent=1))
    log(f"peers: wrote {out} ({report['elapsed_s']:.0f} s); {report['uptime_end']}")
    if args.no_doc:
        return
    try:
        report["criterion_points"] = {
            name: [(next((s["shape"][0] * s["shape"][1] for s in report["sizes"]
                          if s["size_m"] == sz), 0), t) for sz, t in pts]
            for name, pts in criterion_points().items()}
        for name in list(report["criterion_points"]):
            report["criterion_points"][name] = [p for p in report["criterion_points"][name]
                                                if p[0] > 0]
    except Exception as e:  # the criterion numbers are optional in the plot
        log(f"peers: no criterion points in the plot ({e})")
    png = REPO / "docs" / "bench-planners.png"
    plot(report, png)
    note = (f"Run {report['started_utc']}, {report['elapsed_s'] / 60:.1f} min; load at start: "
            f"`{report['uptime_start']}`, at end: `{report['uptime_end']}`.")
    if "decode" in report:
        doctools.replace_section("peers-decode", note + "\n\n" + decode_table(report["decode"]))
    doctools.replace_section("peers-planners", note + "\n\n" + planner_tables(report))
    doctools.replace_section(
        "peers-pairs",
        "<details><summary>Every pair, every planner</summary>\n\n" + pair_tables(report)
        + "\n\n</details>")
    log(f"peers: updated {doctools.DOC} and {png}")


if __name__ == "__main__":
    main()
