"""Routes on US4MD81M: checked with shapely against GDAL's land and shallow depth areas; the
metrics, Table 1 and every export; threads planning concurrently."""

from __future__ import annotations

import json
import math
import re
import threading
import time
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pyogrio.raw
import pytest
import shapely
import shapely.geometry
from shapely.ops import unary_union

import encroute
from conftest import GOAL, MD, SAFETY_DEPTH, START


@pytest.fixture(scope="module")
def gdal_dangers() -> shapely.Geometry:
    """Land, and depth areas shallower than the safety depth (or of unknown depth), as GDAL
    reads them: what a route must never touch."""
    parts = []
    meta, _, wkb, _ = pyogrio.raw.read(MD, layer="LNDARE")
    parts += [g for g in shapely.from_wkb(wkb) if g.geom_type in {"Polygon", "MultiPolygon"}]
    meta, _, wkb, fields = pyogrio.raw.read(MD, layer="DEPARE")
    drval1 = fields[list(meta["fields"]).index("DRVAL1")]
    shallow = [g for g, d in zip(shapely.from_wkb(wkb), drval1) if np.isnan(d) or d < SAFETY_DEPTH]
    assert len(shallow) > 50
    return unary_union(parts + shallow)


def haversine_nm(a: tuple[float, float], b: tuple[float, float]) -> float:
    (la1, lo1), (la2, lo2) = (map(math.radians, a), map(math.radians, b))
    h = math.sin((la2 - la1) / 2) ** 2 + math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
    return 2 * 6_371_008.8 * math.asin(math.sqrt(h)) / 1852


@pytest.mark.parametrize("algorithm", encroute.ALGORITHMS)
def test_route_never_touches_land_or_shallow_water(
    grid: encroute.Grid, gdal_dangers: shapely.Geometry, algorithm: str
) -> None:
    route = grid.plan(START, GOAL, algorithm=algorithm)
    line = shapely.geometry.shape(route)
    assert line.length > 0.5  # degrees: the route crosses most of the chart
    assert not line.intersects(gdal_dangers), line.intersection(gdal_dangers)
    # Every cell the route passes through is navigable.
    for r, c in route.path:
        assert not grid.blocked[r, c]
    assert route.algorithm == algorithm


def test_route_waypoints_and_metrics(grid: encroute.Grid) -> None:
    route = grid.plan(START, GOAL)
    wps = route.waypoints
    assert len(route) == len(wps) == route.metrics["route_nodes"] >= 2
    half_cell_deg = 50 / 111_000
    assert abs(wps[0][0] - START[0]) < half_cell_deg and abs(wps[-1][0] - GOAL[0]) < half_cell_deg
    legs = sum(haversine_nm(a, b) for a, b in zip(wps, wps[1:]))
    m = route.metrics
    assert m["distance_nm"] == pytest.approx(legs, rel=5e-3)
    assert 30 < m["distance_nm"] < 45
    assert m["nodes_traversed"] > len(route.path) > len(wps)
    assert m["time_ms"] > 0 and m["cost"] == route.cost > 0
    assert route.waypoint_cells[0] == grid.cell_of(*START)
    unsmoothed = grid.plan(START, GOAL, smooth=False)
    assert len(unsmoothed) > len(route) and unsmoothed.cost == pytest.approx(route.cost)


def test_compare_is_table_1(grid_deg: encroute.Grid) -> None:
    rows = grid_deg.compare(START, GOAL)
    assert [r["algorithm"] for r in rows] == encroute.ALGORITHMS
    by = {r["algorithm"]: r for r in rows}
    assert by["improved-astar"]["weights"] and not by["dijkstra"]["weights"]
    # The safety weights keep the improved A* off the coast: fewer cells next to a danger.
    assert by["improved-astar"]["potential_hazards"] < by["dijkstra"]["potential_hazards"]
    # A* and Dijkstra find equally short paths; A* expands fewer cells.
    assert by["astar"]["cost"] == pytest.approx(by["dijkstra"]["cost"])
    assert by["astar"]["nodes_traversed"] <= by["dijkstra"]["nodes_traversed"]
    keys = {"distance_nm", "route_nodes", "nodes_traversed", "potential_hazards", "turns",
            "total_turn_deg", "min_clearance_m", "time_ms", "cost"}
    assert all(keys <= r.keys() for r in rows)
    # The improved A* returns the optimal weighted cost, as a weighted Dijkstra does.
    exact = grid_deg.plan(START, GOAL, "dijkstra", weights=True, smooth=True)
    assert by["improved-astar"]["cost"] == pytest.approx(exact.cost, rel=1e-9)


def test_exports(grid: encroute.Grid, tmp_path: Path) -> None:
    import gpxpy
    from mcap.reader import make_reader

    route = grid.plan(START, GOAL)
    collection = json.loads(route.to_geojson(name="Bay run"))
    assert collection["type"] == "FeatureCollection"
    line = next(f for f in collection["features"] if f["geometry"]["type"] == "LineString")
    assert [tuple(reversed(c)) for c in line["geometry"]["coordinates"]] == route.waypoints

    gpx = gpxpy.parse(route.to_gpx(name="Bay run"))
    (rte,) = gpx.routes
    assert rte.name == "Bay run"
    assert [(p.latitude, p.longitude) for p in rte.points] == route.waypoints

    rtz = ET.fromstring(route.to_rtz(name="Bay run", vessel_name="USV 1"))
    ns = {"r": rtz.tag.split("}")[0].strip("{")}
    points = rtz.findall(".//r:waypoint/r:position", ns)
    assert [(float(p.get("lat")), float(p.get("lon"))) for p in points] == route.waypoints

    mcap_path = tmp_path / "route.mcap"
    route.write_mcap(mcap_path)
    with open(mcap_path, "rb") as f:
        topics = {channel.topic for _, channel, _ in make_reader(f).iter_messages()}
    assert len(topics) >= 2

    png_path = tmp_path / "route.png"
    route.to_png(png_path, size=600)
    header = png_path.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n"
    assert max(int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")) >= 600


def stated_clearance(text: str) -> str:
    """The number after "clearance " in `text`, as written."""
    match = re.search(r"clearance ([0-9.]+) m", text)
    assert match, text
    return match.group(1)


def test_every_export_states_the_true_clearance(grid: encroute.Grid, tmp_path: Path) -> None:
    from PIL import Image

    route = grid.plan(START, GOAL)
    true_m = route.metrics["min_clearance_m"]
    want = f"{true_m:.1f}"
    # The grid's figure, to the nearest blocked cell, is another number under its own name.
    assert f"{route.metrics['grid_clearance_m']:.1f}" != want
    props = json.loads(route.to_geojson())["features"][0]["properties"]
    assert props["min_clearance_m"] == true_m
    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    desc = ET.fromstring(route.to_gpx()).find("g:metadata/g:desc", ns).text
    assert stated_clearance(desc) == want, desc
    rtz = ET.fromstring(route.to_rtz())
    info = rtz.find("{http://www.cirm.org/RTZ/1/0}routeInfo")
    assert stated_clearance(info.get("routeStatus")) == want
    png_path = tmp_path / "route.png"
    route.to_png(png_path, size=400)
    with Image.open(png_path) as im:
        assert stated_clearance(im.text["Description"]) == want, im.text


def plans(grid: encroute.Grid) -> list[tuple[tuple[float, float], tuple[float, float], str]]:
    legs = [(START, GOAL), (GOAL, START), (START, (38.70, -76.42)), ((38.70, -76.42), GOAL)]
    return [(a, b, alg) for a, b in legs for alg in ("improved-astar", "dijkstra", "theta-star")]


def test_threads_plan_the_same_as_one_thread(grid: encroute.Grid) -> None:
    jobs = plans(grid)
    one = [grid.plan(a, b, alg) for a, b, alg in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        many = list(pool.map(lambda job: grid.plan(job[0], job[1], job[2]), jobs))
    for r, s in zip(one, many):
        assert r.waypoints == s.waypoints and r.cost == s.cost and r.path == s.path
        assert r.metrics["nodes_traversed"] == s.metrics["nodes_traversed"]


def test_planning_releases_the_gil(grid: encroute.Grid) -> None:
    stop = threading.Event()
    ticks = [0]

    def count() -> None:
        while not stop.is_set():
            ticks[0] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.01)
        before = ticks[0]
        t0 = time.perf_counter()
        grid.plan(START, GOAL, "dijkstra", weights=True)
        elapsed = time.perf_counter() - t0
        during = ticks[0] - before
    finally:
        stop.set()
        t.join()
    # With the GIL held for the whole search the counter could only run at the start.
    assert elapsed > 0.005 and during > 1000, (elapsed, during)
