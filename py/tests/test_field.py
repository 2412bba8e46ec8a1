"""The fast exact search, cost-to-go fields and landmarks on US4MD81M: the costs of a weighted
Dijkstra, checked against a plain Python Dijkstra on the grid's own arrays."""

from __future__ import annotations

import heapq
import math
import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import encroute
from conftest import GOAL, LAND, START

MID = (38.70, -76.42)
NORTH = (38.80, -76.38)
PAIRS = [(START, GOAL), (NORTH, MID)]
STARTS = [START, MID, NORTH]


@pytest.fixture(scope="module")
def field(grid: encroute.Grid) -> encroute.Field:
    return grid.field_to(GOAL)


@pytest.fixture(scope="module")
def landmarked(grid: encroute.Grid) -> encroute.Grid:
    return grid.with_landmarks(4)


def rel(a: float, b: float) -> float:
    return abs(a - b) / max(abs(b), 1e-300)


@pytest.mark.parametrize(("start", "goal"), PAIRS)
def test_fast_has_the_cost_of_a_weighted_dijkstra(
    grid: encroute.Grid, start: tuple[float, float], goal: tuple[float, float]
) -> None:
    assert "fast" in encroute.ALGORITHMS
    fast = grid.plan(start, goal, algorithm="fast")
    exact = grid.plan(start, goal, algorithm="dijkstra", weights=True)
    assert fast.algorithm == "fast" and fast.metrics["weights"]
    assert rel(fast.cost, exact.cost) <= 1e-9, (fast.cost, exact.cost)
    assert fast.metrics["nodes_traversed"] < exact.metrics["nodes_traversed"]
    # Smoothing is on by default, as for the improved A*, and changes only the waypoints.
    rough = grid.plan(start, goal, algorithm="fast", smooth=False)
    assert len(rough) == len(rough.path) > len(fast) and rough.cost == fast.cost
    for r, c in fast.path:
        assert not grid.blocked[r, c]


@pytest.mark.parametrize("smooth", [True, False])
def test_routes_from_a_field_are_optimal(
    grid: encroute.Grid, field: encroute.Field, smooth: bool
) -> None:
    f = field if smooth else grid.field_to(GOAL, smooth=False)
    for start in STARTS:
        route = f.route_from(start)
        exact = grid.plan(start, GOAL, algorithm="dijkstra", weights=True, smooth=smooth)
        assert rel(route.cost, exact.cost) <= 1e-9, (start, route.cost, exact.cost)
        assert route.algorithm == "dijkstra" and route.metrics["weights"]
        # The same endpoints; every cell of the path a step to an 8-neighbour.
        assert route.path[0] == exact.path[0] == grid.cell_of(*start)
        assert route.path[-1] == exact.path[-1] == grid.cell_of(*GOAL)
        steps = np.diff(np.array(route.path), axis=0)
        assert (np.abs(steps).max(axis=1) == 1).all()
        # smooth=True: fewer waypoints than cells, as plan makes them; False: every cell.
        assert route.waypoint_cells[0] == route.path[0] and route.waypoint_cells[-1] == route.path[-1]
        if smooth:
            assert len(route) < len(route.path)
        else:
            assert route.waypoint_cells == route.path
        assert route.metrics["nodes_traversed"] == len(route.path)
        # The field's own figure: single precision, rounded down.
        to_go = f.cost_to_go(start)
        assert to_go is not None and route.cost * (1 - 1e-6) <= to_go <= route.cost


def test_landmarks_keep_the_cost_and_expand_fewer_cells(
    grid: encroute.Grid, landmarked: encroute.Grid
) -> None:
    assert grid.landmarks is None and grid.landmark_bytes == 0
    marks = landmarked.landmarks
    assert marks is not None and len(marks) == 4
    for lat, lon in marks:
        assert not grid.blocked[grid.cell_of(lat, lon)]
    assert landmarked.landmark_bytes == 8 * 4 * len(grid)
    assert landmarked.shape == grid.shape and landmarked.vessel == grid.vessel
    for start, goal in PAIRS + [(GOAL, START)]:
        plain = grid.plan(start, goal, algorithm="fast")
        alt = landmarked.plan(start, goal, algorithm="fast")
        assert rel(alt.cost, plain.cost) <= 1e-9, (start, goal, alt.cost, plain.cost)
        assert alt.metrics["nodes_traversed"] <= plain.metrics["nodes_traversed"]
        # The paper's algorithms keep their own heuristics.
        a = landmarked.plan(start, goal)
        b = grid.plan(start, goal)
        assert a.waypoints == b.waypoints and a.metrics["nodes_traversed"] == b.metrics["nodes_traversed"]
    rows = {r["algorithm"]: r for r in landmarked.compare(START, GOAL)}
    assert rows["fast"]["cost"] == pytest.approx(grid.plan(START, GOAL, "fast").cost, rel=1e-9)
    assert list(rows) == encroute.ALGORITHMS
    # Landmarks for the unweighted costs serve the unweighted searches.
    flat = grid.with_landmarks(2, weights=False)
    for start, goal in PAIRS:
        plain = grid.plan(start, goal, "fast", weights=False)
        alt = flat.plan(start, goal, "fast", weights=False)
        assert rel(alt.cost, plain.cost) <= 1e-9
        assert alt.metrics["nodes_traversed"] <= plain.metrics["nodes_traversed"]


def test_landmarks_are_not_pickled(landmarked: encroute.Grid) -> None:
    copy = pickle.loads(pickle.dumps(landmarked))
    assert copy.landmarks is None and copy.landmark_bytes == 0
    np.testing.assert_array_equal(copy.blocked, landmarked.blocked)
    a, b = landmarked.plan(START, GOAL, "fast"), copy.plan(START, GOAL, "fast")
    assert rel(a.cost, b.cost) <= 1e-9


def isolated_water(grid: encroute.Grid) -> tuple[int, int]:
    """A navigable cell whose four sides are blocked: a water of its own (no diagonal move
    cuts a blocked corner)."""
    b = np.pad(grid.blocked, 1, constant_values=True)
    lone = ~b[1:-1, 1:-1] & b[:-2, 1:-1] & b[2:, 1:-1] & b[1:-1, :-2] & b[1:-1, 2:]
    cells = np.argwhere(lone)
    assert len(cells) > 0
    return int(cells[0][0]), int(cells[0][1])


def test_errors(grid: encroute.Grid, field: encroute.Field) -> None:
    with pytest.raises(encroute.EndpointError, match=r"^goal 38\.9300 N 76\.3000 W lies on land .*; the nearest navigable water is"):
        grid.field_to(LAND)
    with pytest.raises(encroute.EndpointError, match="goal .* lies outside the grid"):
        grid.field_to((0.0, 0.0))
    with pytest.raises(encroute.OptionError, match="snap"):
        grid.field_to(GOAL, snap=-1.0)
    with pytest.raises(encroute.EndpointError, match=r"^start 38\.9300 N 76\.3000 W lies on land"):
        field.route_from(LAND)
    with pytest.raises(encroute.EndpointError, match="outside the grid"):
        field.route_from((0.0, 0.0))
    with pytest.raises(encroute.EndpointError, match="outside the grid"):
        field.cost_to_go((0.0, 0.0))
    with pytest.raises(encroute.EndpointError, match="outside the grid"):
        field.cost_to_go((float("nan"), 0.0))
    assert field.cost_to_go(LAND) is None
    pond = grid.center_of(*isolated_water(grid))
    with pytest.raises(encroute.NoRouteError, match="separate waters") as e:
        field.route_from(pond)
    assert not isinstance(e.value, encroute.EndpointError)
    assert field.cost_to_go(pond) is None
    for k in (0, -1, 17):
        with pytest.raises(encroute.OptionError, match="between 1 and 16"):
            grid.with_landmarks(k)
    with pytest.raises(encroute.OptionError, match="algorithm"):
        grid.plan(START, GOAL, algorithm="fastest")


def test_a_snapping_field_moves_blocked_starts(grid: encroute.Grid) -> None:
    # A cell beside the bay's shore: blocked, with water a few cells away.
    r, c = grid.cell_of(*START)
    row = grid.blocked[r]
    shore = next(j for j in range(c, grid.width) if row[j])
    at = grid.center_of(r, shore)
    f = grid.field_to(GOAL, snap=2_000.0)
    route = f.route_from(at)
    (snap,) = route.snaps
    assert snap["which"] == "start" and snap["distance_m"] <= 2_000.0
    to_go = f.cost_to_go(at)
    assert to_go is not None and route.cost * (1 - 1e-6) <= to_go <= route.cost
    exact = grid.plan(at, GOAL, "dijkstra", weights=True, smooth=True, snap=2_000.0)
    assert rel(route.cost, exact.cost) <= 1e-9


def test_properties_and_repr(grid: encroute.Grid, field: encroute.Field, landmarked: encroute.Grid) -> None:
    lat, lon = field.goal
    assert grid.cell_of(lat, lon) == grid.cell_of(*GOAL)
    assert abs(lat - GOAL[0]) < 50 / 111_000
    free = int((~grid.blocked).sum())
    assert 0.5 * free < field.reached <= free
    assert field.memory_bytes == 5 * len(grid)
    assert 0.0 < field.elapsed_s < 60.0
    assert field.cost_to_go(GOAL) == 0.0
    text = repr(field)
    assert text.startswith("<encroute.Field to 38.41") and f"{field.reached} of {len(grid)} cells" in text
    assert "weights on, smoothing on" in text
    assert repr(landmarked).endswith(", 4 landmarks>") and "landmarks" not in repr(grid)
    assert isinstance(field, encroute.Field)


def test_threads_read_one_field(field: encroute.Field) -> None:
    one = [field.route_from(s) for s in STARTS * 2]
    with ThreadPoolExecutor(max_workers=3) as pool:
        many = list(pool.map(field.route_from, STARTS * 2))
    for a, b in zip(one, many):
        assert a.path == b.path and a.cost == b.cost


def reference_cost(grid: encroute.Grid, start: tuple[int, int], goal: tuple[int, int]) -> float:
    """Dijkstra in plain Python on the grid's arrays: a move costs its length (the cell size,
    or the diagonal) times the weight of the cell it enters, and a diagonal needs both cells
    beside it navigable."""
    h, w = grid.shape
    blocked = grid.blocked.ravel().tolist()
    weight = grid.weights.astype(np.float64).ravel().tolist()
    dx, dy = grid.cell_size_m
    dd = math.hypot(dx, dy)
    s, t = start[0] * w + start[1], goal[0] * w + goal[1]
    best = {s: 0.0}
    heap = [(0.0, s)]
    done = set()
    while heap:
        d, i = heapq.heappop(heap)
        if i in done:
            continue
        if i == t:
            return d
        done.add(i)
        r, c = divmod(i, w)
        free = {
            (dr, dc): 0 <= r + dr < h and 0 <= c + dc < w and not blocked[i + dr * w + dc]
            for dr in (-1, 0, 1)
            for dc in (-1, 0, 1)
            if (dr, dc) != (0, 0)
        }
        for (dr, dc), ok in free.items():
            if not ok or (dr and dc and not (free[(dr, 0)] and free[(0, dc)])):
                continue
            j = i + dr * w + dc
            step = dd if dr and dc else (dy if dr else dx)
            nd = d + step * weight[j]
            if nd < best.get(j, math.inf):
                best[j] = nd
                heapq.heappush(heap, (nd, j))
    return math.inf


def test_costs_match_a_plain_python_dijkstra(chart: encroute.Chart, vessel: encroute.Vessel) -> None:
    # A window of the bay, small enough for Python. The chart's grid also prices some areas
    # by rule factors that its arrays do not show, so the reference runs on a grid made from
    # the window's arrays: its mask and the paper's weights, nothing else.
    window = chart.grid(vessel, cell=50, bbox=(-76.45, 38.60, -76.35, 38.70))
    g = encroute.Grid.from_arrays(window.blocked, cell_size_m=50.0, origin=(38.7, -76.45),
                                  weights=window.weights)
    np.testing.assert_array_equal(g.weights, window.weights)
    ca, cb = window.cell_of(38.69, -76.40), window.cell_of(38.61, -76.43)
    assert ca is not None and cb is not None and not g.blocked[ca] and not g.blocked[cb]
    a, b = g.center_of(*ca), g.center_of(*cb)
    want = reference_cost(g, ca, cb)
    assert math.isfinite(want)
    assert rel(g.plan(a, b, "fast").cost, want) <= 1e-9
    assert rel(g.plan(a, b, "dijkstra", weights=True).cost, want) <= 1e-9
    assert rel(g.with_landmarks(3).plan(a, b, "fast").cost, want) <= 1e-9
    field = g.field_to(b)
    assert rel(field.route_from(a).cost, want) <= 1e-9
    to_go = field.cost_to_go(a)
    assert to_go is not None and want * (1 - 1e-6) <= to_go <= want
