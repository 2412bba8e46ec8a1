"""Every exception class, raised where it should be, with the command line's message."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import encroute
from conftest import GOAL, LAND, MD, START

PLAN = os.environ.get("ENCROUTE_PLAN")


def cli_error(*args: str) -> str:
    """The message `plan` prints for a failing command, without its `plan: error: ` prefix."""
    assert PLAN
    out = subprocess.run([PLAN, *args], capture_output=True, text=True, check=False)
    assert out.returncode != 0
    line = out.stderr.strip().splitlines()[0]
    return line.removeprefix("plan: error: ")


def test_the_tree() -> None:
    for cls in (encroute.ChartError, encroute.GridError, encroute.NoRouteError,
                encroute.OptionError, encroute.ExportError, encroute.InternalError):
        assert issubclass(cls, encroute.EncrouteError) and cls.__module__ == "encroute"
    assert issubclass(encroute.EndpointError, encroute.NoRouteError)
    assert issubclass(encroute.OptionError, ValueError)
    assert issubclass(encroute.ExportError, OSError)
    assert not issubclass(encroute.EncrouteError, ValueError)


# What the command line and the package add to a path that is not a chart.
CHART_HINT = ("give S-57 base cells (.000, their updates beside them are applied), "
              "exchange-set catalogues (CATALOG.031) or directories holding them")


def test_chart_errors(tmp_path: Path) -> None:
    missing = tmp_path / "NOPE.000"
    garbage = tmp_path / "XX000000.000"
    garbage.write_bytes(b"this is not ISO 8211" * 10)
    truncated = tmp_path / "US4MD81M.000"  # the real cell cut inside its records
    truncated.write_bytes(MD.read_bytes()[:4000])
    update = MD.with_suffix(".001")  # an update, not a base cell
    messages = {}
    for path in (missing, garbage, truncated, update):
        with pytest.raises(encroute.ChartError) as e:
            encroute.Chart.open(path)
        messages[path] = str(e.value)
        if PLAN:  # word for word what `plan` prints
            assert cli_error("info", str(path)) == messages[path]
    assert messages[missing] == f"{missing} does not exist; {CHART_HINT}"
    assert messages[garbage] == (f"{garbage} is not an S-57 chart "
                                 f"(it does not start with an ISO 8211 record); {CHART_HINT}")
    assert messages[truncated] == (f"malformed data in {truncated}, record 3, at byte 1884: the data "
                                   "ends early (35293 bytes needed, 2116 left); "
                                   "the file is damaged or not an S-57 cell")
    assert messages[update].startswith(f"invalid input {update}") and "update file" in messages[update]
    with pytest.raises(encroute.OptionError):
        encroute.Chart.open([])
    with pytest.raises(encroute.OptionError):
        encroute.Chart.open(42)  # type: ignore[arg-type]


def test_grid_errors(chart: encroute.Chart, vessel: encroute.Vessel) -> None:
    with pytest.raises(encroute.GridError, match="does not overlap") as e:
        chart.grid(vessel, bbox=(10.0, 10.0, 10.1, 10.1))
    if PLAN:  # the command line says what it was doing, then the same sentence
        assert cli_error("grid", str(MD), "--draft", "2.5", "--ukc", "0.5",
                                         "--bbox", "10,10,10.1,10.1").endswith(str(e.value))
    with pytest.raises(encroute.GridError, match="MiB"):
        chart.grid(vessel, cell=5, memory_limit=1 << 20)
    with pytest.raises(encroute.OptionError, match="cell size"):
        chart.grid(vessel, cell=0.0)


def test_route_errors(grid: encroute.Grid) -> None:
    with pytest.raises(encroute.EndpointError, match="start .* lies on land") as e:
        grid.plan(LAND, START)
    assert "nearest navigable water" in str(e.value)
    with pytest.raises(encroute.EndpointError, match="outside the grid"):
        grid.plan(START, (10.0, 10.0))
    wall = np.zeros((20, 20), dtype=bool)
    wall[:, 10] = True
    walled = encroute.Grid.from_arrays(wall, cell_size_m=10.0, origin=(38.0, -76.0))
    with pytest.raises(encroute.NoRouteError, match="separate waters") as e:
        walled.plan(walled.center_of(5, 2), walled.center_of(5, 17))
    assert not isinstance(e.value, encroute.EndpointError)
    # A grid from arrays knows no causes: nothing says what would open it.
    assert e.value.blocked is None and e.value.draft is None and e.value.planned is None
    # A blocked endpoint within the snap distance moves to the nearest navigable cell.
    lake = np.zeros((20, 20), dtype=bool)
    lake[5:8, 5:8] = True
    g = encroute.Grid.from_arrays(lake, cell_size_m=10.0, origin=(38.0, -76.0))
    with pytest.raises(encroute.EndpointError, match="snap distance"):
        g.plan(g.center_of(6, 6), g.center_of(15, 15), snap=5.0)
    route = g.plan(g.center_of(6, 6), g.center_of(15, 15), snap=25.0)
    (snap,) = route.snaps
    assert snap["which"] == "start" and snap["distance_m"] == pytest.approx(20.0)


def test_no_route_says_where_by_what_and_what_opens_it(chart: encroute.Chart) -> None:
    # The README's careful vessel: with the zone-of-confidence margin the way down the bay
    # is too shallow off the Choptank.
    rules = dict(avoid_areas=["CBLARE", "RESTRN=8"], allow_areas=["MIPARE"], zoc_margin=True,
                 comfort=200.0)
    careful = encroute.Vessel(draft=2.5, ukc=0.5, **rules)
    with pytest.raises(encroute.NoRouteError, match="separate waters") as e:
        chart.grid(careful, cell=50).plan(START, GOAL)
    err = e.value
    assert not isinstance(err, encroute.EndpointError)
    (shoal,) = err.blocked
    assert shoal["feature"] == {"class": "DEPARE", "rcid": 4360, "cell": "US4MD81M"}
    assert "(ZOC A2/B or worse) < safety depth 3 m" in shoal["cause"]
    lat, lon = shoal["at"]
    assert 38.6 < lat < 38.7 and -76.4 < lon < -76.3
    assert shoal["cells"] > 1 and shoal["opens"] == "a draft of at most 2.02 m"
    assert err.draft == 2.02 and err.clearance is None and err.air_draft is None
    assert err.allow_areas == [] and err.leave_out == []
    assert err.opening["changes"] == ["a draft of at most 2.02 m"]
    assert err.way[0] == pytest.approx(START, abs=0.001) and len(err.way) > 2
    assert err.planned is True and err.distance_nm > 30.0
    assert "A draft of at most 2.02 m" in str(err)
    # Given back, the draft plans the route the error measured.
    route = chart.grid(encroute.Vessel(draft=err.draft, ukc=0.5, **rules), cell=50).plan(START, GOAL)
    assert route.metrics["distance_nm"] == pytest.approx(err.distance_nm)
    # The command line says the same.
    assert str(err) == cli_error(
        "route", str(MD), "--from", "38.990,-76.370", "--to", "38.410,-76.349", "--draft", "2.5",
        "--ukc", "0.5", "--cell", "50", "--avoid", "CBLARE,RESTRN=8", "--allow", "MIPARE",
        "--zoc-margin", "--comfort", "200", "-q")


def test_option_errors(chart: encroute.Chart, grid: encroute.Grid, vessel: encroute.Vessel) -> None:
    with pytest.raises(encroute.OptionError, match="unknown algorithm"):
        grid.plan(START, START, algorithm="bfs")
    with pytest.raises(encroute.OptionError, match="snap"):
        grid.plan(START, START, snap=-1.0)
    with pytest.raises(encroute.OptionError) as same:
        grid.plan(START, START)
    assert str(same.value) == cli_error("route", MD, "--from", f"{START[0]},{START[1]}", "--to",
                                        f"{START[0]},{START[1]}", "--draft", "2", "--cell", "200", "-q")
    with pytest.raises(encroute.OptionError, match="unknown object class"):
        chart.features(class_="NOTACLASS")
    with pytest.raises(encroute.OptionError, match="draft"):
        encroute.Vessel(draft=-1)
    with pytest.raises(encroute.OptionError, match="'MARCULX' is not an S-57 object class"):
        encroute.Vessel(draft=1, avoid_areas=["MARCULX"])
    with pytest.raises(encroute.OptionError, match="MARCUL cannot be preferred"):
        encroute.Vessel(draft=1, prefer_areas=["MARCUL"])
    with pytest.raises(encroute.OptionError, match="given in two"):
        encroute.Vessel(draft=1, avoid_areas=["MIPARE"], allow_areas=["mipare"])
    with pytest.raises(ValueError, match="not both"):
        chart.grid(vessel, cell=50, cell_deg=0.005)


def test_export_errors(grid: encroute.Grid, tmp_path: Path) -> None:
    route = grid.plan(START, GOAL)
    with pytest.raises(encroute.ExportError, match="cannot write"):
        route.to_png(tmp_path / "no" / "such" / "dir.png")
    with pytest.raises(OSError):
        route.write_mcap(tmp_path / "missing-dir" / "x.mcap")
    with pytest.raises(encroute.ExportError):
        route.to_rtz(xtd_m=1e9)
    with pytest.raises(encroute.ExportError):
        route.to_png(tmp_path / "big.png", size=0)
