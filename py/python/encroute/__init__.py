"""encroute: safe route planning for unmanned surface vehicles on S-57 nautical charts.

Open a chart, build the navigability grid of a vessel and plan a route::

    import encroute

    chart = encroute.Chart.open("US4MD81M/US4MD81M.000")
    grid = chart.grid(encroute.Vessel(draft=2.5, ukc=0.5, clearance=50), cell=50)
    route = grid.plan((38.98, -76.45), (38.80, -76.38))
    print(route.metrics["distance_nm"], route.waypoints)

Decoding, rasterising and planning run in Rust with the GIL released, so threads plan in
parallel; :meth:`Grid.plan_many` plans a table of pairs over all cores at once, and
``encroute.dask`` (the ``dask`` extra) over a Dask cluster. Every error is an
:class:`EncrouteError`.
"""

from ._encroute import (
    ALGORITHMS,
    PLAN_MANY_COLUMNS,
    Chart,
    ChartError,
    EncrouteError,
    EndpointError,
    ExportError,
    Feature,
    FeatureIter,
    Field,
    Geometry,
    Grid,
    GridError,
    InternalError,
    NoRouteError,
    OptionError,
    Portfolio,
    PortfolioRoute,
    Problem,
    Route,
    Vessel,
    __version__,
)

__all__ = [
    "ALGORITHMS",
    "PLAN_MANY_COLUMNS",
    "Chart",
    "ChartError",
    "EncrouteError",
    "EndpointError",
    "ExportError",
    "Feature",
    "FeatureIter",
    "Field",
    "Geometry",
    "Grid",
    "GridError",
    "InternalError",
    "NoRouteError",
    "OptionError",
    "Portfolio",
    "PortfolioRoute",
    "Problem",
    "Route",
    "Vessel",
    "__version__",
]
