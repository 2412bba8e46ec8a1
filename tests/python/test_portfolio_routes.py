"""Portfolio routes of `plan route DIR` checked against the charts as GDAL reads them.

`plan route` without `--cell` opens its charts as a portfolio: it picks the cells the route
needs and plans each stretch at the resolution its largest-scale chart calls for. This test
runs the release binary given in ENCROUTE_PLAN on two routes — into Annapolis harbour over an
approach and a harbour cell, and along Lake Ontario over NOAA's Great Lakes exchange set — and
checks each leg the way an ECDIS shows the charts: every part of a leg is governed by the
largest-scale cell whose M_COVR CATCOV 1 coverage holds it (read with pyogrio, updates applied
as GDAL does; cells cancelled by an update are left out), and that part must not meet that
cell's land, its depth or dredged areas shallower than the safety depth (or of unknown depth),
or its obstructions, wrecks and rocks shallower than the safety depth (or of unknown depth).
The route's `min_clearance_m` (the vector check's true clearance) is checked too: no danger
GDAL gives of a governing cell lies nearer the route, and the danger it names is at that
distance on GDAL's geometry, within 1 m. Every cell is read once.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import pyogrio
import pyogrio.raw
import pytest
import shapely
from shapely.geometry import LineString, shape
import shapely.ops
from shapely.ops import unary_union

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
GREAT_LAKES = DATA / "noaa-great-lakes" / "ENC_ROOT"
ANNAPOLIS = [DATA / "noaa" / "US4MD81M" / "US4MD81M.000", DATA / "noaa-cells" / "US5MD1MC" / "US5MD1MC.000"]
DRAFT, UKC = 2.5, 0.5
SAFETY_DEPTH = DRAFT + UKC
# GDAL's S-57 driver applies the update files beside a base cell; say so rather than rely on it.
GDAL_OPTIONS = {"UPDATES": "APPLY"}

ROUTES = {
    "annapolis": (ANNAPOLIS, (38.930, -76.400), (38.9762, -76.4768)),
    "lake-ontario": ([GREAT_LAKES], (43.3420, -78.7170), (43.9508, -76.1205)),
}


def plan_binary() -> str:
    path = os.environ.get("ENCROUTE_PLAN")
    if not path:
        pytest.skip("ENCROUTE_PLAN is not set (scripts/test sets it to the release binary)")
    return path


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("index-cache")


def plan(*args: str, cache: Path) -> str:
    env = {**os.environ, "ENCROUTE_CACHE_DIR": str(cache)}
    out = subprocess.run([plan_binary(), *args], capture_output=True, text=True, env=env, check=False)
    assert out.returncode == 0, out.stderr
    return out.stdout


def read(path: Path, layer: str) -> tuple[list[str], list, list]:
    """Field names, field arrays and geometries (shapely) of a layer, as GDAL reads it."""
    meta, _fids, wkb, fields = pyogrio.raw.read(path, layer=layer, **GDAL_OPTIONS)
    geometries = [] if wkb is None else list(shapely.from_wkb(wkb))
    return list(meta["fields"]), fields, geometries


def unknown_or_below(value, limit: float) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value)) or float(value) < limit


@dataclass
class Cell:
    """One chart cell as GDAL reads it: scale, coverage, and (read on first use) its dangers."""

    path: Path
    scale: int
    coverage: shapely.Geometry

    @property
    def name(self) -> str:
        return self.path.stem

    @cached_property
    def dangers(self) -> list[tuple[str, int, shapely.Geometry]]:
        """(class, RCID, geometry) of every danger to a vessel of the safety depth."""
        layers = {name for name, _ in pyogrio.list_layers(self.path)}
        out = []
        for layer, attribute in (("LNDARE", None), ("DEPARE", "DRVAL1"), ("DRGARE", "DRVAL1"),
                                 ("OBSTRN", "VALSOU"), ("WRECKS", "VALSOU"), ("UWTROC", "VALSOU")):
            if layer not in layers:
                continue
            names, fields, geometries = read(self.path, layer)
            rcid = fields[names.index("RCID")]
            values = fields[names.index(attribute)] if attribute in names else [None] * len(geometries)
            for g, r, v in zip(geometries, rcid, values):
                if g is None or g.is_empty:
                    continue
                if attribute is None or unknown_or_below(v, SAFETY_DEPTH):
                    out.append((layer, int(r), g))
        return out

    @cached_property
    def index(self) -> shapely.STRtree:
        return shapely.STRtree([g for _, _, g in self.dangers])


def open_cell(path: Path) -> Cell | None:
    """The cell's compilation scale (DSID DSPM CSCL) and CATCOV 1 coverage; None without any."""
    names, fields, geometries = read(path, "M_COVR")
    catcov = fields[names.index("CATCOV")]
    polygons = [g for g, c in zip(geometries, catcov) if int(c) == 1 and g is not None]
    if not polygons:
        return None
    dsid_names, dsid, _ = read(path, "DSID")
    scale = int(dsid[dsid_names.index("DSPM_CSCL")][0])
    return Cell(path, scale, shapely.make_valid(unary_union(polygons)))


def base_cells(paths: list[Path], cache: Path) -> list[Path]:
    """The base cells under `paths`, without those an update cancelled (`plan info --json`)."""
    cells: list[Path] = []
    for p in paths:
        if p.is_dir():
            info = json.loads(plan("info", str(p), "--json", cache=cache))
            cancelled = {Path(c["path"]).name for c in info["cancelled"]}
            assert len(cancelled) == len(info["cancelled"]) > 0
            cells += [c for c in sorted(p.rglob("*.000")) if c.name not in cancelled]
        else:
            cells.append(p)
    return cells


@pytest.fixture(scope="module")
def cells(cache: Path) -> dict[Path, Cell]:
    """Every cell the two routes' charts hold, read once (coverage now, dangers when needed)."""
    out = {}
    for charts, _, _ in ROUTES.values():
        for path in base_cells(charts, cache):
            if path not in out and (cell := open_cell(path)) is not None:
                out[path] = cell
    return out


def route_line(charts: list[Path], start: tuple[float, float], goal: tuple[float, float],
               out: Path, cache: Path) -> tuple[LineString, dict]:
    """The planned route's line and its GeoJSON properties (the checked report)."""
    plan("route", *map(str, charts), "--from", f"{start[0]},{start[1]}", "--to", f"{goal[0]},{goal[1]}",
         "--draft", str(DRAFT), "--ukc", str(UKC), "--out", str(out), "--quiet", cache=cache)
    feature = json.loads(out.read_text())["features"][0]
    line = shape(feature["geometry"])
    assert isinstance(line, LineString) and len(line.coords) >= 2
    return line, feature["properties"]


def metres(a: shapely.Geometry, b: shapely.Geometry) -> float:
    """The distance between two nearby geometries in metres: both in a local plane at their
    nearest points, scaled by WGS-84's radii of curvature there (millimetres over a few km)."""
    p, _ = shapely.ops.nearest_points(a, b)
    lon0, lat0 = p.x, p.y
    ae, e2 = 6378137.0, 0.00669437999014
    w = 1 - e2 * math.sin(math.radians(lat0)) ** 2
    east = ae / math.sqrt(w) * math.cos(math.radians(lat0)) * math.pi / 180
    north = ae * (1 - e2) / w**1.5 * math.pi / 180

    def local(g: shapely.Geometry) -> shapely.Geometry:
        return shapely.transform(g, lambda xy: (xy - [lon0, lat0]) * [east, north])

    return float(local(a).distance(local(b)))


def named_danger(cell: Cell, danger: dict) -> shapely.Geometry:
    """The danger `plan route` names, as GDAL reads it (only the shallow soundings of a
    SOUNDG, which is a danger sounding by sounding)."""
    names, fields, geometries = read(cell.path, danger["class"])
    rcids = [int(r) for r in fields[names.index("RCID")]]
    geometry = geometries[rcids.index(danger["rcid"])]
    if danger["class"] == "SOUNDG":
        shallow = [q for q in shapely.get_parts(geometry)
                   if shapely.get_coordinates(q, include_z=True)[0][2] < SAFETY_DEPTH]
        geometry = shapely.MultiPoint(shallow)
    return geometry


@pytest.mark.parametrize("name", list(ROUTES))
def test_every_leg_avoids_the_governing_cells_dangers(
    name: str, cells: dict[Path, Cell], cache: Path, tmp_path: Path
) -> None:
    charts, start, goal = ROUTES[name]
    line, props = route_line(charts, start, goal, tmp_path / f"{name}.geojson", cache)
    (lon0, lat0), (lon1, lat1) = line.coords[0], line.coords[-1]
    assert math.dist((lat0, lon0), start) < 0.01 and math.dist((lat1, lon1), goal) < 0.01
    mine = set(base_cells(charts, cache))
    # Largest scale first (smallest denominator), as an ECDIS draws them.
    ranked = sorted((c for p, c in cells.items() if p in mine and c.coverage.intersects(line)),
                    key=lambda c: (c.scale, c.name))
    governed: dict[str, float] = {}
    parts: list[tuple[Cell, shapely.Geometry]] = []
    hits: list[str] = []
    for a, b in zip(line.coords, line.coords[1:]):
        remaining: shapely.Geometry = LineString([a, b])
        for cell in ranked:
            if remaining.is_empty or remaining.length < 1e-12:
                break
            part = remaining.intersection(cell.coverage)
            if part.is_empty:
                continue
            governed[cell.name] = governed.get(cell.name, 0.0) + part.length
            parts.append((cell, part))
            for i in cell.index.query(part, predicate="intersects"):
                layer, rcid, geometry = cell.dangers[i]
                hits.append(f"leg {a}→{b} meets {layer} RCID {rcid} of {cell.name} "
                            f"at {part.intersection(geometry).wkt[:120]}")
            remaining = remaining.difference(cell.coverage)
        assert remaining.is_empty or remaining.length < 1e-9, f"leg {a}→{b} leaves every coverage"
    assert not hits, f"{len(hits)} legs meet a danger: " + "; ".join(hits[:5])
    assert governed, "no cell governs the route"
    # The true clearance: no danger GDAL gives of a governing cell (within about 2 km) is
    # nearer than it, and the danger named is at that distance on GDAL's geometry.
    clearance, danger = props["min_clearance_m"], props["nearest_danger"]
    nearest = min((metres(part, cell.dangers[i][2])
                   for cell, part in parts for i in cell.index.query(part.buffer(0.02))),
                  default=math.inf)
    assert clearance <= nearest + 1.0, (clearance, nearest)
    cell = next(c for c in cells.values() if c.name == danger["cell"] and c.path in mine)
    assert metres(line, named_danger(cell, danger)) == pytest.approx(clearance, abs=1.0), danger
    if name == "annapolis":
        # The harbour end lies in the 1:12,000 harbour cell, which governs it over the approach.
        assert {"US5MD1MC", "US4MD81M"} <= set(governed)
    else:
        assert len(governed) >= 2, governed
