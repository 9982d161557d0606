# SPDX-License-Identifier: Apache-2.0
"""agronav.bag: a map cloud out of a ROS 2 bag and a path into one, on bags the tests write
themselves with rosbags (sqlite3 and mcap storage)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

import agronav
from agronav.bag import accumulate_cloud, cloud_from_pointcloud2, extract_cloud

TS = get_typestore(Stores.ROS2_HUMBLE)
T = TS.types
CLOUD = "sensor_msgs/msg/PointCloud2"
STORAGES = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}


def pointcloud2(points: np.ndarray, *, big_endian: bool = False, float64: bool = False,
                fields: tuple[str, ...] = ("x", "y", "z"), frame: str = "map",
                stamp_ns: int = 100 * 10**9) -> Any:
    """A PointCloud2 as a lidar driver lays it out: intensity first, then z, x, y (each of the
    given names; FLOAT32 or FLOAT64), a ring field and padding, 4 rows with padded row_step."""
    kind = (">" if big_endian else "<") + ("f8" if float64 else "f4")
    size = 8 if float64 else 4
    offsets = {"intensity": 0, "z": 4, "x": 4 + size, "y": 4 + 2 * size}
    step = 4 + 3 * size + 2 + 6  # ring (uint16) and 6 padding bytes
    n = len(points)
    height = 4 if n % 4 == 0 else 1
    width = n // height
    row_step = width * step + 8
    rows = np.zeros((n, step), np.uint8)
    rows[:, 0:4] = np.full(n, 42.0, "<f4").view(np.uint8).reshape(n, 4)
    for name, col in (("x", 0), ("y", 1), ("z", 2)):
        o = offsets[name]
        rows[:, o:o + size] = points[:, col].astype(kind).view(np.uint8).reshape(n, size)
    buf = np.zeros((height, row_step), np.uint8)
    buf[:, : width * step] = rows.reshape(height, width * step)
    pf = T["sensor_msgs/msg/PointField"]
    dt = 8 if float64 else 7
    flds = [pf(name="intensity", offset=0, datatype=7, count=1)]
    flds += [pf(name=f, offset=offsets[f], datatype=dt, count=1) for f in ("z", "x", "y")
             if f in fields]
    flds.append(pf(name="ring", offset=4 + 3 * size, datatype=4, count=1))
    stamp = T["builtin_interfaces/msg/Time"](sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
    return T[CLOUD](
        header=T["std_msgs/msg/Header"](stamp=stamp, frame_id=frame), height=height,
        width=width, fields=flds, is_bigendian=big_endian, point_step=step, row_step=row_step,
        data=buf.reshape(-1), is_dense=False)


def write_bag(path: Path, messages: dict[str, list[Any]], storage: str = "sqlite3",
              types: dict[str, str] | None = None) -> Path:
    """A rosbag2 with the given messages per topic (an empty list: a topic with no message)."""
    with Writer(path, version=8, storage_plugin=STORAGES[storage]) as w:
        t = 1
        for topic, msgs in messages.items():
            msgtype = (types or {}).get(topic, CLOUD)
            conn = w.add_connection(topic, msgtype, typestore=TS)
            for m in msgs:
                w.write(conn, t * 1_000_000_000, TS.serialize_cdr(m, msgtype))
                t += 1
    return path


def run_bag(*args: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "agronav.bag", *map(str, args)],
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def orchard() -> agronav.SyntheticOrchard:
    spec = agronav.orchard_preset("default")
    spec.point_spacing_m = 0.15  # coarse: a test, not a benchmark
    return agronav.simulate_orchard(spec)


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_a_cloud_bag_gives_the_same_map_as_the_pcd(tmp_path: Path, storage: str,
                                                   orchard: agronav.SyntheticOrchard):
    cloud = orchard.cloud
    # NaN returns (as an unorganised driver writes them), and an earlier scan that is not the map.
    nans = np.full((4, 3), np.nan, np.float32)
    scan = pointcloud2(np.vstack([cloud, nans]))
    decoy = pointcloud2(cloud[:1000])
    bag = write_bag(tmp_path / "bag", {"/cloud_registered": [decoy, scan]}, storage)
    assert bag.is_dir()

    out = run_bag("extract", bag, "--topic", "/cloud_registered", "-o", tmp_path / "bag.pcd")
    assert out.returncode == 0, out.stderr
    assert f"{len(cloud)} points" in out.stdout
    agronav.write_cloud_pcd(tmp_path / "direct.pcd", cloud)

    from_bag = agronav.read_cloud(tmp_path / "bag.pcd")
    np.testing.assert_array_equal(from_bag, cloud)
    a = agronav.build_map(from_bag)
    b = agronav.build_map(agronav.read_cloud(tmp_path / "direct.pcd"))
    assert len(a.trunks) == len(b.trunks) == len(orchard.truth.trees)
    assert len(a.rows) == len(b.rows) == len(orchard.truth.rows)
    assert a.report.corridors == b.report.corridors and a.report.nodes == b.report.nodes
    assert a.report.edges == b.report.edges and a.report.components == 1
    a.save(tmp_path / "ma")
    b.save(tmp_path / "mb")
    assert (tmp_path / "ma/trunks.csv").read_bytes() == (tmp_path / "mb/trunks.csv").read_bytes()
    # The file inside the bag directory names the bag as well.
    inner = next(p for p in bag.iterdir() if p.suffix in (".db3", ".mcap"))
    np.testing.assert_array_equal(extract_cloud(inner, "/cloud_registered"), cloud)
    np.testing.assert_array_equal(extract_cloud(bag, "/cloud_registered", index=0), cloud[:1000])


def _stamp(ns: int) -> Any:
    return T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)


def _tf(parent: str, child: str, ns: int, xyz: np.ndarray, yaw: float) -> Any:
    """A tf2_msgs/msg/TFMessage with one transform (yaw about +z)."""
    tr = T["geometry_msgs/msg/Vector3"](x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))
    q = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))
    ts = T["geometry_msgs/msg/TransformStamped"](
        header=T["std_msgs/msg/Header"](stamp=_stamp(ns), frame_id=parent), child_frame_id=child,
        transform=T["geometry_msgs/msg/Transform"](translation=tr, rotation=q))
    return T["tf2_msgs/msg/TFMessage"](transforms=[ts])


def _rz(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def test_accumulate_merges_scans_by_their_tf_poses(tmp_path: Path,
                                                   orchard: agronav.SyntheticOrchard):
    """The orchard as 4 scans in a moving lidar frame: map -> odom on /tf_static, odom -> lidar
    on /tf every 2 s (the scans fall between samples: interpolated), back into map."""
    cloud = orchard.cloud
    map_odom = (np.array([1.0, -2.0, 0.0]), 0.5)

    def odom_lidar(s: float) -> tuple[np.ndarray, float]:
        return np.array([10.0 * s, 2.0 * s, 0.4]), 0.1 * s

    tf_type = "tf2_msgs/msg/TFMessage"
    with Writer(tmp_path / "acc", version=8, storage_plugin=StoragePlugin.MCAP) as w:
        ctf = w.add_connection("/tf", tf_type, typestore=TS)
        cst = w.add_connection("/tf_static", tf_type, typestore=TS)
        ccl = w.add_connection("/cloud", CLOUD, typestore=TS)
        w.write(cst, 1, TS.serialize_cdr(_tf("map", "odom", 0, *map_odom), tf_type))
        for sec in range(0, 11, 2):
            msg = _tf("odom", "lidar", sec * 10**9, *odom_lidar(sec))
            w.write(ctf, sec * 10**9 + 1, TS.serialize_cdr(msg, tf_type))
        for k, (s, chunk) in enumerate(zip([1.0, 3.5, 6.25, 9.0], np.array_split(cloud, 4))):
            tr, yaw = odom_lidar(s)
            rot = _rz(map_odom[1]) @ _rz(yaw)
            local = (chunk.astype(np.float64) - (_rz(map_odom[1]) @ tr + map_odom[0])) @ rot
            scan = pointcloud2(local.astype(np.float32), frame="lidar", stamp_ns=int(s * 1e9))
            w.write(ccl, int(s * 1e9) + 5 + k, TS.serialize_cdr(scan, CLOUD))

    out = run_bag("extract", tmp_path / "acc", "--topic", "/cloud", "--accumulate",
                  "-o", tmp_path / "acc.pcd")
    assert out.returncode == 0, out.stderr
    merged = agronav.read_cloud(tmp_path / "acc.pcd")
    assert merged.shape == cloud.shape
    assert np.abs(merged - cloud).max() < 1e-3  # float32 scans 100 m from the lidar
    m = agronav.build_map(merged)
    assert len(m.rows) == len(orchard.truth.rows) and m.report.components == 1
    assert abs(len(m.trunks) - len(orchard.truth.trees)) <= 2
    with pytest.raises(ValueError, match="no transform from 'lidar' to 'base_link' at 1.0"):
        accumulate_cloud(tmp_path / "acc", "/cloud", frame="base_link")


def test_fields_at_any_offset_either_byte_order_and_float64():
    pts = np.array([[1.5, -2.0, 0.25], [np.nan, 1, 1], [3, 4, np.inf], [7, 8, 9]], np.float32)
    for big in (False, True):
        for f64 in (False, True):
            got = cloud_from_pointcloud2(pointcloud2(pts, big_endian=big, float64=f64))
            np.testing.assert_array_equal(got, pts[[0, 3]])
            assert got.dtype == np.float32 and got.shape == (2, 3)


def test_path_bag_reads_back_as_nav_msgs_path(tmp_path: Path):
    yaw = np.linspace(-math.pi + 0.01, math.pi - 0.01, 25)
    xy = np.stack([np.linspace(-3.5, 101.0, 25), 10.0 + np.sin(yaw)], axis=1)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    csv = tmp_path / "path.csv"
    csv.write_text("x,y,yaw,s\n" + "".join(
        ",".join(repr(float(v)) for v in (x, y, t, d)) + "\n"
        for (x, y), t, d in zip(xy, yaw, s)))
    out = run_bag("path", csv, "-o", tmp_path / "plan", "--frame", "odom")
    assert out.returncode == 0, out.stderr
    with AnyReader([tmp_path / "plan"]) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == {"/plan": "nav_msgs/msg/Path"}
        msgs = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
    assert len(msgs) == 1
    path: Any = msgs[0]
    assert path.header.frame_id == "odom" and len(path.poses) == len(yaw)
    for p, (x, y), t in zip(path.poses, xy, yaw):
        assert p.header.frame_id == "odom"
        assert (p.pose.position.x, p.pose.position.y, p.pose.position.z) == (x, y, 0.0)
        q = p.pose.orientation
        assert math.isclose(q.x**2 + q.y**2 + q.z**2 + q.w**2, 1.0, rel_tol=1e-12)
        assert q.x == q.y == 0.0
        assert math.isclose(2 * math.atan2(q.z, q.w), t, abs_tol=1e-12)
    # mcap storage, another topic; an existing directory is refused.
    out = run_bag("path", csv, "-o", tmp_path / "plan2", "--storage", "mcap", "--topic", "/route")
    assert out.returncode == 0, out.stderr
    assert any(p.suffix == ".mcap" for p in (tmp_path / "plan2").iterdir())
    out = run_bag("path", csv, "-o", tmp_path / "plan")
    assert out.returncode == 2 and "already exists" in out.stderr


def test_errors_name_the_bag_and_the_topic(tmp_path: Path):
    pts = np.zeros((8, 3), np.float32)
    plan = T["nav_msgs/msg/Path"](
        header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=0, nanosec=0),
                                        frame_id="map"), poses=[])
    bag = write_bag(
        tmp_path / "b",
        {"/map": [pointcloud2(pts)], "/empty": [], "/plan": [plan],
         "/flat": [pointcloud2(pts, fields=("x", "y"))], "/nan": [pointcloud2(pts * np.nan)]},
        types={"/plan": "nav_msgs/msg/Path"})
    cases = {
        "/nope": "no such topic",
        "/empty": "holds no message",
        "/plan": "nav_msgs/msg/Path, not sensor_msgs/msg/PointCloud2",
        "/flat": "no z field",
        "/nan": "no finite point",
    }
    for topic, what in cases.items():
        with pytest.raises(ValueError, match=what) as e:
            extract_cloud(bag, topic)
        assert f"bag '{bag}', topic '{topic}'" in str(e.value)
    with pytest.raises(ValueError, match="the bag's topics: /empty"):
        extract_cloud(bag, "/nope")
    with pytest.raises(ValueError, match="index 5 is out of range"):
        extract_cloud(bag, "/map", index=5)

    out = run_bag("extract", bag, "--topic", "/plan", "-o", tmp_path / "c.pcd")
    assert out.returncode == 2 and not (tmp_path / "c.pcd").exists()
    assert out.stderr.count("\n") == 1 and "topic '/plan'" in out.stderr
    out = run_bag("extract", tmp_path / "missing", "--topic", "/map", "-o", tmp_path / "c.pcd")
    assert out.returncode == 2 and "no such file or directory" in out.stderr
    (tmp_path / "junk").mkdir()
    out = run_bag("extract", tmp_path / "junk", "--topic", "/map", "-o", tmp_path / "c.pcd")
    assert out.returncode == 2 and f"bag '{tmp_path / 'junk'}'" in out.stderr
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,theta\n1,2,3\n")
    out = run_bag("path", bad, "-o", tmp_path / "p")
    assert out.returncode == 2 and "header must be 'x,y,yaw,s'" in out.stderr
