"""Route exports read back by readers encroute did not write.

The files come from the Rust example `examples/write_exports.rs`, which plans the demo route on
the bundled chart (US4MD81M with its updates) and writes route.geojson, route.gpx, route.rtz,
route.mcap, route.png and a manifest.json with the facts to find in them. The fixture runs it
with `cargo run --release --example write_exports`; set ENCROUTE_EXPORTS_DIR to a directory the
example already filled to skip the build.

Checked with: shapely (and GDAL through pyogrio) for GeoJSON, gpxpy for GPX, xml.etree for RTZ,
the official `mcap` reader for MCAP, and the PNG header by hand.
"""

from __future__ import annotations

import base64
import json
import math
import os
import struct
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import gpxpy
import numpy as np
import pytest
import shapely
from mcap.reader import make_reader
from shapely.geometry import LineString, Point, shape

ROOT = Path(__file__).resolve().parents[2]
RTZ = "{http://www.cirm.org/RTZ/1/0}"


@pytest.fixture(scope="module")
def out(tmp_path_factory) -> Path:
    given = os.environ.get("ENCROUTE_EXPORTS_DIR")
    if given and (Path(given) / "manifest.json").exists():
        return Path(given)
    d = tmp_path_factory.mktemp("exports")
    subprocess.run(
        ["cargo", "run", "--quiet", "--release", "--example", "write_exports", "--", str(d)],
        cwd=ROOT,
        check=True,
        timeout=3000,
    )
    return d


@pytest.fixture(scope="module")
def manifest(out: Path) -> dict:
    return json.loads((out / "manifest.json").read_text())


def test_geojson_is_a_valid_line_string_through_the_waypoints(out: Path, manifest: dict) -> None:
    fc = json.loads((out / "route.geojson").read_text())
    assert fc["type"] == "FeatureCollection"
    route, *points = fc["features"]
    line = shape(route["geometry"])
    assert isinstance(line, LineString)
    assert line.is_valid and not line.is_empty
    assert [list(c) for c in line.coords] == manifest["waypoints"]
    props = route["properties"]
    assert props["route_nodes"] == len(manifest["waypoints"])
    assert props["distance_nm"] == manifest["distance_nm"]
    assert props["algorithm"] == "improved-astar"
    assert props["weights"] is True and props["smoothed"] is True
    for key in ("nodes_traversed", "potential_hazards", "turns", "total_turn_deg", "cost", "time_ms"):
        assert isinstance(props[key], (int, float)), key
    # The true clearance: at least the 30 m asked for, at least the grid's figure (a blocked
    # cell holds the part of the danger that blocks it), and GDAL's geometry of the danger
    # named gives the same distance within 1 m.
    clearance, danger = props["min_clearance_m"], props["nearest_danger"]
    assert clearance >= 30.0 and clearance >= props["grid_clearance_m"] > 0
    assert danger["cell"] == "US4MD81M"
    import pyogrio.raw

    chart = ROOT / "tests" / "data" / "noaa" / "US4MD81M" / "US4MD81M.000"
    meta, _, wkb, fields = pyogrio.raw.read(chart, layer=danger["class"])
    rcids = list(fields[list(meta["fields"]).index("RCID")])
    geometry = shapely.from_wkb(wkb[rcids.index(danger["rcid"])])
    lat0, lon0 = danger["at"]["lat"], danger["at"]["lon"]
    a, e2 = 6378137.0, 0.00669437999014
    w = 1 - e2 * math.sin(math.radians(lat0)) ** 2
    east = a / math.sqrt(w) * math.cos(math.radians(lat0)) * math.pi / 180
    north = a * (1 - e2) / w**1.5 * math.pi / 180

    def local(g):  # metres around the danger's nearest point (fine within a few km)
        return shapely.transform(g, lambda xy: (xy - [lon0, lat0]) * [east, north])

    assert local(line).distance(local(geometry)) == pytest.approx(clearance, abs=1.0)
    # One Point per waypoint, named WP001…, in order.
    assert len(points) == len(manifest["waypoints"])
    for i, (f, wp) in enumerate(zip(points, manifest["waypoints"])):
        p = shape(f["geometry"])
        assert isinstance(p, Point) and p.equals(Point(wp))
        assert f["properties"]["index"] == i
        assert f["properties"]["name"] == f"WP{i + 1:03d}"
    # The waypoints lie on the line (shapely's own distance, not ours).
    assert max(line.distance(Point(wp)) for wp in manifest["waypoints"]) == 0.0
    assert shapely.get_num_coordinates(line) == len(manifest["waypoints"])


def test_geojson_opens_in_gdal(out: Path, manifest: dict) -> None:
    pyogrio = pytest.importorskip("pyogrio")
    info = pyogrio.read_info(out / "route.geojson")
    assert info["features"] == len(manifest["waypoints"]) + 1
    assert info["crs"] in ("EPSG:4326", "OGC:CRS84")


def test_gpx_route_points_and_short_names(out: Path, manifest: dict) -> None:
    with open(out / "route.gpx", encoding="utf-8") as f:
        g = gpxpy.parse(f)
    assert g.version == "1.1"
    assert g.name == manifest["name"]
    assert g.time is not None and g.time.year == 2025
    assert f"{manifest['distance_nm']:.2f} NM" in g.description
    assert len(g.routes) == 1 and not g.tracks
    rte = g.routes[0]
    got = [[p.longitude, p.latitude] for p in rte.points]
    assert got == manifest["waypoints"]
    names = [p.name for p in rte.points]
    assert all(n and len(n) <= 10 for n in names), names
    assert len(set(names)) == len(names)
    assert g.bounds.min_latitude == min(w[1] for w in manifest["waypoints"])
    # gpxpy's own length (haversine) agrees with our geodesic distance within 0.5 %.
    nm = rte.length() / 1852.0
    assert abs(nm - manifest["distance_nm"]) / manifest["distance_nm"] < 0.005


def test_rtz_follows_the_schema_order_with_xtd_from_the_clearance(out: Path, manifest: dict) -> None:
    root = ET.parse(out / "route.rtz").getroot()
    assert root.tag == f"{RTZ}route"
    assert root.get("version") == "1.0"
    assert [c.tag for c in root] == [f"{RTZ}routeInfo", f"{RTZ}waypoints"]
    info = root.find(f"{RTZ}routeInfo")
    assert info.get("routeName") == "route"  # the file's stem, as IEC 61174 wants
    wps = root.find(f"{RTZ}waypoints")
    children = list(wps)
    assert children[0].tag == f"{RTZ}defaultWaypoint"
    waypoints = children[1:]
    assert all(w.tag == f"{RTZ}waypoint" for w in waypoints)
    assert len(waypoints) == len(manifest["waypoints"]) >= 2
    xtd = math.floor(manifest["xtd_m"] / 1852.0 * 1e5) / 1e5
    radius = math.floor(manifest["turn_radius_m"] / 1852.0 * 1e5) / 1e5
    ids = []
    for i, (w, want) in enumerate(zip(waypoints, manifest["waypoints"])):
        ids.append(int(w.get("id")))
        assert len(w.get("name")) <= 10
        assert float(w.get("radius")) == radius
        tags = [c.tag for c in w]
        assert tags == ([f"{RTZ}position"] if i == 0 else [f"{RTZ}position", f"{RTZ}leg"])
        pos = w.find(f"{RTZ}position")
        assert [float(pos.get("lon")), float(pos.get("lat"))] == want
        if i > 0:
            leg = w.find(f"{RTZ}leg")
            assert float(leg.get("portsideXTD")) == xtd
            assert float(leg.get("starboardXTD")) == xtd
            assert leg.get("geometryType") == "Loxodrome"
    assert len(set(ids)) == len(ids)
    assert 0 < xtd < 10


def test_mcap_channels_schemas_and_messages(out: Path, manifest: dict) -> None:
    with open(out / "route.mcap", "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        schemas = {s.id: s for s in summary.schemas.values()}
        channels = {c.topic: c for c in summary.channels.values()}
        want = {
            "/grid": "foxglove.Grid",
            "/route": "foxglove.GeoJSON",
            "/dangers": "foxglove.GeoJSON",
            "/waypoints": "foxglove.LocationFix",
        }
        assert set(channels) == set(want)
        for topic, name in want.items():
            ch = channels[topic]
            assert ch.message_encoding == "json"
            s = schemas[ch.schema_id]
            assert s.name == name and s.encoding == "jsonschema"
            assert json.loads(s.data)["title"] == name
        n = len(manifest["waypoints"])
        assert summary.statistics.message_count == 3 + n
        messages: dict[str, list[dict]] = {}
        for _schema, channel, message in reader.iter_messages():
            messages.setdefault(channel.topic, []).append(json.loads(message.data))

    grid = messages["/grid"][0]
    w, h = manifest["grid"]["width"], manifest["grid"]["height"]
    assert grid["column_count"] == w
    assert grid["cell_stride"] == 4 and grid["row_stride"] == 4 * w
    assert grid["fields"] == [{"name": "weight", "offset": 0, "type": 7}]
    assert grid["pose"]["orientation"] == {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
    data = base64.b64decode(grid["data"], validate=True)
    assert len(data) == 4 * w * h
    cells = np.frombuffer(data, dtype="<f4").reshape(h, w)
    assert int(np.isinf(cells).sum()) == manifest["grid"]["blocked"]
    finite = cells[np.isfinite(cells)]
    assert finite.min() == 1.0 and finite.max() <= 65.0
    # Foxglove's first row is the southern one, the grid's first row the northern one.
    row, col = manifest["grid"]["start_cell"]
    assert cells[h - 1 - row, col] == np.float32(manifest["grid"]["start_weight"])
    assert np.isfinite(cells[h - 1 - row, col])

    fixes = messages["/waypoints"]
    assert len(fixes) == n
    for fix, wp in zip(fixes, manifest["waypoints"]):
        assert [fix["longitude"], fix["latitude"]] == wp
        assert len(fix["position_covariance"]) == 9
        assert fix["position_covariance_type"] == 0
    route = json.loads(messages["/route"][0]["geojson"])
    assert route == json.loads((out / "route.geojson").read_text())
    dangers = json.loads(messages["/dangers"][0]["geojson"])
    assert len(dangers["features"]) == manifest["dangers"]
    classes = {f["properties"]["class"] for f in dangers["features"]}
    assert {"LNDARE", "DEPARE", "WRECKS"} <= classes
    for f in dangers["features"][:200]:
        assert shape(f["geometry"]).is_valid or f["geometry"]["type"] != "Point"


def test_png_is_a_picture_of_sensible_size(out: Path) -> None:
    raw = (out / "route.png").read_bytes()
    assert raw[:8] == b"\x89PNG\r\n\x1a\n"
    assert raw[12:16] == b"IHDR"
    width, height = struct.unpack(">II", raw[16:24])
    assert 760 <= width <= 9000 and 1400 <= height <= 9000
