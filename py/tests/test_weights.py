"""`Grid.from_arrays(weights=...)`: the planners price moves with the caller's own cost map."""

from __future__ import annotations

import heapq
import math
import pickle

import numpy as np
import pytest

import encroute

ORIGIN = (38.9, -76.5)
CELL = 10.0  # metres

# The 8 moves: (row step, column step, length in cells).
MOVES = [(dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)]


def path_length_m(path: list[tuple[int, int]]) -> float:
    """Length of a path of 8-neighbour steps between cell centres, metres."""
    return sum(CELL * math.hypot(r1 - r0, c1 - c0) for (r0, c0), (r1, c1) in zip(path, path[1:]))


def path_cost(path: list[tuple[int, int]], weights: np.ndarray) -> float:
    """The planners' objective of a path: each step's length times the weight of the cell entered."""
    return sum(CELL * math.hypot(r1 - r0, c1 - c0) * float(weights[r1, c1])
               for (r0, c0), (r1, c1) in zip(path, path[1:]))


def dijkstra(blocked: np.ndarray, weights: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> float:
    """Weighted 8-neighbour Dijkstra on cell centres, written independently of encroute: a move
    costs its length in metres times the weight of the cell it enters, and a diagonal move needs
    both cells beside it free (no cutting the corner of a blocked cell). Returns inf when the
    goal cannot be reached."""
    h, w = blocked.shape
    free = ~blocked
    best = np.full((h, w), np.inf)
    best[start] = 0.0
    heap = [(0.0, start)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if (r, c) == goal:
            return d
        if d > best[r, c]:
            continue
        for dr, dc, length in MOVES:
            rr, cc = r + dr, c + dc
            if not (0 <= rr < h and 0 <= cc < w) or not free[rr, cc]:
                continue
            if dr and dc and not (free[r + dr, c] and free[r, c + dc]):
                continue
            nd = d + CELL * length * float(weights[rr, cc])
            if nd < best[rr, cc]:
                best[rr, cc] = nd
                heapq.heappush(heap, (nd, (rr, cc)))
    return math.inf


def band_grid(band_weight: float) -> tuple[np.ndarray, np.ndarray]:
    """Open water 30 × 40 with a band of columns 18-21 weighing `band_weight`, except in the
    southern rows 25-29, where the band has a gap of weight 1."""
    blocked = np.zeros((30, 40), dtype=bool)
    weights = np.ones((30, 40), dtype=np.float64)
    weights[:25, 18:22] = band_weight
    return blocked, weights


def test_a_route_detours_around_a_costly_band() -> None:
    blocked, weights = band_grid(50.0)
    g = encroute.Grid.from_arrays(blocked, CELL, origin=ORIGIN, weights=weights)
    # The grid holds the caller's weights, not the paper's (open water would be all 1).
    np.testing.assert_array_equal(g.weights, weights.astype(np.float32))
    assert g.weights.dtype == np.float32 and g.blocked_count == 0
    start, goal = g.center_of(5, 2), g.center_of(5, 37)
    plain = encroute.Grid.from_arrays(blocked, CELL, origin=ORIGIN)
    straight = plain.plan(start, goal, smooth=False)
    assert [r for r, _ in straight.path] == [5] * 36  # along row 5, through the band

    for algorithm in ("improved-astar", "dijkstra", "astar"):
        route = g.plan(start, goal, algorithm, weights=True, smooth=False)
        # Every cell of the route avoids the band: it goes round through the gap in the south.
        assert all(weights[r, c] == 1.0 for r, c in route.path), algorithm
        assert max(r for r, _ in route.path) >= 25
        # Only cells of weight 1 are entered: the cost is the route's length in metres, which
        # is longer than the straight line but far cheaper than crossing the band.
        assert route.cost == pytest.approx(path_length_m(route.path), rel=1e-9)
        assert route.metrics["cost"] == pytest.approx(route.cost, rel=1e-9)
        assert route.cost == pytest.approx(dijkstra(blocked, weights, (5, 2), (5, 37)), rel=1e-9)
        assert route.cost < path_cost(straight.path, weights) / 3
        assert route.metrics["distance_nm"] > 1.5 * straight.metrics["distance_nm"]
        assert route.metrics["distance_nm"] * 1852 == pytest.approx(path_length_m(route.path), rel=1e-3)

    # Smoothing keeps the search's objective, and its straight legs stay off the band too: on
    # a cost map a shortcut may not cost more than the legs it replaces.
    smooth = g.plan(start, goal, smooth=True)
    assert smooth.cost == pytest.approx(route.cost, rel=1e-9)
    cells = smooth.waypoint_cells
    assert 2 < len(cells) < len(route.path)
    for (r0, c0), (r1, c1) in zip(cells, cells[1:]):
        # Points along the leg, none of them exactly on a cell corner (a diagonal step of the
        # grid path itself passes the corner of a band cell). Cell centres are at integer
        # (row, col); a point's cell is the nearest centre.
        for t in (np.arange(2000) + 0.5) / 2000:
            r, c = round(r0 + t * (r1 - r0)), round(c0 + t * (c1 - c0))
            assert weights[r, c] == 1.0, f"leg {(r0, c0)} -> {(r1, c1)} crosses the band at {(r, c)}"


def test_a_cheap_band_is_crossed() -> None:
    # A band of weight 1.5 costs less to cross than the detour: the weights price, they do not block.
    blocked, weights = band_grid(1.5)
    g = encroute.Grid.from_arrays(blocked, CELL, origin=ORIGIN, weights=weights)
    route = g.plan(g.center_of(5, 2), g.center_of(5, 37), smooth=False)
    assert [r for r, _ in route.path] == [5] * 36
    assert route.cost == pytest.approx(CELL * (31 + 4 * 1.5), rel=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_weighted_planners_match_an_independent_dijkstra(seed: int) -> None:
    rng = np.random.default_rng(seed)
    blocked = rng.random((40, 40)) < 0.25
    blocked[:3, :3] = blocked[-3:, -3:] = False
    weights = rng.uniform(1.0, 20.0, (40, 40)).astype(np.float32)
    weights[blocked] = np.nan  # ignored on blocked cells
    g = encroute.Grid.from_arrays(blocked, CELL, origin=ORIGIN, weights=weights)
    expect = np.where(blocked, np.float32(np.inf), weights)
    np.testing.assert_array_equal(g.weights, expect)
    start, goal = (0, 0), (39, 39)
    exact = dijkstra(blocked, expect, start, goal)
    a, b = g.center_of(*start), g.center_of(*goal)
    assert math.isfinite(exact)  # these seeds join the corners
    route = g.plan(a, b, "improved-astar", smooth=False)
    assert route.cost == pytest.approx(exact, rel=1e-9)
    assert route.cost == pytest.approx(path_cost(route.path, expect), rel=1e-9)
    # Smoothing does not change the search's objective; the other weighted optimal planners agree.
    assert g.plan(a, b).cost == pytest.approx(exact, rel=1e-9)
    for algorithm in ("dijkstra", "astar"):
        assert g.plan(a, b, algorithm, weights=True).cost == pytest.approx(exact, rel=1e-9)


@pytest.mark.parametrize(("value", "shown"), [(float("nan"), "NaN"), (float("inf"), "inf"),
                                               (0.5, "0.5"), (-3.0, "-3"), (0.0, "0")])
def test_a_bad_weight_on_a_free_cell_is_refused_by_name(value: float, shown: str) -> None:
    blocked = np.zeros((6, 8), dtype=bool)
    blocked[1, 1] = True
    weights = np.full((6, 8), 2.0)
    weights[1, 1] = value  # a blocked cell: any weight is fine
    encroute.Grid.from_arrays(blocked, CELL, weights=weights)
    weights[4, 6] = value
    weights[5, 7] = value  # only the first bad cell is named
    with pytest.raises(encroute.GridError) as e:
        encroute.Grid.from_arrays(blocked, CELL, weights=weights)
    assert str(e.value) == (f"the weight of the free cell at row 4, column 6 is {shown}; "
                            "every free cell needs a finite weight of at least 1")
    with pytest.raises(encroute.GridError, match=r"\[6, 7\] but the mask is \[6, 8\]"):
        encroute.Grid.from_arrays(blocked, CELL, weights=np.ones((6, 7)))


def test_pickle_keeps_custom_weights_and_the_route() -> None:
    blocked, weights = band_grid(50.0)
    blocked[10:14, 5:9] = True
    g = encroute.Grid.from_arrays(blocked, CELL, origin=ORIGIN, weights=weights)
    copy = pickle.loads(pickle.dumps(g))
    np.testing.assert_array_equal(copy.weights, g.weights)
    np.testing.assert_array_equal(copy.blocked, g.blocked)
    assert copy.weights[blocked].tolist() == [math.inf] * int(blocked.sum())
    assert copy.weights[0, 20] == 50.0
    start, goal = g.center_of(5, 2), g.center_of(5, 37)
    a, b = g.plan(start, goal), copy.plan(start, goal)
    assert a.path == b.path and a.waypoints == b.waypoints and a.cost == b.cost
    assert a.metrics["distance_nm"] == b.metrics["distance_nm"]
    assert all(weights[r, c] == 1.0 for r, c in b.path)  # the copy still prices the band
    # A grid with the paper's weights still pickles to the paper's weights.
    paper = encroute.Grid.from_arrays(blocked, CELL, origin=ORIGIN)
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(paper)).weights, paper.weights)
    assert paper.weights[15, 20] == 1.0 and copy.weights[15, 20] == 50.0
