"""Chart.check: a route against the charts' vector geometry, checked with shapely."""

from pathlib import Path

import pytest
import shapely.geometry
import math

import encroute

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"
MD = DATA / "noaa" / "US4MD81M" / "US4MD81M.000"


@pytest.fixture(scope="module")
def chart() -> encroute.Chart:
    return encroute.Chart.open(MD)


def vessel() -> encroute.Vessel:
    return encroute.Vessel(draft=2.5, ukc=0.5, clearance=30.0)


def test_a_wreck_in_the_corridor_is_found_at_the_distance_shapely_measures(
    chart: encroute.Chart,
) -> None:
    # 19 m east of the wreck of unknown depth RCID 3754.
    route = [(38.644102, -76.395619), (38.654102, -76.395619)]
    report = chart.check(route, vessel())
    assert report["clean"] is False
    (wreck,) = [f for f in report["findings"] if f["kind"] == "danger"]
    assert (wreck["class"], wreck["rcid"], wreck["cell"]) == ("WRECKS", 3754, "US4MD81M")
    feature = next(f for f in chart.features("WRECKS") if f.rcid == 3754)
    # An independent distance: both in local metres (the WGS-84 radii of curvature at the
    # wreck; exact to far below a centimetre over these 20 m), measured by shapely.
    a, e2, lat0, lon0 = 6378137.0, 0.00669437999014, math.radians(38.65), -76.3956
    w = 1 - e2 * math.sin(lat0) ** 2
    east = a / math.sqrt(w) * math.cos(lat0) * math.pi / 180
    north = a * (1 - e2) / w**1.5 * math.pi / 180

    def to_m(xy):  # type: ignore[no-untyped-def]
        return (xy - (lon0, 38.65)) * (east, north)
    leg = shapely.transform(shapely.geometry.LineString([(lon, lat) for lat, lon in route]), to_m)
    wreck_m = shapely.transform(shapely.geometry.shape(feature), to_m)
    assert wreck["distance_m"] == pytest.approx(leg.distance(wreck_m), abs=1.0)


def test_the_military_practice_area_is_reported_with_what_it_restricts(
    chart: encroute.Chart,
) -> None:
    route = [(38.990, -76.370), (38.700, -76.360), (38.660, -76.450)]
    report = chart.check(route, vessel())
    areas = [f for f in report["findings"] if f["kind"] == "area" and f["class"] == "MIPARE"]
    assert any(a["rcid"] == 5037 and "entry restricted" in a["what"] for a in areas), areas
    with pytest.raises(encroute.OptionError, match="overlap"):
        chart.check(route, vessel(), overlap="widest")
    with pytest.raises(encroute.OptionError, match="at least two waypoints"):
        chart.check(route[:1], vessel())


def test_the_bay_bridge_span_is_passed_under_with_its_clearance_and_margin(
    chart: encroute.Chart,
) -> None:
    # Due south under the Chesapeake Channel spans (VERCLR 55.4 m).
    route = [(38.9975, -76.3819), (38.9915, -76.3819)]
    no_air = chart.check(route, vessel())
    assert (no_air["clean"], no_air["severity"]) == (True, "warning")
    under = no_air["legs"][0]["overhead"]
    assert [(o["class"], o["rcid"], o["clearance_m"]) for o in under] == [
        ("BRIDGE", 3223, 55.4),
        ("BRIDGE", 3227, 55.4),
    ]
    low = encroute.Vessel(draft=2.5, ukc=0.5, clearance=30.0, air_draft=20.0)
    ok = chart.check(route, low)
    assert ok["severity"] == "information"
    assert [o["margin_m"] for o in ok["legs"][0]["overhead"]] == [pytest.approx(35.4)] * 2
    tall = encroute.Vessel(draft=2.5, ukc=0.5, clearance=30.0, air_draft=60.0)
    stuck = chart.check(route, tall)
    assert stuck["clean"] is False
    kinds = {(f["kind"], f["rcid"]) for f in stuck["findings"]}
    assert {("danger", 3223), ("overhead", 3223)} <= kinds
    with pytest.raises(encroute.OptionError, match="matching danger"):
        chart.check(route, vessel(), reconcile=-1.0)
