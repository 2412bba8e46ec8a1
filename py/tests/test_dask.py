"""encroute.dask on a local cluster of two worker processes: the same routes as plan_many."""

from __future__ import annotations

import math
import pickle
from collections.abc import Iterator
from typing import Any

import pytest

pytest.importorskip("dask.distributed")

import dask.dataframe as dd  # noqa: E402
import pandas as pd  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import encroute  # noqa: E402
import encroute.dask  # noqa: E402
from conftest import MD  # noqa: E402
from test_plan_many import random_rows  # noqa: E402


@pytest.fixture(scope="module")
def client() -> Iterator[Client]:
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as c:
            yield c


@pytest.fixture(scope="module")
def pairs(chart: encroute.Chart, grid: encroute.Grid) -> pd.DataFrame:
    df = pd.DataFrame(random_rows(chart, grid, 40, seed=29))
    # An index of its own (not 0..n), to see that it is kept.
    df.index = pd.Index([1000 + 3 * i for i in range(len(df))], name="pair")
    return df


def missing(v: Any) -> bool:
    return v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v))


def same(a: Any, b: Any) -> bool:
    if missing(a) or missing(b):
        return missing(a) and missing(b)
    return bool(a == b)


def assert_same_records(got: pd.DataFrame, want: list[dict[str, Any]]) -> None:
    assert list(got.columns) == list(encroute.PLAN_MANY_COLUMNS)
    assert len(got) == len(want)
    for (_, row), rec in zip(got.iterrows(), want):
        for column in encroute.PLAN_MANY_COLUMNS:
            if column == "time_ms":
                continue
            assert same(row[column], rec[column]), (rec["id"], column, row[column], rec[column])


def test_without_a_client_the_grid_is_one_delayed_value(grid: encroute.Grid, pairs: pd.DataFrame) -> None:
    if encroute.dask._client() is not None:
        pytest.skip("a dask.distributed client is active: the grid would be scattered")
    ddf = dd.from_pandas(pairs.iloc[:8], npartitions=4)
    routes = encroute.dask.plan_pairs(ddf, grid, threads=1)
    # The grid is in the graph once, not in each of the four partitions' tasks.
    graph = dict(routes.__dask_graph__())
    assert len(pickle.dumps(graph)) < 1.5 * len(pickle.dumps(grid))
    got = routes.compute(scheduler="sync")
    want = pickle.loads(pickle.dumps(grid)).plan_many(pairs.iloc[:8].to_dict("records"))
    assert_same_records(got, want)


def test_a_shipped_grid_plans_what_its_unpickled_copy_plans(
    client: Client,
    grid: encroute.Grid,
    pairs: pd.DataFrame,
) -> None:
    ddf = dd.from_pandas(pairs, npartitions=4)
    assert ddf.npartitions == 4
    routes = encroute.dask.plan_pairs(ddf, grid, threads=1)
    got = routes.compute()
    # The workers plan on a pickled grid: no chart, so the metrics of a grid restored by pickle.
    restored = pickle.loads(pickle.dumps(grid))
    want = restored.plan_many(pairs.to_dict("records"))
    assert_same_records(got, want)
    assert list(got.index) == list(pairs.index) and got.index.name == "pair"
    assert got["min_clearance_m"].isna().all()
    planned = got[got["error"].isna()]
    assert len(planned) >= 5 and (planned["distance_nm"] > 0).all()
    assert set(got["kind"].dropna()) <= {"EndpointError", "NoRouteError"}
    # The dtypes the meta promised, and None (not NaN) where an object column has no value,
    # in every partition alike.
    assert routes.dtypes.to_dict() == got.dtypes.to_dict()
    assert all(v is None for v in got.loc[got["kind"].isna(), "error"])
    assert all(v is None for v in got.loc[got["kind"].notna(), "waypoints"])


def test_chart_paths_build_one_grid_per_worker(
    client: Client,
    chart: encroute.Chart,
    vessel: encroute.Vessel,
    grid: encroute.Grid,
    pairs: pd.DataFrame,
) -> None:
    ddf = dd.from_pandas(pairs.drop(columns="id"), npartitions=4)
    routes = encroute.dask.plan_pairs(ddf, [MD], vessel, cell=50, threads=1)
    got = routes.compute()
    rows = pairs.drop(columns="id").assign(id=pairs.index).to_dict("records")
    want = grid.plan_many(rows)
    # Without an id column, a row's id is its index.
    assert list(got["id"]) == list(pairs.index)
    assert_same_records(got, want)
    # Built from the chart: the routes were checked against its vectors.
    planned = got[got["error"].isna()]
    assert planned["min_clearance_m"].notna().any()
    counts = client.run(encroute.dask._cached_grid_count)
    assert len(counts) == 2
    assert sorted(counts.values()) == [1, 1], counts
    # A second run reuses the grids.
    routes.compute()
    assert sorted(client.run(encroute.dask._cached_grid_count).values()) == [1, 1]


def test_a_pandas_table_is_split_and_its_index_kept(
    client: Client,
    grid: encroute.Grid,
    pairs: pd.DataFrame,
) -> None:
    routes = encroute.dask.plan_pairs(pairs.iloc[:10], grid, threads=1)
    # Two partitions per worker thread of the client, at most one per row.
    assert routes.npartitions == 4
    got = routes.compute()
    assert list(got.index) == list(pairs.index[:10])
    assert list(got["id"]) == list(pairs["id"][:10])


def test_bad_arguments(grid: encroute.Grid, vessel: encroute.Vessel, pairs: pd.DataFrame) -> None:
    with pytest.raises(encroute.OptionError, match="vessel"):
        encroute.dask.plan_pairs(pairs, [MD])
    with pytest.raises(encroute.OptionError, match="to_lon"):
        encroute.dask.plan_pairs(pairs.drop(columns="to_lon"), grid)
    with pytest.raises(TypeError):
        encroute.dask.plan_pairs(pairs.to_dict("records"), grid)
    with pytest.raises(TypeError):
        encroute.dask.plan_pairs(pairs, 42, vessel)
    with pytest.raises(encroute.OptionError):
        encroute.dask.plan_pairs(pairs, grid, vessel)
