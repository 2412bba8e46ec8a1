"""Portfolio: a whole ENC_ROOT indexed and cached, routes that pick their cells and follow the
charts' resolution, and the command line's errors and files for the same route."""

from __future__ import annotations

import json
import os
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import encroute
from conftest import DATA, MD

PLAN = os.environ.get("ENCROUTE_PLAN")
GREAT_LAKES = DATA / "noaa-great-lakes" / "ENC_ROOT"
# Annapolis: the approach chart US4MD81M (1:80,000) and the harbour cell US5MD1MC (1:12,000).
ANNAPOLIS = [MD, DATA / "noaa-cells" / "US5MD1MC" / "US5MD1MC.000"]
OFF_ANNAPOLIS = (38.930, -76.400)
HARBOUR = (38.9762, -76.4768)
VESSEL = encroute.Vessel(draft=2.5, ukc=0.5)
# The same vessel keeping 10 m from every danger: another grid, another route.
WIDE = encroute.Vessel(draft=2.5, ukc=0.5, clearance=10)
CLI_VESSEL = ["--draft", "2.5", "--ukc", "0.5"]


def latlon(p: tuple[float, float]) -> str:
    return f"{p[0]},{p[1]}"


def plan_cli(*args: str, cache: Path) -> subprocess.CompletedProcess[str]:
    """`plan` with its index cache in `cache` (never the user's)."""
    assert PLAN
    env = {**os.environ, "ENCROUTE_CACHE_DIR": str(cache)}
    return subprocess.run([PLAN, *args], capture_output=True, text=True, check=False, env=env)


def cli_error(*args: str, cache: Path) -> str:
    """The message `plan` prints for a failing command, without its `plan: error: ` prefix."""
    out = plan_cli(*args, cache=cache)
    assert out.returncode != 0, out.stdout
    (line,) = [l for l in out.stderr.splitlines() if l.startswith("plan: error: ")]
    return line.removeprefix("plan: error: ")


@pytest.fixture(scope="module")
def annapolis(tmp_path_factory: pytest.TempPathFactory) -> encroute.Portfolio:
    return encroute.Portfolio.open(ANNAPOLIS, cache_dir=tmp_path_factory.mktemp("cache"))


@pytest.fixture(scope="module")
def harbour_route(annapolis: encroute.Portfolio) -> encroute.PortfolioRoute:
    return annapolis.plan(OFF_ANNAPOLIS, HARBOUR, VESSEL)


def test_great_lakes_index_is_cached(tmp_path: Path) -> None:
    lakes = encroute.Portfolio.open(GREAT_LAKES, cache_dir=tmp_path)
    assert len(lakes) == len(lakes.cells) == 119
    assert len(lakes.cancelled) == 5
    found = len(lakes.cells) + len(lakes.cancelled)
    assert lakes.stats["summarised"] == found and lakes.stats["cached"] == 0
    assert lakes.stats["cancelled"] == 5 and lakes.stats["time_ms"] > 0
    assert any(tmp_path.iterdir()), "the index cache was written"
    names = {c["name"] for c in lakes.cells}
    for c in lakes.cancelled:
        assert c["name"] not in names
        assert re.fullmatch(r".*\.\d\d\d", c["by"]) and not c["by"].endswith(".000")
        assert any(c["name"] in p and p.startswith("warning: ") for p in lakes.problems)
    assert {c["band"] for c in lakes.cells} >= {4, 5, 6}
    west, south, east, north = lakes.extent
    for c in lakes.cells:
        w, s, e, n = c["coverage_bbox"]
        assert west <= w < e <= east and south <= s < n <= north
        assert c["scale"] > 0 and c["edition"] >= 1 and c["path"].endswith(".000")
    # Off Rochester, NY: the largest-scale cell whose coverage holds the position decides it.
    rochester = lakes.governing((43.27, -77.60))
    assert rochester in names
    (cell,) = [c for c in lakes.cells if c["name"] == rochester]
    w, s, e, n = cell["coverage_bbox"]
    assert w <= -77.60 <= e and s <= 43.27 <= n
    assert lakes.governing((10.0, 10.0)) is None
    # The second open reads every cell's summary from the cache.
    again = encroute.Portfolio.open(str(GREAT_LAKES), cache_dir=str(tmp_path))
    assert again.stats["cached"] == found and again.stats["summarised"] == 0
    assert again.cells == lakes.cells and again.cancelled == lakes.cancelled
    assert again.decoded == 0, "indexing decodes no feature"


def test_no_cache(tmp_path: Path) -> None:
    one = encroute.Portfolio.open(ANNAPOLIS[1], cache_dir=False)
    two = encroute.Portfolio.open(ANNAPOLIS[1], cache_dir=False)
    assert one.stats["cached"] == two.stats["cached"] == 0
    assert one.paths == [str(ANNAPOLIS[1])] and [c["name"] for c in one.cells] == ["US5MD1MC"]


def test_the_harbour_route_uses_harbour_cells(
    annapolis: encroute.Portfolio, harbour_route: encroute.PortfolioRoute
) -> None:
    route = harbour_route
    assert {c["name"]: c["scale"] for c in annapolis.cells} == {"US4MD81M": 80_000, "US5MD1MC": 12_000}
    assert annapolis.governing(HARBOUR) == "US5MD1MC"
    assert route.windows and all(w["cell_m"] == 6.0 for w in route.windows), route.windows
    assert route.cells_used == 2 and annapolis.decoded == 2
    assert route.blocked_window is None
    m = route.metrics
    assert set(m) == {"algorithm", "weights", "smoothed", "distance_nm", "route_nodes",
                      "nodes_traversed", "potential_hazards", "turns", "total_turn_deg",
                      "min_clearance_m", "grid_clearance_m", "cost", "time_ms"}
    assert m["potential_hazards"] == 0 and m["route_nodes"] == len(route) == len(route.waypoints)
    assert 2.5 < m["distance_nm"] < 8
    (lat0, lon0), (lat1, lon1) = route.waypoints[0], route.waypoints[-1]
    cell_deg = 6 / 111_000
    assert abs(lat0 - OFF_ANNAPOLIS[0]) < cell_deg and abs(lon0 - OFF_ANNAPOLIS[1]) < 2 * cell_deg
    assert abs(lat1 - HARBOUR[0]) < cell_deg and abs(lon1 - HARBOUR[1]) < 2 * cell_deg
    assert route.algorithm == "improved-astar" and route.snaps == []
    assert route.__geo_interface__["type"] == "LineString"
    for w in route.windows:
        assert w["width"] > 0 and w["height"] > 0 and w["charts"] >= 1
        west, south, east, north = w["bbox"]
        assert west < east and south < north
    assert "PortfolioRoute" in repr(route) and "Portfolio" in repr(annapolis)


def test_decoded_cells_stay_between_routes(
    annapolis: encroute.Portfolio, harbour_route: encroute.PortfolioRoute
) -> None:
    again = annapolis.plan(OFF_ANNAPOLIS, HARBOUR, VESSEL)
    assert again.waypoints == harbour_route.waypoints and annapolis.decoded == 2
    # Another vessel on the same portfolio: its own grid, the same decoded cells.
    wide = annapolis.plan(OFF_ANNAPOLIS, HARBOUR, WIDE)
    assert wide.waypoints != harbour_route.waypoints and wide.blocked_window is None
    assert annapolis.decoded == 2
    # Threads for different vessels take turns on the portfolio; each gets its own vessel's route.
    vessels = [VESSEL, WIDE]
    with ThreadPoolExecutor(max_workers=2) as pool:
        routes = list(pool.map(lambda v: annapolis.plan(OFF_ANNAPOLIS, HARBOUR, v), vessels))
        assert len(annapolis.cells) == 2  # the index answers while the routes are planned
    assert [r.waypoints for r in routes] == [harbour_route.waypoints, wide.waypoints]


def test_fixed_cell_size(annapolis: encroute.Portfolio) -> None:
    route = annapolis.plan(OFF_ANNAPOLIS, HARBOUR, VESSEL, cell=50)
    assert route.windows and {w["cell_m"] for w in route.windows} == {50.0}
    assert route.blocked_window is None and route.cells_used == 2


def test_drawn_on_the_overview(harbour_route: encroute.PortfolioRoute, tmp_path: Path) -> None:
    harbour_route.to_png(tmp_path / "r.png", size=600)
    assert (tmp_path / "r.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    harbour_route.write_mcap(tmp_path / "r.mcap")
    assert (tmp_path / "r.mcap").read_bytes()[:8] == b"\x89MCAP0\r\n"


def test_outside_coverage(annapolis: encroute.Portfolio, tmp_path: Path) -> None:
    nowhere = (10.0, 10.0)
    with pytest.raises(encroute.EndpointError, match="start 10.0000 N .* lies outside every chart") as e:
        annapolis.plan(nowhere, HARBOUR, VESSEL)
    with pytest.raises(encroute.EndpointError, match="^goal "):
        annapolis.plan(OFF_ANNAPOLIS, nowhere, VESSEL)
    if PLAN:  # word for word what `plan route DIR …` prints
        cli = cli_error("route", *map(str, ANNAPOLIS), "--from", latlon(nowhere),
                        "--to", latlon(HARBOUR), *CLI_VESSEL, cache=tmp_path)
        assert cli == str(e.value)


def test_open_errors(tmp_path: Path) -> None:
    missing = tmp_path / "NOPE.000"
    with pytest.raises(encroute.ChartError) as e:
        encroute.Portfolio.open(missing, cache_dir=False)
    assert str(e.value).startswith(f"{missing} does not exist; give S-57")
    if PLAN:
        assert cli_error("route", str(missing), "--from", latlon(OFF_ANNAPOLIS), "--to",
                         latlon(HARBOUR), *CLI_VESSEL, cache=tmp_path) == str(e.value)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(encroute.ChartError) as e:
        encroute.Portfolio.open(empty, cache_dir=False)
    if PLAN:
        assert cli_error("info", str(empty), cache=tmp_path) == str(e.value)
    with pytest.raises(encroute.OptionError):
        encroute.Portfolio.open([])
    with pytest.raises(encroute.OptionError, match="cache_dir"):
        encroute.Portfolio.open(ANNAPOLIS[1], cache_dir=True)  # type: ignore[arg-type]


def test_plan_option_errors(annapolis: encroute.Portfolio) -> None:
    with pytest.raises(encroute.OptionError, match="unknown algorithm"):
        annapolis.plan(OFF_ANNAPOLIS, HARBOUR, VESSEL, algorithm="bfs")
    with pytest.raises(encroute.OptionError, match="snap"):
        annapolis.plan(OFF_ANNAPOLIS, HARBOUR, VESSEL, snap=-1.0)
    with pytest.raises(encroute.OptionError, match="cell"):
        annapolis.plan(OFF_ANNAPOLIS, HARBOUR, VESSEL, cell=0.0)


def without_times(text: str) -> str:
    """The file with its clocks blanked: GeoJSON's search `time_ms`, GPX's `<time>`."""
    text = re.sub(r'"time_ms":[-0-9.eE+]+', '"time_ms":0', text)
    return re.sub(r"<time>[^<]*</time>", "<time/>", text)


@pytest.mark.skipif(not PLAN, reason="ENCROUTE_PLAN (the release plan binary) is not set")
def test_files_equal_plan_route(harbour_route: encroute.PortfolioRoute, tmp_path: Path) -> None:
    """GeoJSON, GPX and RTZ of the same route are what `plan route CHARTS … --out` writes, byte
    for byte but for the clocks (the search time, GPX's creation time)."""
    name = "Annapolis harbour"
    out = plan_cli("route", *map(str, ANNAPOLIS), "--from", latlon(OFF_ANNAPOLIS),
                   "--to", latlon(HARBOUR), *CLI_VESSEL, "--name", name, "--quiet",
                   "--out", str(tmp_path / "r.geojson"), "--gpx", str(tmp_path / "r.gpx"),
                   "--rtz", str(tmp_path / "harbour.rtz"), cache=tmp_path / "cache")
    assert out.returncode == 0, out.stderr
    cli = (tmp_path / "r.geojson").read_text()
    ours = harbour_route.to_geojson(name)
    assert json.loads(ours)["features"][0]["properties"]["time_ms"] > 0
    assert without_times(ours) == without_times(cli)
    assert without_times(harbour_route.to_gpx(name)) == without_times((tmp_path / "r.gpx").read_text())
    # IEC 61174 names the route after the file.
    assert harbour_route.to_rtz("harbour") == (tmp_path / "harbour.rtz").read_text()
