"""Type stubs of the encroute extension module (Rust, pyo3)."""

import os
from collections.abc import Iterable, Iterator, Sequence
from typing import Any, Final, Literal, Optional, Union, final

import numpy as np
import numpy.typing as npt

_Path = Union[str, "os.PathLike[str]"]
_LatLon = tuple[float, float]
_Bbox = tuple[float, float, float, float]
# A keep-out or keep-in zone: a shapely (multi)polygon, anything with __geo_interface__, or a
# GeoJSON dict (Feature with properties name and clearance, or a Polygon/MultiPolygon).
_Zone = Any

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

ALGORITHMS: Final[list[str]]
PLAN_MANY_COLUMNS: Final[tuple[str, ...]]
__version__: Final[str]

class EncrouteError(Exception):
    """Base class of every error encroute raises."""

class ChartError(EncrouteError):
    """A chart could not be read."""

class GridError(EncrouteError):
    """A grid could not be built or made from arrays."""

class NoRouteError(EncrouteError):
    """No route joins the endpoints.

    When the grid knows its vessel (``Chart.grid``, a pickled grid), the message and these
    attributes say why: the way nearest to open, where and by what it is blocked, and the
    vessel values that open it, checked by planning on a grid built for them (``Chart.grid``
    only). Otherwise (a grid from arrays, an endpoint error) they are None.
    """

    blocked: Optional[list[dict[str, Any]]]
    """One dict per blocked stretch of the way: ``at`` (the deciding cell), ``from``, ``to``
    as ``(lat, lon)``, ``cells``, ``cause`` (in words), ``feature`` (``{"class", "rcid",
    "cell"}`` or None) and ``opens`` (what opens it, in words)."""
    way: Optional[list[_LatLon]]
    """The way nearest to open, where it turns, from start to goal."""
    draft: Optional[float]
    """The largest draft that passes, metres (None: the draft is not what blocks)."""
    clearance: Optional[float]
    """The largest hazard clearance that passes, metres."""
    air_draft: Optional[float]
    """The largest air draft that passes, metres."""
    allow_areas: Optional[list[str]]
    """The areas to allow (``Vessel(allow_areas=...)``): class acronyms or ``RESTRN=N``."""
    leave_out: Optional[list[str]]
    """The keep-out zones to leave out, by name."""
    opening: Optional[dict[str, Any]]
    """Every change at once: ``draft``, ``clearance``, ``air_draft``, ``no_air_draft``,
    ``allow``, ``leave_out``, ``leave_keep_in``, ``unknown_depths``, ``changes`` (in words)."""
    planned: Optional[bool]
    """Whether a route planned on a grid built with the opening (None: not checked)."""
    distance_nm: Optional[float]
    """That route's length, nautical miles."""

class EndpointError(NoRouteError):
    """An endpoint lies outside the grid or the charts' coverage, or on a non-navigable cell."""

class OptionError(EncrouteError, ValueError):
    """An argument has a value that cannot be used."""

class ExportError(EncrouteError, OSError):
    """A route could not be exported or its file written."""

class InternalError(EncrouteError):
    """A bug in encroute: Rust code panicked."""

@final
class Chart:
    """A decoded chart: one or more S-57 cells with their updates applied."""

    @staticmethod
    def open(paths: Union[_Path, Sequence[_Path]], *, apply_updates: bool = True) -> Chart: ...
    @property
    def info(self) -> dict[str, Any]: ...
    @property
    def cells(self) -> list[str]: ...
    @property
    def problems(self) -> list[Problem]: ...
    def features(self, class_: Union[str, int, None] = None) -> FeatureIter: ...
    def to_geojson(self, class_: Union[str, int, None] = None) -> str: ...
    def grid(
        self,
        vessel: Vessel,
        cell: Optional[float] = None,
        *,
        cell_deg: Optional[float] = None,
        bbox: Optional[_Bbox] = None,
        memory_limit: Optional[int] = None,
        avoid: Optional[Sequence[_Zone]] = None,
        within: Optional[Sequence[_Zone]] = None,
    ) -> Grid: ...
    def check(
        self,
        route: Union[_Path, Sequence[tuple[float, float]]],
        vessel: Vessel,
        *,
        corridor: Optional[float] = None,
        overlap: str = "best-scale",
        route_name: Optional[str] = None,
        reconcile: float = 100.0,
        avoid: Optional[Sequence[_Zone]] = None,
        within: Optional[Sequence[_Zone]] = None,
    ) -> dict[str, Any]: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> FeatureIter: ...

@final
class FeatureIter:
    """An iterator over a chart's features."""

    def __iter__(self) -> FeatureIter: ...
    def __next__(self) -> Feature: ...

@final
class Feature:
    """One chart feature: identity, class, attributes and geometry."""

    @property
    def rcid(self) -> int: ...
    @property
    def class_(self) -> str: ...
    @property
    def objl(self) -> int: ...
    @property
    def prim(self) -> str: ...
    @property
    def lnam(self) -> str: ...
    @property
    def rver(self) -> int: ...
    @property
    def cell(self) -> str: ...
    @property
    def attributes(self) -> dict[str, Union[int, float, str, list[int], None]]: ...
    @property
    def related(self) -> list[str]: ...
    @property
    def geometry(self) -> Optional[Geometry]: ...
    @property
    def __geo_interface__(self) -> dict[str, Any]: ...

@final
class Geometry:
    """The geometry of one feature: GeoJSON through __geo_interface__, or WKB."""

    @property
    def type(self) -> Optional[str]: ...
    @property
    def coordinates(self) -> Any: ...
    @property
    def __geo_interface__(self) -> dict[str, Any]: ...
    @property
    def wkb(self) -> bytes: ...
    @property
    def bounds(self) -> Optional[_Bbox]: ...
    @property
    def rings(self) -> list[list[tuple[tuple[float, float], ...]]]: ...

@final
class Problem:
    """A problem met while decoding: where, and what was wrong."""

    @property
    def severity(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def record(self) -> str: ...
    @property
    def field(self) -> str: ...
    @property
    def message(self) -> str: ...

@final
class Vessel:
    """A vessel: draft, clearances and the rules it sails by. Lengths in metres."""

    def __new__(
        cls,
        draft: float,
        ukc: float = 0.0,
        clearance: float = 0.0,
        air_draft: Optional[float] = None,
        *,
        unknown_depth_dangerous: bool = True,
        avoid_areas: Optional[Sequence[str]] = None,
        allow_areas: Optional[Sequence[str]] = None,
        prefer_areas: Optional[Sequence[str]] = None,
        zoc_margin: bool = False,
        comfort: float = 0.0,
        turn_radius: float = 0.0,
    ) -> Vessel: ...
    @property
    def draft(self) -> float: ...
    @property
    def ukc(self) -> float: ...
    @property
    def clearance(self) -> float: ...
    @property
    def air_draft(self) -> Optional[float]: ...
    @property
    def unknown_depth_dangerous(self) -> bool: ...
    @property
    def avoid_areas(self) -> list[str]: ...
    @property
    def allow_areas(self) -> list[str]: ...
    @property
    def prefer_areas(self) -> list[str]: ...
    @property
    def zoc_margin(self) -> bool: ...
    @property
    def comfort(self) -> float: ...
    @property
    def turn_radius(self) -> float: ...
    @property
    def safety_depth(self) -> float: ...
    def __getnewargs_ex__(
        self,
    ) -> tuple[tuple[float, float, float, Optional[float]], dict[str, Any]]: ...

@final
class Grid:
    """A navigability grid for one vessel: NumPy arrays, the geo-transform and planning."""

    @staticmethod
    def from_arrays(
        blocked: npt.ArrayLike,
        cell_size_m: Optional[float] = None,
        *,
        cell_deg: Optional[float] = None,
        origin: _LatLon = ...,
        weights: Optional[npt.ArrayLike] = None,
    ) -> Grid:
        """A grid from a boolean mask (True = blocked), row 0 along the north edge.

        Without ``weights`` the cells get the paper's safety weights computed from the mask;
        ``weights`` (floats, the mask's shape) gives them their own instead. Every free cell
        needs a finite weight of at least 1, else ``GridError`` names its row and column.
        """
    @property
    def shape(self) -> tuple[int, int]: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def blocked(self) -> npt.NDArray[np.bool_]: ...
    @property
    def weights(self) -> npt.NDArray[np.float32]:
        """The weights the planners use (``inf`` = blocked): the paper's, or those given."""
    @property
    def neighbour_counts(self) -> npt.NDArray[np.uint8]: ...
    @property
    def blocked_count(self) -> int: ...
    @property
    def geo_transform(self) -> tuple[float, float, float, float, float, float]: ...
    @property
    def crs(self) -> str: ...
    @property
    def cell_size_m(self) -> tuple[float, float]: ...
    @property
    def frame(self) -> dict[str, Any]: ...
    @property
    def vessel(self) -> Optional[Vessel]: ...
    def cell_of(self, lat: float, lon: float) -> Optional[tuple[int, int]]: ...
    def center_of(self, row: int, col: int) -> _LatLon: ...
    def write_ros2_bag(
        self,
        dir: _Path,
        *,
        frame_id: str = "map",
        origin: Optional[tuple[float, float]] = None,
        stamp: Union[float, str, None] = None,
        tf_parent: Optional[str] = None,
    ) -> dict[str, Any]: ...
    def reason(self, row: int, col: int) -> Optional[str]: ...
    def plan(
        self,
        start: _LatLon,
        goal: _LatLon,
        algorithm: str = "improved-astar",
        *,
        smooth: Optional[bool] = None,
        weights: Optional[bool] = None,
        snap: Optional[float] = None,
    ) -> Route: ...
    def plan_many(
        self,
        pairs: Iterable[Any],
        algorithm: str = "improved-astar",
        *,
        smooth: Optional[bool] = None,
        weights: Optional[bool] = None,
        snap: Optional[float] = None,
        threads: Optional[int] = None,
    ) -> list[dict[str, Any]]:
        """A route for each row of ``pairs`` (mappings with ``from_lat, from_lon, to_lat,
        to_lon`` and optionally ``id``, ``(id, from_lat, from_lon, to_lat, to_lon)`` sequences,
        or a DataFrame), planned with the GIL released on all cores or ``threads``: one record
        per row with the keys of ``PLAN_MANY_COLUMNS``, ready for ``pandas.DataFrame``; a pair
        that cannot be planned is a record with ``error``, ``kind`` and ``exit``."""
    def compare(
        self,
        start: _LatLon,
        goal: _LatLon,
        algorithms: Optional[Sequence[str]] = None,
        *,
        snap: Optional[float] = None,
    ) -> list[dict[str, Any]]: ...
    def field_to(
        self,
        goal: _LatLon,
        *,
        weights: Optional[bool] = None,
        smooth: Optional[bool] = None,
        snap: Optional[float] = None,
    ) -> Field:
        """The optimal cost to ``goal`` from every cell that can reach it, computed once;
        ``Field.route_from`` reads the optimal route from any start off it."""
    def with_landmarks(self, k: int, weights: bool = True) -> Grid:
        """This grid (shared) with ``k`` landmarks (1 to 16) that speed up ``"fast"``
        searches with the same ``weights``. Landmarks are not pickled."""
    @property
    def landmarks(self) -> Optional[list[_LatLon]]: ...
    @property
    def landmark_bytes(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[Any]]: ...
    @staticmethod
    def _restore(state: Any, rules: Any = None) -> Grid: ...
    def __len__(self) -> int: ...

@final
class Field:
    """The optimal cost to one goal from every cell that can reach it (``Grid.field_to``)."""

    def route_from(self, start: _LatLon) -> Route: ...
    def cost_to_go(self, position: _LatLon) -> Optional[float]:
        """The optimal cost to the goal (single precision, rounded down); ``None`` when the
        goal cannot be reached from ``position``; ``EndpointError`` outside the grid."""
    @property
    def goal(self) -> _LatLon: ...
    @property
    def reached(self) -> int: ...
    @property
    def memory_bytes(self) -> int: ...
    @property
    def elapsed_s(self) -> float: ...

@final
class Route:
    """A planned route: waypoints, metrics and exports."""

    @property
    def waypoints(self) -> list[_LatLon]: ...
    @property
    def metrics(self) -> dict[str, Any]: ...
    @property
    def algorithm(self) -> str: ...
    @property
    def cost(self) -> float: ...
    @property
    def path(self) -> list[tuple[int, int]]: ...
    @property
    def waypoint_cells(self) -> list[tuple[int, int]]: ...
    @property
    def snaps(self) -> list[dict[str, Any]]: ...
    @property
    def turn_radii(self) -> Optional[list[float]]: ...
    @property
    def __geo_interface__(self) -> dict[str, Any]: ...
    def to_geojson(self, name: str = "encroute route") -> str: ...
    def to_gpx(self, name: str = "encroute route") -> str: ...
    def to_rtz(
        self,
        name: str = "encroute route",
        *,
        xtd_m: Optional[float] = None,
        turn_radius_m: Optional[float] = None,
        vessel_name: Optional[str] = None,
    ) -> str: ...
    def write_mcap(self, path: _Path, name: str = "encroute route") -> None: ...
    def write_ros2_bag(
        self,
        dir: _Path,
        *,
        frame_id: str = "map",
        origin: Optional[tuple[float, float]] = None,
        stamp: Union[float, str, None] = None,
        tf_parent: Optional[str] = None,
    ) -> dict[str, Any]: ...
    def to_png(self, path: _Path, name: str = "encroute route", *, size: int = 1400) -> None: ...
    @staticmethod
    def waypoint_name(index: int) -> str: ...
    def __len__(self) -> int: ...

@final
class Portfolio:
    """An ENC portfolio: every cell under the paths given, indexed once (cached on disk),
    decoded only when a route needs it and kept for the next."""

    @staticmethod
    def open(
        paths: Union[_Path, Sequence[_Path]], *, cache_dir: Union[_Path, Literal[False], None] = None
    ) -> Portfolio: ...
    @property
    def paths(self) -> list[str]: ...
    @property
    def cells(self) -> list[dict[str, Any]]: ...
    @property
    def cancelled(self) -> list[dict[str, Any]]: ...
    @property
    def problems(self) -> list[str]: ...
    @property
    def extent(self) -> Optional[_Bbox]: ...
    @property
    def stats(self) -> dict[str, Any]: ...
    @property
    def decoded(self) -> int: ...
    def governing(self, position: _LatLon) -> Optional[str]: ...
    def plan(
        self,
        start: _LatLon,
        goal: _LatLon,
        vessel: Vessel,
        algorithm: str = "improved-astar",
        *,
        weights: Optional[bool] = None,
        smooth: bool = True,
        snap: Optional[float] = None,
        cell: Optional[float] = None,
        avoid: Optional[Sequence[_Zone]] = None,
        within: Optional[Sequence[_Zone]] = None,
    ) -> PortfolioRoute: ...
    def __len__(self) -> int: ...

@final
class PortfolioRoute:
    """A route across a portfolio: waypoints, metrics, its windows and the exports of
    `plan route`."""

    @property
    def waypoints(self) -> list[_LatLon]: ...
    @property
    def metrics(self) -> dict[str, Any]: ...
    @property
    def algorithm(self) -> str: ...
    @property
    def cost(self) -> float: ...
    @property
    def windows(self) -> list[dict[str, Any]]: ...
    @property
    def coarse(self) -> Optional[dict[str, Any]]: ...
    @property
    def cells_used(self) -> int: ...
    @property
    def time_ms(self) -> float: ...
    @property
    def snaps(self) -> list[dict[str, Any]]: ...
    @property
    def turn_radii(self) -> Optional[list[float]]: ...
    @property
    def blocked_window(self) -> Optional[int]: ...
    @property
    def __geo_interface__(self) -> dict[str, Any]: ...
    def to_geojson(self, name: str = "encroute route") -> str: ...
    def to_gpx(self, name: str = "encroute route") -> str: ...
    def to_rtz(
        self,
        name: str = "encroute route",
        *,
        xtd_m: Optional[float] = None,
        turn_radius_m: Optional[float] = None,
        vessel_name: Optional[str] = None,
    ) -> str: ...
    def write_mcap(self, path: _Path, name: str = "encroute route") -> None: ...
    def to_png(self, path: _Path, name: str = "encroute route", *, size: int = 1400) -> None: ...
    def __len__(self) -> int: ...
