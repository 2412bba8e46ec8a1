"""Many routes on a Dask cluster: a table of pairs planned partition by partition.

:func:`plan_pairs` takes a Dask (or pandas) DataFrame of pairs with the columns
``from_lat, from_lon, to_lat, to_lon`` and optionally ``id``, and returns a Dask DataFrame
with the columns of :data:`encroute.PLAN_MANY_COLUMNS`, one row per pair, with the index of
``pairs``. Each partition is planned by :meth:`encroute.Grid.plan_many` on the worker that
holds it (the GIL released, on all its cores or on ``threads``); a pair that cannot be planned
is a row with ``error``, ``kind`` and ``exit``, never a failed task.

The grid reaches the workers in one of two ways:

* an :class:`encroute.Grid`: pickled and sent to each worker once, not with every task
  (scattered to every worker of the active ``dask.distributed`` client, else one
  ``dask.delayed`` value in the graph). A pickled grid carries no chart, so its routes have the
  grid's metrics only, whatever the scheduler: no vector check against the chart,
  ``min_clearance_m`` is ``None`` (``grid_clearance_m`` is the grid's bound);
* chart paths: each worker process opens the charts and builds the grid once (cached for
  the life of the process, by paths, vessel and cell size), so the routes are checked
  against the charts as :meth:`encroute.Grid.plan` routes are. The charts must be readable at
  the same paths on every worker.

Each worker needs the same encroute wheel and Python version as the client, and dask and
distributed; it keeps one grid per worker process in memory. Install with
``pip install "encroute[dask]"`` (``pip install "./py[dask]"`` from the source tree)::

    import dask.dataframe as dd
    import encroute
    from encroute.dask import plan_pairs
    from dask.distributed import Client

    client = Client("scheduler:8786")            # or Client() for a local cluster
    pairs = dd.read_csv("pairs-*.csv")            # id,from_lat,from_lon,to_lat,to_lon
    vessel = encroute.Vessel(draft=2.5, ukc=0.5)
    routes = plan_pairs(pairs, ["/charts/US4MD81M.000"], vessel, cell=50)
    routes.to_parquet("routes/")
"""

from __future__ import annotations

import os
import pickle
import threading
from collections.abc import Sequence
from typing import Any, Optional, Union

try:
    import dask.dataframe as dd
    import pandas as pd  # type: ignore[import-untyped,unused-ignore]  # typed by pandas-stubs, if installed
    from dask.delayed import delayed
except ImportError as _missing:  # pragma: no cover - exercised without dask installed
    raise ImportError(
        f"encroute.dask needs dask[dataframe], distributed and pandas ({_missing}): "
        'pip install "encroute[dask]" (or pip install "./py[dask]" from the source tree)'
    ) from _missing

from . import PLAN_MANY_COLUMNS, Chart, Grid, OptionError, Vessel

__all__ = ["plan_pairs"]

_Path = Union[str, "os.PathLike[str]"]

_POSITIONS = ("from_lat", "from_lon", "to_lat", "to_lon")

# The dtypes of the columns made by planning (NaN or <NA> where a pair failed); ``id`` and
# the positions keep the dtypes of ``pairs``, and any other column (waypoints, error, kind, a
# metric this module does not know) is object.
_DTYPES = {
    "algorithm": "object",
    "cost": "float64",
    "distance_nm": "float64",
    "grid_clearance_m": "float64",
    "min_clearance_m": "float64",
    "nodes_traversed": "Int64",
    "potential_hazards": "Int64",
    "route_nodes": "Int64",
    "smoothed": "boolean",
    "time_ms": "float64",
    "total_turn_deg": "float64",
    "turns": "Int64",
    "weights": "boolean",
    "exit": "Int64",
}

# The grids this worker process has built from chart paths, by (paths, vessel, cell, cell_deg),
# kept for the life of the process (the lock also makes the threads of a worker wait for the
# one that builds a grid, rather than build it each).
_GRIDS: dict[tuple[tuple[str, ...], bytes, Optional[float], Optional[float]], Grid] = {}
_GRIDS_LOCK = threading.Lock()


def _cached_grid_count() -> int:
    """How many grids this process has built from chart paths (for tests and monitoring)."""
    with _GRIDS_LOCK:
        return len(_GRIDS)


def _grid_for(
    paths: tuple[str, ...],
    vessel: bytes,
    cell: Optional[float],
    cell_deg: Optional[float],
) -> Grid:
    """The grid of ``paths`` for the pickled ``vessel``, built once per process."""
    key = (paths, vessel, cell, cell_deg)
    with _GRIDS_LOCK:
        grid = _GRIDS.get(key)
        if grid is None:
            chart = Chart.open(list(paths))
            if cell_deg is not None:
                grid = chart.grid(pickle.loads(vessel), cell_deg=cell_deg)
            else:
                grid = chart.grid(pickle.loads(vessel), cell=cell)
            _GRIDS[key] = grid
        return grid


def _dtypes(pairs: dd.DataFrame) -> dict[str, Any]:
    """The dtype of each output column: ``id`` and the positions as ``pairs`` has them."""
    given = dict(pairs.dtypes.items())
    out: dict[str, Any] = {}
    for column in PLAN_MANY_COLUMNS:
        if column == "id":
            out[column] = given.get("id", pairs.index.dtype)
        elif column in _POSITIONS:
            out[column] = given[column]
        else:
            out[column] = _DTYPES.get(column, "object")
    return out


def _records(part: pd.DataFrame) -> list[dict[str, Any]]:
    """The rows of a partition for ``plan_many``: the index is the id where there is none."""
    columns = [c for c in ("id", *_POSITIONS) if c in part.columns]
    rows = part[columns]
    if "id" not in rows.columns:
        rows = rows.assign(id=rows.index)
    records: list[dict[str, Any]] = rows.to_dict("records")
    return records


def _plan_partition(
    part: pd.DataFrame,
    grid: Grid,
    options: dict[str, Any],
    dtypes: dict[str, Any],
) -> pd.DataFrame:
    """One partition's routes on ``grid``, with the partition's index."""
    records = grid.plan_many(_records(part), **options)
    # Objects first, so that None stays None in the object columns (pandas would make a column
    # of strings and None one of strings and NaN), then each column to its dtype.
    out = pd.DataFrame(records, columns=list(PLAN_MANY_COLUMNS), index=part.index, dtype=object)
    return out.astype(dtypes)


def _plan_partition_charts(
    part: pd.DataFrame,
    paths: tuple[str, ...],
    vessel: bytes,
    cell: Optional[float],
    cell_deg: Optional[float],
    options: dict[str, Any],
    dtypes: dict[str, Any],
) -> pd.DataFrame:
    """One partition's routes on the grid this worker builds (once) from ``paths``."""
    return _plan_partition(part, _grid_for(paths, vessel, cell, cell_deg), options, dtypes)


def _client() -> Any:
    """The active dask.distributed client, or None (no client, or no distributed)."""
    try:
        from distributed import get_client

        return get_client()
    except (ImportError, ValueError):
        return None


def _default_partitions(rows: int) -> int:
    """Partitions for a pandas table: two per worker thread of the active client (all cores
    of this machine without one), at most one per row."""
    client = _client()
    slots = (sum(client.nthreads().values()) if client is not None else 0) or os.cpu_count() or 1
    return max(1, min(rows, 2 * slots))


def _shipped(grid: Grid) -> Any:
    """``grid`` as one piece of data the tasks share, not a copy in each: scattered to every
    worker of the active client (``broadcast``, so the graph stays small), else one delayed
    value in the graph. What is shipped is the grid as pickle restores it (no chart), also to
    a scheduler in this process that would not pickle it, so the routes do not depend on
    the scheduler."""
    restored = pickle.loads(pickle.dumps(grid))
    client = _client()
    if client is not None:
        return client.scatter(restored, broadcast=True)
    return delayed(restored, pure=True)


def plan_pairs(
    pairs: Union[dd.DataFrame, pd.DataFrame],
    grid_or_charts: Union[Grid, _Path, Sequence[_Path]],
    vessel: Optional[Vessel] = None,
    *,
    cell: Optional[float] = 50.0,
    cell_deg: Optional[float] = None,
    algorithm: str = "improved-astar",
    smooth: Optional[bool] = None,
    weights: Optional[bool] = None,
    snap: Optional[float] = None,
    threads: Optional[int] = None,
    npartitions: Optional[int] = None,
) -> dd.DataFrame:
    """The routes of ``pairs`` planned on the workers: a Dask DataFrame (lazy; ``compute()``
    it, or write it with ``to_parquet``) with the columns of ``encroute.PLAN_MANY_COLUMNS``,
    one row per row of ``pairs``, with its index.

    ``pairs``: a Dask DataFrame, or a pandas DataFrame (split into ``npartitions``, by default
    two per worker thread of the active client), with the columns ``from_lat, from_lon,
    to_lat, to_lon`` and optionally ``id`` (without one, a row's id is its index).

    ``grid_or_charts``: an :class:`encroute.Grid`, pickled and sent to each worker once
    (scattered by the active client when there is one, at this call); a
    pickled grid carries no chart, so ``min_clearance_m`` is ``None`` and nothing is checked
    against the chart's vectors. Or the path of a chart, or a list of paths (cells opened
    together, as :meth:`encroute.Chart.open` does): each worker process builds the grid for
    ``vessel`` (required then) with ``cell`` metres or ``cell_deg`` degrees once and keeps it;
    the files must be readable at the same paths on every worker.

    ``algorithm``, ``smooth``, ``weights``, ``snap`` and ``threads`` are those of
    :meth:`encroute.Grid.plan_many` (``threads=None``: all cores of each worker process, so
    start workers with one thread each, or give ``threads=1`` to workers with one thread per
    core). The metric columns have numeric dtypes (NaN or ``<NA>`` for a failed pair);
    ``waypoints``, ``error`` and ``kind`` are objects.
    """
    if isinstance(pairs, pd.DataFrame):
        parts = npartitions if npartitions is not None else _default_partitions(len(pairs))
        pairs = dd.from_pandas(pairs, npartitions=parts)  # type: ignore[no-untyped-call,unused-ignore]
    elif not isinstance(pairs, dd.DataFrame):
        raise TypeError(f"pairs must be a dask or pandas DataFrame, not {type(pairs).__name__}")
    missing = [c for c in _POSITIONS if c not in pairs.columns]
    if missing:
        raise OptionError(
            f"pairs has no column {', '.join(missing)} "
            "(it needs from_lat, from_lon, to_lat, to_lon and optionally id)"
        )
    options = {"algorithm": algorithm, "smooth": smooth, "weights": weights, "snap": snap, "threads": threads}
    dtypes = _dtypes(pairs)
    meta = pd.DataFrame(
        {c: pd.Series(dtype=t) for c, t in dtypes.items()},
        index=pd.Index([], dtype=pairs.index.dtype, name=pairs.index.name),
    )
    if isinstance(grid_or_charts, Grid):
        if vessel is not None:
            raise OptionError("vessel is for chart paths: a Grid was built for its own vessel")
        grid = _shipped(grid_or_charts)
        shipped: dd.DataFrame = pairs.map_partitions(_plan_partition, grid, options, dtypes, meta=meta)
        return shipped
    if isinstance(grid_or_charts, (str, os.PathLike)):
        given: list[Any] = [grid_or_charts]
    elif isinstance(grid_or_charts, Sequence) and grid_or_charts:
        given = list(grid_or_charts)
    else:
        raise TypeError(
            "grid_or_charts must be an encroute.Grid, a chart path or a non-empty list of paths, "
            f"not {type(grid_or_charts).__name__}"
        )
    if not all(isinstance(p, (str, os.PathLike)) for p in given):
        raise TypeError("grid_or_charts must list chart paths (str or os.PathLike)")
    if vessel is None:
        raise OptionError("give the vessel to build the grid of the charts for")
    if not isinstance(vessel, Vessel):
        raise TypeError(f"vessel must be an encroute.Vessel, not {type(vessel).__name__}")
    paths = tuple(os.path.abspath(os.fspath(p)) for p in given)
    built: dd.DataFrame = pairs.map_partitions(
        _plan_partition_charts,
        paths,
        pickle.dumps(vessel),
        None if cell_deg is not None else cell,
        cell_deg,
        options,
        dtypes,
        meta=meta,
    )
    return built
