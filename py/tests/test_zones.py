"""Keep-out and keep-in zones: shapely polygons and GeoJSON dicts on Chart.grid, checked with
shapely on the route's own geometry."""

from __future__ import annotations

import pickle

import pytest
import shapely.affinity
import shapely.geometry
from shapely.geometry import LineString, box

import encroute
from conftest import GOAL, START

# Across the main channel at 38.70 N: the route runs near 76.405 W, the channel is navigable
# from 76.514 W to 76.359 W (west, south, east, north).
ACROSS = box(-76.45, 38.68, -76.37, 38.72)


def line(route: encroute.Route) -> LineString:
    return LineString([(lon, lat) for lat, lon in route.waypoints])


def metric(g: shapely.geometry.base.BaseGeometry) -> shapely.geometry.base.BaseGeometry:
    """A local plane at 38.7 N in metres (within 0.5 % over the box's surroundings)."""
    return shapely.affinity.scale(g, xfact=111_320 * 0.7804, yfact=110_950, origin=(0, 0))


def test_a_shapely_keep_out_zone_moves_the_route_around_it(
    chart: encroute.Chart, vessel: encroute.Vessel, grid: encroute.Grid
) -> None:
    plain = grid.plan(START, GOAL)
    assert line(plain).intersects(ACROSS)
    zoned = chart.grid(vessel, cell=50, avoid=[ACROSS])
    route = zoned.plan(START, GOAL)
    assert not line(route).intersects(ACROSS)
    assert route.metrics["distance_nm"] > plain.metrics["distance_nm"]
    # The grid's cells say why they are blocked, and survive a pickle.
    again = pickle.loads(pickle.dumps(zoned))
    assert again.blocked.sum() == zoned.blocked.sum()


def test_a_geojson_dict_with_a_clearance_is_kept_at_that_distance(
    chart: encroute.Chart, vessel: encroute.Vessel
) -> None:
    feature = {
        "type": "Feature",
        "properties": {"name": "exercise area", "clearance": 300},
        "geometry": shapely.geometry.mapping(ACROSS),
    }
    # The zone's own effect: the military practice and restricted areas beside the channel
    # are priced by the default area policy and would move the route 2.8 km off the zone.
    priced = encroute.Vessel(draft=vessel.draft, ukc=vessel.ukc, clearance=vessel.clearance,
                             allow_areas=["MIPARE", "RESTRN=8"])
    zoned = chart.grid(priced, cell=50, avoid=[feature])
    route = line(zoned.plan(START, GOAL))
    near = metric(route).distance(metric(ACROSS))
    assert 300 * 0.995 <= near < 500, near
    with pytest.raises(encroute.EndpointError, match="lies in keep-out zone 'exercise area'"):
        zoned.plan((38.70, -76.40), GOAL)
    with pytest.raises(encroute.EndpointError, match="lies within 300 m of keep-out zone 'exercise area'"):
        zoned.plan((38.6785, -76.40), GOAL)


def test_a_keep_in_zone_holds_the_route(chart: encroute.Chart, vessel: encroute.Vessel) -> None:
    corridor = box(-76.43, 38.405, -76.34, 38.995)
    route = chart.grid(vessel, cell=50, within=[corridor]).plan(START, GOAL)
    assert corridor.covers(line(route))


def test_bad_zones_raise_one_sentence(chart: encroute.Chart, vessel: encroute.Vessel) -> None:
    with pytest.raises(encroute.OptionError, match=r"^avoid\[1\]: its geometry is a LineString, not a Polygon or MultiPolygon$"):
        chart.grid(vessel, avoid=[ACROSS, LineString([(0, 0), (1, 1)])])
    with pytest.raises(encroute.OptionError, match=r"^within\[0\]: the clearance of 'x' is -1 m"):
        chart.grid(vessel, within=[{"type": "Feature", "properties": {"name": "x", "clearance": -1},
                                    "geometry": shapely.geometry.mapping(ACROSS)}])
    with pytest.raises(encroute.OptionError, match=r"^avoid\[0\] is neither a shapely geometry"):
        chart.grid(vessel, avoid=[object()])
    nan = {"type": "Polygon", "coordinates": [[[0, 0], [float("nan"), 0], [1, 1]]]}
    with pytest.raises(encroute.OptionError, match=r"^avoid\[0\]"):
        chart.grid(vessel, avoid=[nan])


def test_chart_check_finds_the_zone_a_route_enters_where_shapely_does(
    chart: encroute.Chart, vessel: encroute.Vessel, grid: encroute.Grid
) -> None:
    plain = grid.plan(START, GOAL)
    report = chart.check(plain.waypoints, vessel, avoid=[ACROSS])
    assert report["clean"] is False and report["obeys_rules"] is False
    zones = [f for f in report["findings"] if f["kind"] == "zone"]
    assert zones and all(f["severity"] == "danger" for f in zones)
    first = next(f for f in zones if f["crossed"])
    assert first["what"] == f"enters keep-out zone '{first['class']}'"
    # Where the leg first meets the zone is where shapely's leg meets the box's edge.
    meets = line(plain).intersection(ACROSS.exterior)
    point = shapely.geometry.Point(first["lon"], first["lat"])
    assert metric(point).distance(metric(meets)) < 1.0
    # The route planned round the zone passes the check given the same zone.
    around = chart.grid(vessel, cell=50, avoid=[ACROSS]).plan(START, GOAL)
    again = chart.check(around.waypoints, vessel, avoid=[ACROSS])
    assert again["obeys_rules"] is True
    assert not [f for f in again["findings"] if f["kind"] == "zone"]
    # Leaving a keep-in zone is found too.
    north = box(-76.6, 38.70, -76.1, 39.1)
    left = chart.check(plain.waypoints, vessel, within=[north])
    assert any(f["kind"] == "zone" and f["crossed"] for f in left["findings"])
