"""`plan features` against GDAL's S-57 driver (through pyogrio), end to end.

A light, independent cross-check of the command line's GeoJSON on every NOAA cell in
tests/data/noaa (updates applied by both sides): the same features per class, the same
identifiers, a sample of attribute values, and the same geometry (bounds within 1e-7 degrees,
polygon area within 1e-6 relative, same number of points). The exhaustive feature-by-feature
parity lives in the s57 crate's Rust tests; this one drives the release binary given in
ENCROUTE_PLAN, as a user would.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
from collections import Counter, defaultdict
from pathlib import Path

import pyogrio
import pyogrio.raw
import pytest
import shapely
from shapely.geometry import shape

ROOT = Path(__file__).resolve().parents[2]
NOAA = ROOT / "tests" / "data" / "noaa"
CELLS = sorted(NOAA.glob("*/*.000"))
# Fields GDAL adds that are not S-57 attributes, and the identifiers compared one by one.
IDENTIFIERS = ["RCID", "PRIM", "GRUP", "OBJL", "RVER", "AGEN", "FIDN", "FIDS", "LNAM"]
NOT_ATTRIBUTES = set(IDENTIFIERS) | {"LNAM_REFS", "FFPT_RIND"}
SAMPLE_PER_CLASS = 25


def plan_binary() -> str:
    path = os.environ.get("ENCROUTE_PLAN")
    if not path:
        pytest.skip("ENCROUTE_PLAN is not set (scripts/test sets it to the release binary)")
    return path


def plan_features(cell: Path) -> list[dict]:
    out = subprocess.run(
        [plan_binary(), "features", str(cell), "--format", "geojson", "--quiet"],
        check=True,
        capture_output=True,
    )
    doc = json.loads(out.stdout)
    assert doc["type"] == "FeatureCollection"
    return doc["features"]


def gdal_layers(cell: Path) -> list[str]:
    return [name for name, _ in pyogrio.list_layers(cell) if name != "DSID"]


def sample(items: list, n: int) -> list:
    """At most n items, spread evenly over the list (deterministic)."""
    if len(items) <= n:
        return items
    step = len(items) / n
    return [items[int(i * step)] for i in range(n)]


def normalise(value):
    """GDAL's value in the form `plan features` writes it: lists as "a,b" text, numbers as
    numbers, empty as None."""
    if value is None:
        return None
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, list):
        return ",".join(str(v) for v in value) if value else None
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, str) and value == "":
        return None
    return value


def same_value(ours, theirs) -> bool:
    if isinstance(ours, (int, float)) and not isinstance(ours, bool):
        try:
            return math.isclose(float(ours), float(theirs), rel_tol=1e-12, abs_tol=1e-12)
        except (TypeError, ValueError):
            return False
    return str(ours) == str(theirs)


def point_count(geom) -> int:
    return int(shapely.get_num_coordinates(geom))


def read_gdal(cell: Path) -> dict[str, tuple[list[str], list, object]]:
    """Every feature layer of the cell as GDAL reads it: field names, field arrays, WKB."""
    layers = {}
    for name in gdal_layers(cell):
        meta, _fids, geometry, fields = pyogrio.raw.read(cell, layer=name)
        names = list(meta["fields"])
        rows = len(fields[names.index("RCID")])
        # Layers of classes without geometry (C_AGGR, C_ASSO) have no geometry column.
        layers[name] = (names, fields, [None] * rows if geometry is None else geometry)
    return layers


@pytest.fixture(scope="module", params=CELLS, ids=[c.stem for c in CELLS])
def cell(request):
    cell = request.param
    return cell, plan_features(cell), read_gdal(cell)


def test_there_are_cells_to_check():
    assert {c.stem for c in CELLS} >= {"US4MD81M", "US5AK5SI", "US5AK5SJ", "US5AK5QG"}


def test_same_features_per_class(cell):
    _path, features, gdal = cell
    ours = Counter(f["properties"]["class"] for f in features)
    theirs = Counter({name: len(geometry) for name, (_, _, geometry) in gdal.items()})
    theirs = +theirs  # GDAL may list empty layers
    assert ours == theirs


def test_identifiers_attributes_and_geometry_match_gdal(cell):
    path, features, gdal = cell
    by_class: dict[str, list[dict]] = defaultdict(list)
    for f in features:
        by_class[f["properties"]["class"]].append(f)
    checked = attributes = polygons = 0
    mismatches: list[str] = []
    for layer, (names, fields, geometry) in gdal.items():
        rcid = fields[names.index("RCID")]
        rows = {int(r): i for i, r in enumerate(rcid)}
        for f in sample(by_class.get(layer, []), SAMPLE_PER_CLASS):
            props = f["properties"]
            where = f"{path.stem} {layer} RCID {props['RCID']}"
            i = rows.get(props["RCID"])
            if i is None:
                mismatches.append(f"{where}: not in GDAL's layer")
                continue
            checked += 1
            for key in IDENTIFIERS:
                theirs = normalise(fields[names.index(key)][i])
                if key == "FIDN" and theirs is not None:
                    # GDAL keeps FIDN (an unsigned 32-bit number) in a signed 32-bit field, so
                    # values above 2^31 come back negative.
                    theirs = int(theirs) % 2**32
                if not same_value(props[key], theirs):
                    mismatches.append(f"{where}: {key} {props[key]!r} vs GDAL {fields[names.index(key)][i]!r}")
            for key in names:
                if key in NOT_ATTRIBUTES:
                    continue
                theirs = normalise(fields[names.index(key)][i])
                ours = props.get(key)
                if ours is None and theirs is None:
                    continue
                attributes += 1
                if ours is None or theirs is None or not same_value(ours, theirs):
                    mismatches.append(f"{where}: {key} {ours!r} vs GDAL {theirs!r}")
            g_theirs = None if geometry[i] is None else shapely.from_wkb(geometry[i])
            g_ours = None if f["geometry"] is None else shape(f["geometry"])
            if g_theirs is None or g_theirs.is_empty:
                if g_ours is not None and not g_ours.is_empty:
                    mismatches.append(f"{where}: geometry {g_ours.geom_type} vs GDAL none")
                continue
            if g_ours is None:
                mismatches.append(f"{where}: no geometry vs GDAL {g_theirs.geom_type}")
                continue
            if any(abs(a - b) > 1e-7 for a, b in zip(g_ours.bounds, g_theirs.bounds)):
                mismatches.append(f"{where}: bounds {g_ours.bounds} vs GDAL {g_theirs.bounds}")
            if g_ours.geom_type in ("Polygon", "MultiPolygon"):
                polygons += 1
                if not math.isclose(g_ours.area, g_theirs.area, rel_tol=1e-6, abs_tol=1e-15):
                    mismatches.append(f"{where}: area {g_ours.area} vs GDAL {g_theirs.area}")
            elif point_count(g_ours) != point_count(g_theirs):
                mismatches.append(f"{where}: {point_count(g_ours)} points vs GDAL {point_count(g_theirs)}")
            if g_ours.geom_type == "MultiPoint" and shapely.has_z(g_theirs):
                depths_ours = sorted(c[2] for c in f["geometry"]["coordinates"])
                depths_theirs = sorted(shapely.get_coordinates(g_theirs, include_z=True)[:, 2].tolist())
                if any(abs(a - b) > 1e-9 for a, b in zip(depths_ours, depths_theirs)):
                    mismatches.append(f"{where}: sounding depths differ")
    assert checked > 0 and attributes > 0 and polygons > 0
    assert not mismatches, f"{len(mismatches)} differences, first: " + "; ".join(mismatches[:10])
