"""Grid.plan_many: each record is what Grid.plan says for its pair, whatever the threads."""

from __future__ import annotations

import math
import pickle
import random
from typing import Any

import pytest

import encroute

# The exit code of `plan` for each exception class (src/fault.rs).
EXIT = {
    "OptionError": 2,
    "ChartError": 3,
    "GridError": 4,
    "EndpointError": 5,
    "NoRouteError": 5,
    "ExportError": 6,
    "InternalError": 1,
}
GIVEN = ("id", "from_lat", "from_lon", "to_lat", "to_lon")
METRICS = [c for c in encroute.PLAN_MANY_COLUMNS if c not in (*GIVEN, "waypoints", "error", "kind", "exit")]


def ends(row: dict[str, Any]) -> tuple[tuple[float, float], tuple[float, float]]:
    return (row["from_lat"], row["from_lon"]), (row["to_lat"], row["to_lon"])


def random_rows(chart: encroute.Chart, grid: encroute.Grid, n: int, seed: int) -> list[dict[str, Any]]:
    """``n`` seeded pairs whose endpoints are, three times in four, the centre of a navigable
    cell of ``grid``, else anywhere in the chart's box widened by a tenth each way: routes,
    endpoints on land and endpoints beyond the grid."""
    w, s, e, north = chart.info["cells"][0]["bbox"]
    dx, dy = (e - w) / 10, (north - s) / 10
    free = (~grid.blocked).nonzero()
    rng = random.Random(seed)

    def position() -> tuple[float, float]:
        if rng.random() < 0.75:
            k = rng.randrange(len(free[0]))
            return grid.center_of(int(free[0][k]), int(free[1][k]))
        return rng.uniform(s - dy, north + dy), rng.uniform(w - dx, e + dx)

    rows = []
    for i in range(n):
        (a, b), (c, d) = position(), position()
        rows.append({"id": f"p{i}", "from_lat": a, "from_lon": b, "to_lat": c, "to_lon": d})
    return rows


@pytest.fixture(scope="module")
def rows(chart: encroute.Chart, grid: encroute.Grid) -> list[dict[str, Any]]:
    rows = random_rows(chart, grid, 56, seed=17)
    # Rows that cannot be read: a key missing, a latitude beyond 90°, not a number, NaN.
    rows.append({"id": "no-to-lon", "from_lat": 38.99, "from_lon": -76.37, "to_lat": 38.41})
    rows.append({"id": "lat-95", "from_lat": 95.0, "from_lon": -76.37, "to_lat": 38.41, "to_lon": -76.35})
    rows.append({"id": "text", "from_lat": "north", "from_lon": -76.37, "to_lat": 38.41, "to_lon": -76.35})
    rows.append({"id": "nan", "from_lat": 38.99, "from_lon": math.nan, "to_lat": 38.41, "to_lon": -76.35})
    return rows


@pytest.fixture(scope="module")
def records(grid: encroute.Grid, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return grid.plan_many(rows)


def expected(grid: encroute.Grid, row: dict[str, Any]) -> dict[str, Any]:
    """What Grid.plan says for a row's pair: its metrics and waypoints, or its exception."""
    try:
        route = grid.plan(*ends(row))
        metrics = route.metrics
    except encroute.EncrouteError as exc:
        return {"error": str(exc), "kind": type(exc).__name__, "exit": EXIT[type(exc).__name__]}
    return {**metrics, "waypoints": route.waypoints, "error": None, "kind": None, "exit": None}


def without_time(record: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in record.items() if k != "time_ms"}


def test_every_record_is_what_plan_says(
    grid: encroute.Grid,
    rows: list[dict[str, Any]],
    records: list[dict[str, Any]],
) -> None:
    assert len(records) == len(rows)
    kinds = set()
    for row, record in zip(rows[:56], records[:56]):
        assert list(record) == list(encroute.PLAN_MANY_COLUMNS)
        assert [record[k] for k in GIVEN] == list(row.values())
        want = expected(grid, row)
        if want["error"] is None:
            assert record["waypoints"] == want["waypoints"]
            assert without_time(record) == without_time({**record, **want}), row["id"]
            assert record["time_ms"] >= 0
            # Planned on the chart: the vector check ran.
            assert record["min_clearance_m"] is None or record["min_clearance_m"] >= 0
        else:
            assert {k: record[k] for k in ("error", "kind", "exit")} == want, row["id"]
            assert all(record[k] is None for k in METRICS + ["waypoints"])
        kinds.add(record["kind"])
    # The sample has routes, endpoints on land and endpoints beyond the grid.
    assert None in kinds and "EndpointError" in kinds
    messages = " ".join(r["error"] or "" for r in records[:56])
    assert "outside the grid" in messages
    assert sum(r["error"] is None for r in records) >= 20


def test_rows_that_cannot_be_read_are_option_errors(records: list[dict[str, Any]]) -> None:
    bad = {r["id"]: r for r in records[56:]}
    assert {r["kind"] for r in bad.values()} == {"OptionError"}
    assert {r["exit"] for r in bad.values()} == {2}
    assert bad["no-to-lon"]["error"] == "to_lon is missing"
    assert bad["no-to-lon"]["to_lon"] is None
    assert bad["lat-95"]["error"] == "from_lat 95 is not a latitude: give decimal degrees from -90 to 90"
    assert bad["text"]["error"] == "from_lat must be a number, not 'north'"
    assert bad["text"]["from_lat"] == "north"
    assert bad["nan"]["error"] == "from_lon NaN is not a longitude: give decimal degrees from -180 to 180"
    for r in bad.values():
        assert all(r[k] is None for k in METRICS + ["waypoints"])


@pytest.mark.parametrize("threads", [1, 2])
def test_threads_give_the_same_records(
    grid: encroute.Grid,
    rows: list[dict[str, Any]],
    records: list[dict[str, Any]],
    threads: int,
) -> None:
    again = grid.plan_many(rows, threads=threads)
    assert [without_time(r) for r in again] == [without_time(r) for r in records]


def test_sequences_and_default_ids(
    grid: encroute.Grid,
    records: list[dict[str, Any]],
    rows: list[dict[str, Any]],
) -> None:
    plain = [{k: v for k, v in r.items() if k != "id"} for r in rows[:8]]
    by_map = grid.plan_many(iter(plain))
    assert [r["id"] for r in by_map] == list(range(8))
    as_tuples = grid.plan_many([tuple(r[k] for k in GIVEN) for r in rows[:8]])
    assert [r["id"] for r in as_tuples] == [r["id"] for r in rows[:8]]
    for a, b, c in zip(by_map, as_tuples, records[:8]):
        assert [without_time({**r, "id": None}) for r in (a, b)] == [without_time({**c, "id": None})] * 2
    class Broken(dict[str, float]):
        def __contains__(self, key: object) -> bool:
            raise RuntimeError("no keys today")

    odd = grid.plan_many([(1, 2, 3), "38.99,-76.37", 7, Broken()])
    assert [r["kind"] for r in odd] == ["OptionError"] * 4
    assert [r["id"] for r in odd] == [0, 1, 2, 3]
    assert odd[0]["error"].startswith("a sequence row must have 5 items")
    assert odd[2]["error"].endswith("not int")
    assert odd[3]["error"] == "the row cannot be read: RuntimeError: no keys today"


def test_a_dataframe_is_read_as_its_records(
    grid: encroute.Grid,
    rows: list[dict[str, Any]],
    records: list[dict[str, Any]],
) -> None:
    pd = pytest.importorskip("pandas")
    df = pd.DataFrame(rows[:12])
    from_df = grid.plan_many(df)
    assert [without_time(r) for r in from_df] == [without_time(r) for r in records[:12]]
    # Its rows one by one (pandas Series, keyed by column) are read as mappings.
    from_series = grid.plan_many(row for _, row in df.iterrows())
    assert [without_time(r) for r in from_series] == [without_time(r) for r in records[:12]]
    table = pd.DataFrame(records)
    assert list(table.columns) == list(encroute.PLAN_MANY_COLUMNS)
    assert len(table) == len(rows)


def test_every_record_has_every_column_even_when_all_fail(grid: encroute.Grid) -> None:
    out = grid.plan_many([{"from_lat": 0.0, "from_lon": 0.0, "to_lat": 1.0, "to_lon": 1.0}])
    assert list(out[0]) == list(encroute.PLAN_MANY_COLUMNS)
    assert out[0]["kind"] == "EndpointError" and out[0]["exit"] == 5
    assert grid.plan_many([]) == []


def test_a_pickled_grid_plans_the_same_routes(
    grid: encroute.Grid,
    rows: list[dict[str, Any]],
    records: list[dict[str, Any]],
) -> None:
    restored = pickle.loads(pickle.dumps(grid))
    again = restored.plan_many(rows)
    assert [r["waypoints"] for r in again] == [r["waypoints"] for r in records]
    assert [r["error"] for r in again] == [r["error"] for r in records]
    # Without the chart there is no vector check: the clearance is the grid's alone.
    assert all(r["min_clearance_m"] is None for r in again)
    planned = [r for r in again if r["error"] is None]
    route = restored.plan(*ends(planned[0]))
    assert without_time(planned[0]) == without_time({**planned[0], **route.metrics})


def test_options_are_those_of_plan(
    grid: encroute.Grid,
    rows: list[dict[str, Any]],
    records: list[dict[str, Any]],
) -> None:
    ok = [r for r, rec in zip(rows, records) if rec["error"] is None][:3]
    out = grid.plan_many(ok, "astar", smooth=False)
    for row, rec in zip(ok, out):
        route = grid.plan(*ends(row), "astar", smooth=False)
        assert rec["algorithm"] == "astar" and rec["smoothed"] is False
        assert rec["waypoints"] == route.waypoints
    bad_snap = grid.plan_many(ok[:1], snap=-1.0)
    with pytest.raises(encroute.OptionError) as e:
        grid.plan(*ends(ok[0]), snap=-1.0)
    assert (bad_snap[0]["kind"], bad_snap[0]["error"]) == ("OptionError", str(e.value))


def test_bad_arguments_raise(grid: encroute.Grid) -> None:
    with pytest.raises(encroute.OptionError, match="threads must be at least 1"):
        grid.plan_many([], threads=0)
    with pytest.raises(encroute.OptionError):
        grid.plan_many([], threads=-2)
    with pytest.raises(TypeError, match="pairs must be an iterable"):
        grid.plan_many(42)
    with pytest.raises(encroute.OptionError):
        grid.plan_many([], algorithm="bogus")
