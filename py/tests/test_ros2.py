"""`Route.write_ros2_bag` and `Grid.write_ros2_bag` on US4MD81M at 50 m, read back with rosbags
(types registered from the bag's own schemas) and compared with pyproj's ENU and the grid's
own arrays."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from pyproj import Transformer
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

import encroute
from conftest import GOAL, START


def read_all(bag: Path) -> dict[str, object]:
    store = get_typestore(Stores.EMPTY)
    with Reader(bag) as reader:
        for c in reader.connections:
            store.register(get_types_from_msg(c.msgdef.data, c.msgtype))
        return {c.topic: store.deserialize_cdr(raw, c.msgtype) for c, _, raw in reader.messages()}


def test_a_route_bag_holds_the_waypoints_in_enu(grid: encroute.Grid, tmp_path: Path) -> None:
    route = grid.plan(START, GOAL)
    summary = route.write_ros2_bag(tmp_path / "bay", stamp="2026-12-20T21:00:00Z", tf_parent="earth")
    assert summary["origin"] == route.waypoints[0]
    assert [t[0] for t in summary["topics"]] == ["/route", "/route/geo", "/grid", "/tf_static"]
    assert summary["grid_max_error_m"] < 2.0
    msgs = read_all(tmp_path / "bay")
    lat0, lon0 = route.waypoints[0]
    enu = Transformer.from_pipeline(
        "+proj=pipeline +step +proj=cart +ellps=WGS84 "
        f"+step +proj=topocentric +ellps=WGS84 +lat_0={lat0!r} +lon_0={lon0!r} +h_0=0"
    )
    path = msgs["/route"]
    assert path.header.stamp.sec == 1_797_800_400
    for (lat, lon), p in zip(route.waypoints, path.poses, strict=True):
        e, n, _ = enu.transform(lon, lat, 0.0)
        assert math.hypot(p.pose.position.x - e, p.pose.position.y - n) < 0.01


def test_a_grid_bag_matches_the_grid_arrays(grid: encroute.Grid, tmp_path: Path) -> None:
    grid.write_ros2_bag(tmp_path / "grid", frame_id="enu", stamp=1_797_800_400.5)
    g = read_all(tmp_path / "grid")["/grid"]
    assert g.header.frame_id == "enu" and g.header.stamp.nanosec == 500_000_000
    data = np.flipud(np.asarray(g.data).reshape(grid.height, grid.width))
    assert np.array_equal(data >= 100, grid.blocked & (data != -1))
    assert np.all(grid.blocked[data == -1])
    w = grid.weights[~grid.blocked].astype(np.float64)
    rule = np.where(w <= 1.0, 0, np.clip(np.round(99 * np.log(w) / np.log(65.0)), 1, 99))
    assert np.array_equal(data[~grid.blocked], rule)


def test_refusals_are_export_and_option_errors(grid: encroute.Grid, grid_deg: encroute.Grid, tmp_path: Path) -> None:
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("keep")
    with pytest.raises(encroute.EncrouteError, match="not empty"):
        grid.write_ros2_bag(tmp_path / "full")
    with pytest.raises(encroute.EncrouteError, match="square cells in metres"):
        grid_deg.write_ros2_bag(tmp_path / "deg")
    with pytest.raises(encroute.OptionError, match="not a time"):
        grid.write_ros2_bag(tmp_path / "t", stamp="soon")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full"]
