"""The ROS 2 bag of `plan route --ros2-bag` and `plan grid --ros2-bag`, read by readers encroute
did not write.

rosbags (`rosbags.rosbag2.Reader`) opens the bag and deserialises every message with a typestore
that knows only the types registered from the bag's own schemas (so the schemas are checked
too); mcap_ros2's decoder reads the same MCAP file and must agree. The poses are compared with
the route's waypoints projected by pyproj into the same ENU frame (cart, then topocentric, on
WGS 84), the grid's cells with `plan grid --npy` under the documented mapping.

Needs ENCROUTE_PLAN (the release `plan` binary; scripts/test sets it).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from pyproj import Transformer
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "tests/data/noaa/US4MD81M/US4MD81M.000"
DEMO = ["--draft", "2.5", "--ukc", "0.5", "--cell", "50"]
STAMP = "2026-12-20T21:00:00Z"
STAMP_NS = 1_797_800_400 * 10**9
TYPES = {
    "/route": "nav_msgs/msg/Path",
    "/route/geo": "geographic_msgs/msg/GeoPath",
    "/grid": "nav_msgs/msg/OccupancyGrid",
    "/tf_static": "tf2_msgs/msg/TFMessage",
}


def plan(*args: str) -> dict:
    binary = os.environ.get("ENCROUTE_PLAN")
    if not binary:
        pytest.skip("ENCROUTE_PLAN is not set (scripts/test sets it to the release binary)")
    done = subprocess.run([binary, *args, "-q", "--json"], capture_output=True, text=True, check=True, cwd=ROOT)
    return json.loads(done.stdout)


@pytest.fixture(scope="module")
def route_bag(tmp_path_factory) -> tuple[Path, dict]:
    d = tmp_path_factory.mktemp("ros2")
    bag = d / "bay"
    doc = plan(
        "route", str(CELL), "--from", "38.990,-76.370", "--to", "38.410,-76.349", *DEMO,
        "--ros2-bag", str(bag), "--stamp", STAMP, "--ros2-tf", "earth",
    )
    return bag, doc


@pytest.fixture(scope="module")
def grid_bag(tmp_path_factory) -> tuple[Path, Path]:
    d = tmp_path_factory.mktemp("ros2grid")
    plan("grid", str(CELL), *DEMO, "--npy", str(d / "bay"), "--ros2-bag", str(d / "bag"), "--stamp", STAMP)
    return d / "bag", d / "bay"


def read_all(bag: Path) -> dict[str, list]:
    """Every message of the bag by topic, deserialised by rosbags from the bag's own schemas."""
    store = get_typestore(Stores.EMPTY)
    with Reader(bag) as reader:
        for c in reader.connections:
            assert c.msgdef.data, f"{c.topic} has no message definition"
            store.register(get_types_from_msg(c.msgdef.data, c.msgtype))
        out: dict[str, list] = {}
        for c, t, raw in reader.messages():
            assert t == STAMP_NS
            out.setdefault(c.topic, []).append(store.deserialize_cdr(raw, c.msgtype))
    return out


def enu(origin: tuple[float, float]) -> Transformer:
    lat0, lon0 = origin
    return Transformer.from_pipeline(
        "+proj=pipeline +step +proj=cart +ellps=WGS84 "
        f"+step +proj=topocentric +ellps=WGS84 +lat_0={lat0!r} +lon_0={lon0!r} +h_0=0"
    )


def yaw(q) -> float:
    assert q.x == 0.0 and q.y == 0.0
    return 2.0 * math.atan2(q.z, q.w)


def occupancy(blocked: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The documented rule, on the .npy arrays (north row first): 100 blocked, 0 for weight 1,
    round(99 ln w / ln 65) held to 1..99 otherwise."""
    w = np.where(blocked, 1.0, weights).astype(np.float64)
    scaled = np.clip(np.round(99.0 * np.log(w) / np.log(65.0)), 1, 99)
    occ = np.where(w <= 1.0, 0, scaled).astype(np.int16)
    return np.where(blocked, 100, occ)


def test_metadata_lists_the_topics_and_counts(route_bag) -> None:
    bag, _ = route_bag
    assert sorted(p.name for p in bag.iterdir()) == ["bay_0.mcap", "metadata.yaml"]
    with Reader(bag) as reader:
        assert reader.message_count == 4
        assert {c.topic: c.msgtype for c in reader.connections} == TYPES
        assert all(c.msgcount == 1 for c in reader.connections)
        assert all(c.ext.serialization_format == "cdr" for c in reader.connections)
        tf = next(c for c in reader.connections if c.topic == "/tf_static")
        assert tf.ext.offered_qos_profiles[0].durability.name == "TRANSIENT_LOCAL"


def test_poses_are_the_waypoints_in_enu_within_a_centimetre(route_bag) -> None:
    bag, doc = route_bag
    msgs = read_all(bag)
    waypoints = [(w["lat"], w["lon"]) for w in doc["waypoints"]]
    path = msgs["/route"][0]
    assert path.header.frame_id == "map"
    assert (path.header.stamp.sec, path.header.stamp.nanosec) == (1_797_800_400, 0)
    assert len(path.poses) == len(waypoints)
    e, n, _ = enu(waypoints[0]).transform([w[1] for w in waypoints], [w[0] for w in waypoints], [0.0] * len(waypoints))
    for i, p in enumerate(path.poses):
        pos = p.pose.position
        assert math.hypot(pos.x - e[i], pos.y - n[i]) < 0.01, (i, pos, e[i], n[i])
        assert pos.z == 0.0
        a, b = (i, i + 1) if i + 1 < len(waypoints) else (i - 1, i)
        assert abs(yaw(p.pose.orientation) - math.atan2(n[b] - n[a], e[b] - e[a])) < 1e-6
    geo = msgs["/route/geo"][0]
    assert [(g.pose.position.latitude, g.pose.position.longitude) for g in geo.poses] == waypoints
    assert all(g.pose.position.altitude == 0.0 for g in geo.poses)
    tf = msgs["/tf_static"][0].transforms[0]
    assert (tf.header.frame_id, tf.child_frame_id) == ("earth", "map")
    assert (tf.transform.rotation.w, tf.transform.translation.x) == (1.0, 0.0)


def test_the_grid_is_the_npy_grid_under_the_documented_mapping(grid_bag) -> None:
    bag, prefix = grid_bag
    blocked = np.load(f"{prefix}.blocked.npy")
    weights = np.load(f"{prefix}.weights.npy")
    sidecar = json.loads(Path(f"{prefix}.json").read_text())
    grid = read_all(bag)["/grid"][0]
    h, w = blocked.shape
    assert (grid.info.height, grid.info.width) == (h, w)
    assert grid.info.resolution == sidecar["frame"]["cell_size_m"] == 50.0
    data = np.asarray(grid.data, dtype=np.int16).reshape(h, w)
    # ROS row 0 is the southern row: flip the .npy's north-first rows.
    want = np.flipud(occupancy(blocked, weights))
    no_data = data == -1
    assert np.all(np.flipud(blocked)[no_data]), "-1 only on blocked cells"
    assert np.array_equal(np.where(no_data, 100, data), want)
    assert set(np.unique(data)) <= {-1, 0, 100, 10, 16, 26, 38, 52, 67, 83, 99}


def test_the_grid_lies_where_its_cells_are(grid_bag) -> None:
    bag, prefix = grid_bag
    sidecar = json.loads(Path(f"{prefix}.json").read_text())
    grid = read_all(bag)["/grid"][0]
    f = sidecar["frame"]
    origin = (f["projection"]["lat0"], f["projection"]["lon0"])  # the default for a grid alone
    tm = Transformer.from_crs(f["proj4"], "EPSG:4326", always_xy=True)
    to_enu = enu(origin)
    o, th = grid.info.origin, yaw(grid.info.origin.orientation)
    size, (w, h) = grid.info.resolution, (grid.info.width, grid.info.height)
    worst = 0.0
    for i in np.linspace(0, w - 1, 7).astype(int):
        for j in np.linspace(0, h - 1, 7).astype(int):
            # Cell (i, j) of the message is the .npy's (h - 1 - j, i).
            x = f["x0"] + (i + 0.5) * size
            y = f["y0"] - (h - 1 - j + 0.5) * size
            lon, lat = tm.transform(x, y)
            e, n, _ = to_enu.transform(lon, lat, 0.0)
            u, v = (i + 0.5) * size, (j + 0.5) * size
            px = o.position.x + math.cos(th) * u - math.sin(th) * v
            py = o.position.y + math.sin(th) * u + math.cos(th) * v
            worst = max(worst, math.hypot(px - e, py - n))
    assert worst < 2.0, worst  # 3 % of a cell over a grid of 48 x 74 km


def test_mcap_ros2_decodes_the_same_messages(route_bag) -> None:
    bag, doc = route_bag
    with open(bag / "bay_0.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        seen = {}
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            assert schema.name == TYPES[channel.topic]
            seen[channel.topic] = decoded
    assert set(seen) == set(TYPES)
    theirs = read_all(bag)
    for a, b in zip(seen["/route"].poses, theirs["/route"][0].poses):
        assert (a.pose.position.x, a.pose.position.y, a.pose.orientation.z) == (
            b.pose.position.x, b.pose.position.y, b.pose.orientation.z)
    lats = [p.pose.position.latitude for p in seen["/route/geo"].poses]
    assert lats == [w["lat"] for w in doc["waypoints"]]
    g = seen["/grid"]
    assert list(g.data) == list(theirs["/grid"][0].data)
    assert g.info.origin.position.x == theirs["/grid"][0].info.origin.position.x
