"""Turning circles from Python: a vessel's turn radius gives every waypoint of a smoothed route
the radius of its wheel-over arc, in the route and in its RTZ (read back with xml.etree)."""

from __future__ import annotations

import pickle
import xml.etree.ElementTree as ET

import pytest

import encroute

# From off the Bay Bridge round Thomas Point into the South River: a corner a 300 m arc cannot
# take as the route without a radius does.
FROM = (38.9911, -76.3708)
TO = (38.9503, -76.5530)
RTZ = "{http://www.cirm.org/RTZ/1/0}"


def test_a_vessel_keeps_its_turn_radius_through_pickling() -> None:
    v = encroute.Vessel(2.5, ukc=0.5, turn_radius=300.0)
    assert v.turn_radius == 300.0
    assert "turn_radius=300" in repr(v)
    assert pickle.loads(pickle.dumps(v)) == v
    assert encroute.Vessel(2.5).turn_radius == 0.0
    assert "turn_radius" not in repr(encroute.Vessel(2.5))
    with pytest.raises(encroute.EncrouteError, match="turn_radius"):
        encroute.Vessel(2.5, turn_radius=-1.0)


def test_routes_of_a_vessel_with_a_turn_radius_turn_on_arcs(chart: encroute.Chart) -> None:
    flat = chart.grid(encroute.Vessel(2.5, ukc=0.5), cell=50).plan(FROM, TO)
    assert flat.turn_radii is None
    grid = chart.grid(encroute.Vessel(2.5, ukc=0.5, turn_radius=300.0), cell=50)
    route = grid.plan(FROM, TO)
    radii = route.turn_radii
    assert radii is not None and len(radii) == len(route.waypoints)
    assert radii[0] == radii[-1] == 0.0 and all(r == 300.0 for r in radii[1:-1])
    assert route.waypoints != flat.waypoints
    # The RTZ gives each waypoint its own radius, in nautical miles rounded down.
    root = ET.fromstring(route.to_rtz("r"))
    written = [float(w.get("radius")) for w in root.iter(f"{RTZ}waypoint")]
    assert len(written) == len(radii)
    for nm, m in zip(written, radii):
        assert nm * 1852.0 <= m + 1e-9 and m - nm * 1852.0 < 0.02
    # A pickled grid keeps the vessel's radius, and plans the same arcs.
    copy = pickle.loads(pickle.dumps(grid))
    again = copy.plan(FROM, TO)
    assert again.waypoints == route.waypoints and again.turn_radii == radii
