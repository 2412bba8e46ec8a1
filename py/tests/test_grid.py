"""Grid arrays checked with NumPy against the paper's weight formula; frames; pickling; grids
made from arrays."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import encroute
from conftest import GOAL, LAND, START


def paper_weights(blocked: np.ndarray) -> np.ndarray:
    """Eq. 1 of the paper, independently: w = 1 for n = 0, 1 + ½·2^(n−1) for n ≥ 1 blocked
    8-neighbours (outside the grid counts as blocked); infinity on blocked cells."""
    padded = np.pad(blocked, 1, constant_values=True).astype(np.int32)
    h, w = blocked.shape
    n = sum(
        padded[1 + dr : 1 + dr + h, 1 + dc : 1 + dc + w]
        for dr in (-1, 0, 1)
        for dc in (-1, 0, 1)
        if (dr, dc) != (0, 0)
    )
    weights = np.where(n == 0, 1.0, 1.0 + 0.5 * np.exp2(n - 1.0)).astype(np.float32)
    weights[blocked] = np.inf
    return weights


def test_arrays_follow_the_weight_formula(grid: encroute.Grid) -> None:
    blocked, weights = grid.blocked, grid.weights
    assert blocked.dtype == np.bool_ and weights.dtype == np.float32
    assert blocked.shape == weights.shape == grid.shape == (grid.height, grid.width)
    assert 0 < blocked.sum() == grid.blocked_count < blocked.size
    np.testing.assert_array_equal(weights, paper_weights(blocked))
    assert set(np.unique(weights[~blocked])) <= {1.0, 1.5, 2.0, 3.0, 5.0, 9.0, 17.0, 33.0, 65.0}
    counts = grid.neighbour_counts
    assert counts.max() <= 8 and (counts[0, :] >= 3).all()  # the outside counts as blocked


def test_arrays_are_read_only_views_made_once(grid: encroute.Grid) -> None:
    assert grid.blocked is grid.blocked and grid.weights is grid.weights
    with pytest.raises(ValueError):
        grid.blocked[0, 0] = False


def test_cells_and_positions(grid: encroute.Grid, grid_deg: encroute.Grid) -> None:
    for g in (grid, grid_deg):
        row, col = g.cell_of(*START)
        lat, lon = g.center_of(row, col)
        assert g.cell_of(lat, lon) == (row, col)
        dx, dy = g.cell_size_m
        assert abs(lat - START[0]) * 111_000 < dy and not g.blocked[row, col]
        assert g.cell_of(0.0, 0.0) is None
        with pytest.raises(IndexError):
            g.center_of(g.height, 0)
        land = g.cell_of(*LAND)
        assert g.blocked[land] and "land" in (g.reason(*land) or "")
    assert grid.frame["kind"] == "metric" and "+proj=tmerc" in grid.crs
    assert grid.cell_size_m == (50.0, 50.0)
    # Degree grid: the geo-transform gives lon/lat of cell corners directly.
    x0, dx, _, y0, _, dy = grid_deg.geo_transform
    assert dx == pytest.approx(0.005) and dy == pytest.approx(-0.005)
    lat, lon = grid_deg.center_of(7, 11)
    assert lon == pytest.approx(x0 + 11.5 * dx) and lat == pytest.approx(y0 + 7.5 * dy)
    assert grid_deg.frame["kind"] == "degrees" and "+proj=longlat" in grid_deg.crs


def test_bbox_and_vessel_change_the_grid(chart: encroute.Chart) -> None:
    box = chart.grid(encroute.Vessel(2.5, ukc=0.5), cell=100, bbox=(-76.45, 38.6, -76.35, 38.7))
    assert 80 <= box.width <= 100 and 100 <= box.height <= 120
    deeper = chart.grid(encroute.Vessel(6.0), cell=100, bbox=(-76.45, 38.6, -76.35, 38.7))
    assert (deeper.blocked >= box.blocked).all() and deeper.blocked_count > box.blocked_count
    v = encroute.Vessel(2.5, 0.5, 50, air_draft=20, allow_areas=["RESTRN=7", "RESTRN=14"])
    assert (v.draft, v.ukc, v.clearance, v.air_draft, v.safety_depth) == (2.5, 0.5, 50, 20, 3.0)
    assert pickle.loads(pickle.dumps(v)) == v and "allow_areas=['RESTRN=7', 'RESTRN=14']" in repr(v)


def test_pickled_grid_plans_the_same(grid: encroute.Grid) -> None:
    copy = pickle.loads(pickle.dumps(grid))
    assert copy.shape == grid.shape and copy.geo_transform == grid.geo_transform
    np.testing.assert_array_equal(copy.blocked, grid.blocked)
    np.testing.assert_array_equal(copy.weights, grid.weights)
    land = grid.cell_of(*LAND)
    assert copy.reason(*land) == grid.reason(*land)
    assert copy.vessel == grid.vessel
    a, b = grid.plan(START, GOAL), copy.plan(START, GOAL)
    assert a.waypoints == b.waypoints and a.metrics["distance_nm"] == b.metrics["distance_nm"]


#: The reasons of a grid as version 2 pickled them (class, RCID, cell, sentence), one of every
#: kind a build makes, and how the grid prints each.
VERSION_2_REASONS = [
    ((71, 5213, "US4MD81M", "land"), "land (LNDARE, RCID 5213 in US4MD81M)"),
    (
        (42, 17, "US4MD81M", "depth area DRVAL1 1.8 m < safety depth 3 m"),
        "depth area DRVAL1 1.8 m < safety depth 3 m (DEPARE, RCID 17 in US4MD81M)",
    ),
    (
        (129, 18, "US4MD81M", "sounding 2.9 m < safety depth 3 m"),
        "sounding 2.9 m < safety depth 3 m (SOUNDG, RCID 18 in US4MD81M)",
    ),
    (
        (86, 19, "US4MD81M", "obstruction of unknown depth (no VALSOU)"),
        "obstruction of unknown depth (no VALSOU) (OBSTRN, RCID 19 in US4MD81M)",
    ),
    (
        (159, 20, "US4MD81M", "non-dangerous wreck of unknown depth, taken as 20 m < safety depth 25 m"),
        "non-dangerous wreck of unknown depth, taken as 20 m < safety depth 25 m (WRECKS, RCID 20 in US4MD81M)",
    ),
    ((153, 21, "", "rock awash (WATLEV 5)"), "rock awash (WATLEV 5) (UWTROC, RCID 21)"),
    (
        (11, 22, "US4MD81M", "bridge vertical clearance VERCLR 12 m < air draft 15 m"),
        "bridge vertical clearance VERCLR 12 m < air draft 15 m (BRIDGE, RCID 22 in US4MD81M)",
    ),
    (
        (21, 23, "US4MD81M", "overhead cable of unknown vertical clearance"),
        "overhead cable of unknown vertical clearance (CBLOHD, RCID 23 in US4MD81M)",
    ),
    (
        (112, 24, "US4MD81M", "restricted area: entry prohibited (RESTRN 7)"),
        "restricted area: entry prohibited (RESTRN 7) (RESARE, RCID 24 in US4MD81M)",
    ),
    ((302, 0, "", "outside the charts' coverage"), "outside the charts' coverage"),
    ((71, 5213, "US4MD81M", "within 50 m of land"), "within 50 m of land (LNDARE, RCID 5213 in US4MD81M)"),
    ((302, 0, "", "within 50 m of outside the charts' coverage"), "within 50 m of outside the charts' coverage"),
]


def test_grids_pickled_by_version_2_still_load() -> None:
    """A version 2 state written by hand: its sentences come back as the same reasons, and the
    grid pickles again (version 3, typed reasons) to the same grid."""
    n = len(VERSION_2_REASONS)
    w, h = n + 2, 2
    mask = np.zeros((h, w), dtype=bool)
    mask[0, :n] = True
    reason_of = np.zeros((h, w), dtype="<u4")
    reason_of[0, :n] = np.arange(1, n + 1)
    state = (
        2,
        ("metric", [-76.4, 38.9, 0.0, 0.0, 10.0]),
        (w, h),
        mask.astype(np.uint8).tobytes(),
        reason_of.tobytes(),
        [r for r, _ in VERSION_2_REASONS],
        encroute.Vessel(2.0, ukc=1.0, clearance=50.0, air_draft=15.0),
        None,
    )
    grid = encroute.Grid._restore(state)
    assert [grid.reason(0, c) for c in range(n)] == [shown for _, shown in VERSION_2_REASONS]
    assert grid.reason(0, n) is None and grid.reason(1, 0) is None
    copy = pickle.loads(pickle.dumps(grid))
    assert [copy.reason(0, c) for c in range(w)] == [grid.reason(0, c) for c in range(w)]
    np.testing.assert_array_equal(copy.blocked, grid.blocked)
    assert copy.__reduce__()[1][0][0] == 3
    # A sentence this encroute does not know is refused, not guessed.
    bad = state[:5] + ([(71, 1, "", "lava")],) + state[6:]
    with pytest.raises(encroute.EncrouteError, match="lava"):
        encroute.Grid._restore(bad)


def island(h: int = 30, w: int = 40) -> np.ndarray:
    mask = np.zeros((h, w), dtype=bool)
    mask[10:20, 15:25] = True
    return mask


def test_grid_from_arrays_plans_around_the_island() -> None:
    mask = island()
    g = encroute.Grid.from_arrays(mask, cell_size_m=10.0, origin=(38.9, -76.5))
    np.testing.assert_array_equal(g.blocked, mask)
    np.testing.assert_array_equal(g.weights, paper_weights(mask))
    start, goal = g.center_of(15, 2), g.center_of(15, 37)
    route = g.plan(start, goal)
    for r, c in route.path:
        assert not mask[r, c]
    assert route.waypoints[0] == pytest.approx(start) and route.waypoints[-1] == pytest.approx(goal)
    # Integers work as a mask, the paper's weights can be handed back, degree cells too.
    same = encroute.Grid.from_arrays(mask.astype(np.uint8), 10.0, origin=(38.9, -76.5), weights=g.weights)
    assert same.plan(start, goal).waypoints == route.waypoints
    deg = encroute.Grid.from_arrays(mask, cell_deg=0.001, origin=(38.9, -76.5))
    assert deg.center_of(0, 0) == pytest.approx((38.8995, -76.4995))
    assert all(not mask[r, c] for r, c in deg.plan(deg.center_of(15, 2), deg.center_of(15, 37)).path)


def test_grid_from_arrays_refuses_what_it_cannot_use() -> None:
    mask = island()
    with pytest.raises(encroute.GridError, match="2-D"):
        encroute.Grid.from_arrays(mask.ravel(), cell_size_m=10.0)
    with pytest.raises(encroute.GridError, match="weights"):
        encroute.Grid.from_arrays(mask, cell_size_m=10.0, weights=np.ones((3, 3)))
    bad = paper_weights(mask)
    bad[0, 0] = 0.5
    with pytest.raises(encroute.GridError, match="row 0, column 0 is 0.5"):
        encroute.Grid.from_arrays(mask, cell_size_m=10.0, weights=bad)
    with pytest.raises(encroute.OptionError):
        encroute.Grid.from_arrays(mask)
    with pytest.raises(ValueError):
        encroute.Grid.from_arrays(mask, cell_size_m=-1.0)
