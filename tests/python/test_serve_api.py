"""`plan serve`'s HTTP API against the command line and independent readers: every endpoint,
its bad input, concurrency, a client that goes away, and a clean stop.

A route from the API equals `plan route --json` for the same positions and vessel; its legs'
courses equal pyproj's geodesic; a download equals `plan route`'s file byte for byte (both
with SOURCE_DATE_EPOCH); the features in a box are GDAL's (pyogrio's bbox filter); the errors
are the command line's sentences.
"""

from __future__ import annotations

import concurrent.futures
import io
import json
import random
import socket
import struct
import subprocess
import time
import urllib.parse

import gpxpy
from mcap.reader import make_reader
import pyogrio.raw
import shapely
import pytest
from pyproj import Geod

from serve_server import CELL, ROOT, VESSEL, Server, plan_binary, plan_route_error, plan_route_json, vessel_args

FROM, TO = "38.990,-76.370", "38.410,-76.349"
EPOCH = "1766000000"
# Timing fields differ from run to run; everything else must be equal.
TIMING = {"time_ms"}


@pytest.fixture(scope="module")
def server():
    s = Server(env={"SOURCE_DATE_EPOCH": EPOCH})
    yield s
    assert s.stop() == 0, "plan serve did not stop cleanly on SIGTERM"


def body(frm=FROM, to=TO, **extra):
    return {"from": frm, "to": to, "vessel": VESSEL, **extra}


def without_timing(doc):
    if isinstance(doc, dict):
        return {k: without_timing(v) for k, v in doc.items() if k not in TIMING}
    if isinstance(doc, list):
        return [without_timing(v) for v in doc]
    return doc


def test_info_names_the_chart_and_what_can_be_asked(server):
    status, info = server.json("GET", "/api/info")
    assert status == 200
    assert [c["name"] for c in info["cells"]] == ["US4MD81M"]
    w, s, e, n = info["bbox"]
    assert w < -76.37 < e and s < 38.41 < n
    assert [a["name"] for a in info["algorithms"]] == ["dijkstra", "astar", "improved-astar", "theta-star", "fast"]
    assert info["formats"] == ["geojson", "gpx", "rtz", "mcap", "png"]


def test_a_route_equals_plan_route(server):
    status, api = server.json("POST", "/api/plan", body())
    assert status == 200, api
    cli = plan_route_json("--from", FROM, "--to", TO, *vessel_args(VESSEL))
    assert api["waypoints"] == cli["waypoints"]
    for key in set(cli) - {"grid", "files"} - TIMING:
        assert api[key] == cli[key], key
    grid = {k: v for k, v in api["grid"].items() if k not in ("cached", "build_ms", "wait_ms")}
    assert grid == cli["grid"]
    # The page's route report: plan route's lines, the true clearance first, each area once.
    lines = api["report_lines"]
    assert lines[0].startswith(f"clearance {cli['min_clearance_m']:.1f} m (nearest danger "), lines
    area_lines = [line for line in lines if line.startswith("  ")]
    assert len(area_lines) == len({(a["class"], a["rcid"], a["cell"]) for a in cli["areas"]}), lines
    # Each leg's course and length: pyproj's geodesic on WGS-84.
    geod = Geod(ellps="WGS84")
    wp = api["waypoints"]
    assert len(api["legs_table"]) == len(wp) - 1
    for leg, a, b in zip(api["legs_table"], wp, wp[1:]):
        az, _, dist = geod.inv(a["lon"], a["lat"], b["lon"], b["lat"])
        assert abs((leg["course_deg"] - az % 360 + 180) % 360 - 180) < 1e-6
        assert abs(leg["distance_m"] - dist) < 1e-3


def test_every_algorithm_and_option_equals_the_command_line(server):
    for algorithm, weights, smooth in [("dijkstra", None, True), ("fast", False, False), ("theta-star", None, True)]:
        extra = {"algorithm": algorithm, "smooth": smooth}
        args = ["--algorithm", algorithm]
        if weights is not None:
            extra["weights"] = weights
            args += ["--weights", "on" if weights else "off"]
        if not smooth:
            args.append("--no-smooth")
        status, api = server.json("POST", "/api/plan", body("38.95,-76.40", "38.60,-76.42", **extra))
        assert status == 200, api
        cli = plan_route_json("--from", "38.95,-76.40", "--to", "38.60,-76.42", *vessel_args(VESSEL), *args)
        assert api["waypoints"] == cli["waypoints"], algorithm
        assert api["cost"] == cli["cost"] and api["algorithm"] == cli["algorithm"]


def test_the_grid_is_built_once_and_described_as_plan_grid_does(server):
    v = {"draft": 1.5, "ukc": 0.2, "cell_m": 100}
    status, first = server.json("POST", "/api/grid", v)
    assert status == 200, first
    status, again = server.json("POST", "/api/grid", v)
    assert (first["cached"], again["cached"]) == (False, True)
    run = subprocess.run(
        [plan_binary(), "grid", str(CELL), "--draft", "1.5", "--ukc", "0.2", "--cell", "100", "--json", "-q"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )
    cli = json.loads(run.stdout)
    for key in ("width", "height", "blocked_cells", "cell_size_m", "safety_depth_m"):
        assert first[key] == cli[key], key


def test_downloads_are_the_bytes_plan_route_writes(server, tmp_path):
    files = {"geojson": "--out", "gpx": "--gpx", "rtz": "--rtz", "mcap": "--mcap", "png": "--png"}
    args = []
    for fmt, flag in files.items():
        args += [flag, str(tmp_path / f"route.{fmt}")]
    run = subprocess.run(
        [plan_binary(), "route", str(CELL), "--from", FROM, "--to", TO, *vessel_args(VESSEL), *args, "-q"],
        cwd=ROOT, capture_output=True, text=True, env={"SOURCE_DATE_EPOCH": EPOCH, "PATH": "/usr/bin:/bin"},
    )
    assert run.returncode == 0, run.stderr
    for fmt in files:
        status, headers, data = server.request("POST", f"/api/export/{fmt}", body())
        assert status == 200, data[:300]
        assert headers["content-disposition"] == f'attachment; filename="route.{fmt}"; filename*=UTF-8\'\'route.{fmt}'
        written = (tmp_path / f"route.{fmt}").read_bytes()
        if fmt == "geojson":
            assert without_timing(json.loads(data)) == without_timing(json.loads(written))
        elif fmt == "mcap":
            # The route's metrics ride in the MCAP too, search time included: every message
            # equal but for the time, read by the official reader.
            assert mcap_messages(data) == mcap_messages(written)
        else:
            assert data == written, fmt
    gpx = gpxpy.parse(io.StringIO(server.request("POST", "/api/export/gpx", body())[2].decode()))
    assert len(gpx.routes[0].points) == len(plan_route_json("--from", FROM, "--to", TO, *vessel_args(VESSEL))["waypoints"])


def mcap_messages(data: bytes):
    out = []
    for schema, channel, message in make_reader(io.BytesIO(data)).iter_messages():
        payload = json.loads(message.data)
        if isinstance(payload.get("geojson"), str):
            payload["geojson"] = json.loads(payload["geojson"])
        out.append((channel.topic, schema.name, message.log_time, without_timing(payload)))
    return out


def test_table_1_equals_plan_compare(server):
    status, api = server.json("POST", "/api/compare", body())
    assert status == 200, api
    run = subprocess.run(
        [plan_binary(), "compare", str(CELL), "--from", FROM, "--to", TO, *vessel_args(VESSEL), "--json", "-q"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )
    cli = json.loads(run.stdout)
    assert len(api["rows"]) == len(cli["rows"]) == 10
    assert without_timing(api["rows"]) == without_timing(cli["rows"])


def test_features_in_a_box_are_the_features_gdal_finds(server):
    box = (-76.45, 38.80, -76.35, 38.90)
    for layer in ("DEPARE", "LNDARE", "WRECKS"):
        status, _, data = server.request("GET", f"/api/features?bbox={','.join(map(str, box))}&classes={layer}")
        assert status == 200
        ours = json.loads(data)["features"]
        ours = {f["properties"]["RCID"] for f in ours}
        # The API's rule: a feature whose extent meets the box; from GDAL's geometry.
        _, _, wkb, fields = pyogrio.raw.read(CELL, layer=layer, columns=["RCID"])
        frame = shapely.box(*box)
        meets = {int(r) for r, g in zip(fields[0], shapely.from_wkb(wkb)) if frame.intersects(shapely.envelope(g))}
        assert ours == meets and ours, layer
        # GDAL's own filter keeps the features whose geometry meets the box: never more.
        _, _, _, exact = pyogrio.raw.read(CELL, layer=layer, bbox=box, columns=["RCID"])
        assert {int(r) for r in exact[0]} <= ours


def png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def tile_of(lat, lon, z):
    import math
    n = 2 ** z
    x = (lon + 180) / 360 * n
    y = (1 - math.asinh(math.tan(math.radians(lat))) / math.pi) / 2 * n
    return int(x), int(y), (x % 1) * 256, (y % 1) * 256


def pixel(png: bytes, px: float, py: float):
    from PIL import Image

    image = Image.open(io.BytesIO(png)).convert("RGBA")
    return image.getpixel((int(px), int(py)))


def test_tiles_draw_the_chart_and_the_grid_where_they_are(server):
    status, headers, data = server.request("GET", "/tiles/chart/11/589/783.png?safety_depth=3")
    assert status == 200 and headers["content-type"] == "image/png"
    assert png_size(data) == (256, 256)
    route = server.json("POST", "/api/plan", body())[1]
    query = "draft=2.5&ukc=0.5&cell_m=50"
    # A free cell under a waypoint is not drawn blocked; land at 38.99 N 76.50 W is.
    for lat, lon, blocked in [(route["waypoints"][3]["lat"], route["waypoints"][3]["lon"], False), (38.99, -76.50, True)]:
        x, y, px, py = tile_of(lat, lon, 13)
        status, _, tile = server.request("GET", f"/tiles/grid/13/{x}/{y}.png?{query}")
        assert status == 200
        r, g, b, a = pixel(tile, px, py)
        assert ((r, g, b, a) == (190, 0, 160, 110)) == blocked, (lat, lon, (r, g, b, a))


BAD = [
    ("POST", "/api/plan", b'{"from": "38.99,-76.37",', 400, "not the JSON expected"),
    ("POST", "/api/plan", json.dumps({**body(), "colour": "red"}).encode(), 400, "unknown field `colour`"),
    ("POST", "/api/plan", json.dumps(body(vessel={"draft": -1})).encode(), 400, "draft: -1 is not a length"),
    ("POST", "/api/plan", json.dumps({**body(), "algorithm": "bfs"}).encode(), 400, "give one of dijkstra, astar"),
    ("POST", "/api/plan", json.dumps(body(frm="north")).encode(), 400, "from:"),
    ("POST", "/api/plan", json.dumps(body(frm=[95, 0])).encode(), 400, "latitude 95 is not between"),
    ("POST", "/api/plan", json.dumps(body(to=FROM)).encode(), 400, "the goal is the start itself"),
    ("POST", "/api/grid", json.dumps({"draft": 2, "cell_m": 1}).encode(), 422, "would need about"),
    ("POST", "/api/grid", json.dumps({"draft": 2, "cell_m": 50, "cell_deg": 0.01}).encode(), 400, "not both"),
    ("POST", "/api/export/kml", json.dumps(body()).encode(), 400, "'kml' is not a route format"),
    ("GET", "/api/plan", None, 405, "does not take GET"),
    ("GET", "/api/nothing", None, 404, "nothing is served at /api/nothing"),
    ("GET", "/tiles/chart/25/0/0.png", None, 400, "beyond the deepest zoom"),
    ("GET", "/tiles/chart/3/9/0.png", None, 400, "does not exist at zoom 3"),
    ("GET", "/tiles/chart/a/0/0.png", None, 400, "is not a whole number"),
    ("GET", "/tiles/grid/3/1/1.png?draft=deep", None, 400, "query"),
    ("GET", "/api/features?bbox=1,2,3", None, 400, "is not four numbers"),
    ("GET", "/api/features?bbox=-76.5,38.8,-76.4,38.9&classes=DEPAREX", None, 400, "not an S-57 object class"),
]


@pytest.mark.parametrize("method,path,raw,code,words", BAD)
def test_bad_requests_get_a_sentence(server, method, path, raw, code, words):
    status, headers, data = server.request(method, path, raw=raw)
    assert status == code, data
    assert headers["content-type"] == "application/json"
    doc = json.loads(data)
    assert words in doc["error"], doc["error"]


@pytest.mark.parametrize("frm,to", [("38.990,-76.500", TO), (FROM, "40.000,-76.000")])
def test_endpoint_errors_are_the_command_lines_sentences(server, frm, to):
    status, doc = server.json("POST", "/api/plan", body(frm, to))
    code, sentence = plan_route_error("--from", frm, "--to", to, *vessel_args(VESSEL))
    assert status == 422 and code == 5 and doc["exit"] == 5
    assert doc["error"] == sentence
    if frm == "38.990,-76.500":
        assert doc["kind"] == "endpoint" and doc["nearest"]["distance_m"] > 0


def test_no_route_is_explained_as_the_command_line_says_it(server):
    # Up the Choptank to a creek behind a 1.8 m bar: too shallow for 1.5 m + 0.5 m.
    vessel = {"draft": 1.5, "ukc": 0.5, "cell_m": 50}
    to = "38.5348,-76.2305"
    status, doc = server.json("POST", "/api/plan", {"from": FROM, "to": to, "vessel": vessel})
    code, sentence = plan_route_error("--from", FROM, "--to", to, *vessel_args(vessel))
    assert status == 422 and code == 5 and doc["exit"] == 5 and doc["kind"] == "no_route"
    assert doc["error"] == sentence
    why = doc["no_route"]
    (bar,) = why["blocked"]
    assert bar["feature"] == {"class": "DEPARE", "rcid": 3945, "cell": "US4MD81M"}
    assert bar["cause"].startswith("depth area DRVAL1 1.8 m < safety depth 2 m")
    assert bar["opens"] == "a draft of at most 1.3 m" and bar["cells"] >= 1
    assert why["opening"]["draft"] == 1.3 and why["opening"]["allow"] == []
    assert why["planned"] is True and why["distance_nm"] > 20
    assert len(why["way"]) >= 2
    # Given back, the draft plans.
    status, route = server.json("POST", "/api/plan", {"from": FROM, "to": to, "vessel": {**vessel, "draft": 1.3}})
    assert status == 200 and route["distance_nm"] == pytest.approx(why["distance_nm"])


def test_a_client_that_goes_away_leaves_no_work_running(server):
    request = json.dumps(body(vessel={"draft": 2.0, "cell_m": 40})).encode()
    host, port = server.url.removeprefix("http://").rstrip("/").split(":")
    for _ in range(6):
        s = socket.create_connection((host, int(port)))
        s.sendall(
            f"POST /api/plan HTTP/1.1\r\nHost: {host}:{port}\r\nContent-Type: application/json\r\n".encode()
            + f"Content-Length: {len(request)}\r\n\r\n".encode() + request
        )
        s.close()
    deadline = time.time() + 120
    while time.time() < deadline:
        jobs = server.json("GET", "/api/status")[1]["jobs"]
        if jobs["running"] == 0 and jobs["queued"] == 0:
            break
        time.sleep(0.2)
    assert jobs["running"] == 0 and jobs["queued"] == 0, jobs
    assert jobs["failed"] == 0
    print("jobs after the clients went away:", jobs)


def test_concurrent_requests_are_answered_as_one_at_a_time(server):
    rng = random.Random(7)
    pairs = [
        (FROM, TO), ("38.95,-76.40", "38.60,-76.42"), ("38.80,-76.38", "38.45,-76.35"),
        ("38.990,-76.500", TO),  # on land
        (FROM, "40.0,-76.0"),  # outside the charts
    ]
    reference = {p: server.json("POST", "/api/plan", body(*p)) for p in pairs}
    rss = []
    for _ in range(3):
        asks = [rng.choice(pairs) for _ in range(80)]
        with concurrent.futures.ThreadPoolExecutor(16) as pool:
            answers = list(pool.map(lambda p: server.json("POST", "/api/plan", body(*p)), asks))
        for p, (status, doc) in zip(asks, answers):
            ref_status, ref = reference[p]
            assert status == ref_status
            assert without_timing({k: v for k, v in doc.items() if k != "grid"}) == without_timing(
                {k: v for k, v in ref.items() if k != "grid"}
            )
        rss.append(server.rss_kib())
    # Memory is flat once the grid is built and the workers have run: no round grows it.
    assert max(rss[1:]) < rss[0] * 1.05 + 16_000, rss


def test_a_portfolio_route_follows_the_charts_as_plan_route_does(tmp_path):
    """`plan serve` on a directory of several regions: a route without a cell size is planned
    through the portfolio's windows, as `plan route DIR` without --cell plans it."""
    noaa = ROOT / "tests/data/noaa"
    frm, to = "59.585,-151.420", "59.610,-151.255"
    s = Server(noaa, env={"SOURCE_DATE_EPOCH": EPOCH})
    try:
        status, api = s.json("POST", "/api/plan", {"from": frm, "to": to, "vessel": {"draft": 2}})
        assert status == 200, api
        gpx_status, _, gpx = s.request("POST", "/api/export/gpx", {"from": frm, "to": to, "vessel": {"draft": 2}})
        _, info = s.json("GET", "/api/info")
    finally:
        assert s.stop() == 0
    assert {c["name"] for c in info["cells"]} >= {"US4MD81M", "US5AK5SI", "US5AK5SJ"}
    run = subprocess.run(
        [plan_binary(), "route", str(noaa), "--from", frm, "--to", to, "--draft", "2", "--json", "-q",
         "--gpx", str(tmp_path / "route.gpx")],
        cwd=ROOT, capture_output=True, text=True, env={"SOURCE_DATE_EPOCH": EPOCH, "PATH": "/usr/bin:/bin"},
    )
    assert run.returncode == 0, run.stderr
    cli = json.loads(run.stdout)
    assert api["waypoints"] == cli["waypoints"]
    assert api["distance_nm"] == cli["distance_nm"]
    assert api["portfolio"]["cells_used"] == cli["portfolio"]["cells_used"] <= 3
    assert [w["cell_m"] for w in api["portfolio"]["windows"]] == [w["cell_m"] for w in cli["portfolio"]["windows"]]
    assert gpx_status == 200 and gpx == (tmp_path / "route.gpx").read_bytes()


def test_a_download_of_any_name_is_served_under_that_name(server):
    """Names with non-ASCII letters, U+2028 or a dash once made the header invalid (500)."""
    name = "Hafen Kiel–Ærø\u2028Süd"
    status, headers, data = server.request("POST", "/api/export/gpx", {**body(), "file": name})
    assert status == 200, data[:300]
    disposition = headers["content-disposition"]
    assert disposition.startswith('attachment; filename="Hafen Kiel__r__S_d.gpx"; ')
    encoded = disposition.split("filename*=UTF-8''", 1)[1]
    assert urllib.parse.unquote(encoded, encoding="utf-8") == name + ".gpx"
    status, _, data = server.request("POST", "/api/export/gpx", {**body(), "file": "a\r\nSet-Cookie: x"})
    assert status == 400 and "control characters" in json.loads(data)["error"]


def test_requests_for_another_host_name_are_refused(server):
    """DNS rebinding: a page whose name points at 127.0.0.1 sends its own name as Host."""
    port = server.url.rstrip("/").rsplit(":", 1)[1]
    status, _, data = server.request("GET", "/api/info", headers={"Host": f"evil.example:{port}"})
    assert status == 403
    assert json.loads(data)["error"] == (
        "this server answers requests for localhost or its IP address, not for 'evil.example' "
        "(start it with --allow-host evil.example to answer those)")
    for host in (f"localhost:{port}", f"127.0.0.1:{port}"):
        status, _, _ = server.request("GET", "/api/info", headers={"Host": host})
        assert status == 200, host


def test_a_page_of_another_origin_may_not_plan(server):
    own = server.url.rstrip("/")
    status, _, data = server.request("POST", "/api/plan", body(), headers={"Origin": "http://evil.example"})
    assert status == 403
    assert "a page of another origin (http://evil.example) may not ask this server to POST" in json.loads(data)["error"]
    status, _, _ = server.request("POST", "/api/plan", body(), headers={"Origin": own})
    assert status == 200
    # Reading is not refused: a foreign page cannot read the answer without CORS headers.
    status, _, _ = server.request("GET", "/api/info", headers={"Origin": "http://evil.example"})
    assert status == 200
