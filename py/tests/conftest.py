"""Shared fixtures: the real charts in the repository's tests/data, one chart and grid per run."""

from __future__ import annotations

from pathlib import Path

import pytest

import encroute

DATA = Path(__file__).parents[2] / "tests" / "data"
NOAA = DATA / "noaa"
MD = NOAA / "US4MD81M" / "US4MD81M.000"

# Off the Chesapeake Bay Bridge to the chart's southern edge (the planner's own end-to-end pair).
START = (38.990, -76.370)
GOAL = (38.410, -76.349)
LAND = (38.93, -76.30)

# Draft 2.5 m + under-keel clearance 0.5 m: water shallower than 3 m is dangerous.
SAFETY_DEPTH = 3.0


@pytest.fixture(scope="session")
def chart() -> encroute.Chart:
    return encroute.Chart.open(MD)


@pytest.fixture(scope="session")
def vessel() -> encroute.Vessel:
    return encroute.Vessel(draft=2.5, ukc=0.5, clearance=0.0)


@pytest.fixture(scope="session")
def grid(chart: encroute.Chart, vessel: encroute.Vessel) -> encroute.Grid:
    return chart.grid(vessel, cell=50)


@pytest.fixture(scope="session")
def grid_deg(chart: encroute.Chart, vessel: encroute.Vessel) -> encroute.Grid:
    return chart.grid(vessel, cell_deg=0.005)
