"""The demo (`plan` alone) end to end: its files read back by readers encroute did not write.

Runs the release binary given in ENCROUTE_PLAN (scripts/test sets it) as `plan demo --out-dir`,
then checks: the GeoJSON route with shapely against GDAL's own land and shallow depth areas
(pyogrio), the GPX with gpxpy, the RTZ with xml.etree, the MCAP with the official mcap reader,
the PNG header, and the paper's Table 1 in table1.json.
"""

from __future__ import annotations

import json
import os
import struct
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import gpxpy
import pyogrio.raw
import pytest
import shapely
from mcap.reader import make_reader
from shapely.geometry import LineString, shape

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "tests/data/noaa/US4MD81M/US4MD81M.000"
RTZ = "{http://www.cirm.org/RTZ/1/0}"
SAFETY_DEPTH = 3.0  # the demo's vessel: 2.5 m draft + 0.5 m under-keel clearance


@pytest.fixture(scope="module")
def demo(tmp_path_factory) -> Path:
    plan = os.environ.get("ENCROUTE_PLAN")
    if not plan:
        pytest.skip("ENCROUTE_PLAN (the release plan binary) is not set; scripts/test sets it")
    out = tmp_path_factory.mktemp("demo") / "encroute-demo"
    run = subprocess.run(
        [plan, "demo", "--out-dir", str(out), "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    return out


@pytest.fixture(scope="module")
def route(demo: Path) -> tuple[LineString, list[tuple[float, float]], dict]:
    fc = json.loads((demo / "route.geojson").read_text())
    line_feature = next(f for f in fc["features"] if f["geometry"]["type"] == "LineString")
    points = [tuple(f["geometry"]["coordinates"]) for f in fc["features"] if f["geometry"]["type"] == "Point"]
    return shape(line_feature["geometry"]), points, line_feature["properties"]


def test_route_is_a_valid_line_between_the_demo_endpoints(route) -> None:
    line, points, props = route
    assert line.is_valid and not line.is_empty
    assert [tuple(c) for c in line.coords] == points
    start, goal = line.coords[0], line.coords[-1]
    # Waypoints are cell centres of the 50 m grid: within one cell diagonal of the request.
    assert abs(start[0] - -76.370) < 0.001 and abs(start[1] - 38.990) < 0.001
    assert abs(goal[0] - -76.349) < 0.001 and abs(goal[1] - 38.410) < 0.001
    assert props["algorithm"] == "improved-astar" and props["smoothed"] is True
    assert props["route_nodes"] == len(points)
    assert 34.0 < props["distance_nm"] < 38.0


def test_route_never_touches_gdal_land_or_shallow_water(route) -> None:
    line, _, _ = route
    _, _, land_wkb, _ = pyogrio.raw.read(CELL, layer="LNDARE")
    land = [shapely.from_wkb(w) for w in land_wkb if w is not None]
    land_polys = [g for g in land if g.geom_type in ("Polygon", "MultiPolygon")]
    assert land_polys, "GDAL found no land polygons"
    assert not any(line.intersects(g) for g in land)
    meta, _, depare_wkb, fields = pyogrio.raw.read(CELL, layer="DEPARE")
    drval1 = fields[list(meta["fields"]).index("DRVAL1")]
    shallow = [
        shapely.from_wkb(w)
        for w, d in zip(depare_wkb, drval1)
        if w is not None and (d is None or d != d or d < SAFETY_DEPTH)
    ]
    assert shallow, "GDAL found no shallow depth areas"
    tree = shapely.STRtree(shallow)
    assert len(tree.query(line, predicate="intersects")) == 0


def test_gpx_route_matches_the_geojson_waypoints(demo: Path, route) -> None:
    _, points, _ = route
    gpx = gpxpy.parse((demo / "route.gpx").read_text())
    assert len(gpx.routes) == 1
    rte = gpx.routes[0].points
    assert [(p.longitude, p.latitude) for p in rte] == points
    assert all(p.name and len(p.name) <= 10 for p in rte)


def test_rtz_waypoints_and_legs(demo: Path, route) -> None:
    _, points, _ = route
    root = ET.parse(demo / "route.rtz").getroot()
    assert root.tag == f"{RTZ}route" and root.get("version") == "1.0"
    assert root.find(f"{RTZ}routeInfo") is not None
    wps = root.find(f"{RTZ}waypoints").findall(f"{RTZ}waypoint")
    got = [(float(w.find(f"{RTZ}position").get("lon")), float(w.find(f"{RTZ}position").get("lat"))) for w in wps]
    assert [c for p in got for c in p] == pytest.approx([c for p in points for c in p], abs=1e-9)
    legs = [w.find(f"{RTZ}leg") for w in wps]
    assert legs[0] is None
    assert all(leg is not None and leg.get("geometryType") == "Loxodrome" for leg in legs[1:])


def test_mcap_has_the_foxglove_channels(demo: Path, route) -> None:
    _, points, _ = route
    with open(demo / "route.mcap", "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        assert topics == {
            "/grid": "foxglove.Grid",
            "/route": "foxglove.GeoJSON",
            "/dangers": "foxglove.GeoJSON",
            "/waypoints": "foxglove.LocationFix",
        }
        fixes = []
        grids = []
        for schema, channel, message in reader.iter_messages():
            assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
            body = json.loads(message.data)
            if channel.topic == "/waypoints":
                fixes.append((body["longitude"], body["latitude"]))
            elif channel.topic == "/grid":
                grids.append(body)
    assert [c for p in fixes for c in p] == pytest.approx([c for p in points for c in p], abs=1e-12)
    assert len(grids) == 1 and grids[0]["column_count"] == 967


def test_png_is_a_picture(demo: Path) -> None:
    data = (demo / "route.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    assert width > 500 and height > 500


def test_table1_holds_the_papers_claims(demo: Path) -> None:
    tables = json.loads((demo / "table1.json").read_text())["tables"]
    assert len(tables) == 2  # 0.005° and 50 m
    for table in tables:
        rows = {(r["algorithm"], r["smoothed"]): r for r in table["rows"]}
        assert len(rows) == 10  # five algorithms, without and with smoothing
        improved = rows[("improved-astar", True)]
        astar = rows[("astar", False)]
        dijkstra = rows[("dijkstra", False)]
        assert improved["route_nodes"] * 5 < astar["route_nodes"]
        assert improved["turns"] < astar["turns"]
        assert improved["distance_nm"] < astar["distance_nm"]
        assert improved["nodes_traversed"] < dijkstra["nodes_traversed"]
        assert improved["potential_hazards"] <= rows[("improved-astar", False)]["potential_hazards"]
        assert improved["potential_hazards"] < astar["potential_hazards"]
