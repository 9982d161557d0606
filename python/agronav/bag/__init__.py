# SPDX-License-Identifier: Apache-2.0
"""ROS 2 bags without ROS (the ``rosbags`` package): a map cloud out of a bag, a path into one.

``extract_cloud`` reads a ``sensor_msgs/msg/PointCloud2`` message of a rosbag2 recording (sqlite3
or mcap storage; a ROS 1 ``.bag`` works too) into an ``(N, 3)`` float32 array for
``agronav.build_map`` or ``agronav.write_cloud_pcd``; ``write_path_bag`` writes agronav's path
(``x, y, yaw``) as one ``nav_msgs/msg/Path`` message. ``python -m agronav.bag`` is the command
line over both. Errors raise ``ValueError`` naming the bag and the topic.
"""

from __future__ import annotations

import csv
import math
import os
import time
from collections import deque
from pathlib import Path
from typing import Any, Union

import numpy as np
import numpy.typing as npt
from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.typesys import Stores, get_typestore

__all__ = [
    "POINTCLOUD2",
    "PATH",
    "accumulate_cloud",
    "extract_cloud",
    "cloud_from_pointcloud2",
    "read_path_csv",
    "write_path_bag",
]

PathLike = Union[str, "os.PathLike[str]"]

POINTCLOUD2 = "sensor_msgs/msg/PointCloud2"
PATH = "nav_msgs/msg/Path"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"

# sensor_msgs/msg/PointField datatypes that x, y, z may have (FLOAT32 = 7, FLOAT64 = 8).
_FLOAT_TYPES = {7: "f4", 8: "f8"}
_TYPE_NAMES = {1: "INT8", 2: "UINT8", 3: "INT16", 4: "UINT16", 5: "INT32", 6: "UINT32"}

# Message definitions for bags that carry none (and for writing): ROS 2 Humble's.
_TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)


def cloud_from_pointcloud2(msg: Any, what: str = "PointCloud2") -> npt.NDArray[np.float32]:
    """The finite x, y, z [m] of a deserialised ``sensor_msgs/msg/PointCloud2`` as ``(N, 3)``
    float32, in the message's frame.

    The x, y and z fields may sit at any offsets within ``point_step`` (FLOAT32 or FLOAT64, either
    byte order); rows may be padded (``row_step``); points with a NaN or infinite coordinate are
    dropped. Raises ``ValueError`` (starting with ``what``) when a field is missing, of another
    type, or does not fit the point, or when the data is shorter than the header says.
    """
    fields = {f.name: f for f in msg.fields}
    missing = [n for n in ("x", "y", "z") if n not in fields]
    if missing:
        have = ", ".join(sorted(fields)) or "none"
        raise ValueError(f"{what}: no {'/'.join(missing)} field (the fields are: {have})")
    width, height = int(msg.width), int(msg.height)
    step, row_step = int(msg.point_step), int(msg.row_step)
    order = ">" if msg.is_bigendian else "<"
    formats, offsets = [], []
    for name in ("x", "y", "z"):
        f = fields[name]
        kind = _FLOAT_TYPES.get(int(f.datatype))
        if kind is None:
            t = _TYPE_NAMES.get(int(f.datatype), str(int(f.datatype)))
            raise ValueError(f"{what}: field '{name}' is {t}, not FLOAT32 or FLOAT64")
        if f.offset + int(kind[1]) > step:
            raise ValueError(
                f"{what}: field '{name}' at offset {f.offset} does not fit point_step {step}"
            )
        formats.append(order + kind)
        offsets.append(int(f.offset))
    n = width * height
    if n == 0:
        return np.zeros((0, 3), np.float32)
    if row_step < width * step:
        raise ValueError(
            f"{what}: row_step {row_step} is less than width {width} × point_step {step}"
        )
    data = np.asarray(msg.data, dtype=np.uint8)
    need = (height - 1) * row_step + width * step
    if data.size < need:
        raise ValueError(f"{what}: {data.size} data bytes, the header needs {need}")
    rows = np.lib.stride_tricks.as_strided(data, (height, width * step), (row_step, 1))
    packed = np.ascontiguousarray(rows).reshape(-1)
    dtype = np.dtype({"names": ["x", "y", "z"], "formats": formats, "offsets": offsets,
                      "itemsize": step})
    rec = packed.view(dtype)
    xyz = np.stack([rec["x"], rec["y"], rec["z"]], axis=1).astype(np.float32)
    return np.ascontiguousarray(xyz[np.isfinite(xyz).all(axis=1)])


def _cloud_topic(reader: AnyReader, topic: str, where: str) -> Any:
    """The bag's information on ``topic``, which must hold ``sensor_msgs/msg/PointCloud2``."""
    topics = reader.topics
    if topic not in topics:
        have = ", ".join(f"{t} ({i.msgtype})" for t, i in topics.items()) or "none"
        raise ValueError(f"{where}: no such topic (the bag's topics: {have})")
    info = topics[topic]
    if info.msgtype != POINTCLOUD2:
        raise ValueError(f"{where}: the messages are {info.msgtype}, not {POINTCLOUD2}")
    return info


def extract_cloud(
    bag: PathLike, topic: str, *, index: int = -1
) -> npt.NDArray[np.float32]:
    """Read one ``sensor_msgs/msg/PointCloud2`` message of ``topic`` from a bag (a rosbag2
    directory or its ``.db3`` / ``.mcap`` file, or a ROS 1 ``.bag``) as ``(N, 3)`` float32 x, y, z
    [m] in the message's frame, NaNs dropped.

    ``index`` picks the message in recording order (default -1, the last: a SLAM system's final
    map). Raises ``ValueError`` naming the bag and topic when the bag cannot be read, the topic is
    not in it (listing the topics it has), is of another type, holds no message (or not that
    many), or its cloud lacks x, y, z or holds no finite point.
    """
    path = _bag_path(bag)
    where = f"bag '{bag}', topic '{topic}'"
    try:
        with AnyReader([path], default_typestore=_TYPESTORE) as reader:
            info = _cloud_topic(reader, topic, where)
            raws = _pick(reader.messages(connections=info.connections), index)
            if raws is None:
                count = info.msgcount
                if count == 0:
                    raise ValueError(f"{where}: the topic holds no message")
                raise ValueError(f"{where}: message index {index} is out of range ({count} held)")
            conn, raw = raws
            msg = reader.deserialize(raw, conn.msgtype)
    except (AnyReaderError, OSError) as e:
        raise ValueError(f"bag '{bag}': cannot be read: {e}") from None
    cloud = cloud_from_pointcloud2(msg, where)
    if len(cloud) == 0:
        raise ValueError(f"{where}: the cloud holds no finite point")
    return cloud


def accumulate_cloud(
    bag: PathLike, topic: str, *, frame: str = "map", tf_topics: tuple[str, ...] = ("/tf",),
    static_tf_topics: tuple[str, ...] = ("/tf_static",),
) -> npt.NDArray[np.float32]:
    """Merge every ``sensor_msgs/msg/PointCloud2`` message of ``topic`` into one ``(N, 3)``
    float32 cloud in ``frame`` [m], each scan moved by its tf pose at its header stamp.

    Transforms come from the bag's ``tf2_msgs/msg/TFMessage`` topics (``/tf``, interpolated
    between samples: linear in translation, slerp in rotation; ``/tf_static``, at any time); a
    chain of frames is followed through their common ancestor, as tf2 does. A scan already in
    ``frame`` is taken as it is. Raises ``ValueError`` naming the bag, topic and frames when a scan
    has no transform to ``frame`` at its stamp, and as :func:`extract_cloud` for the topic.
    """
    path = _bag_path(bag)
    where = f"bag '{bag}', topic '{topic}'"
    tf = _TfBuffer()
    scans: list[tuple[str, int, npt.NDArray[np.float32]]] = []
    try:
        with AnyReader([path], default_typestore=_TYPESTORE) as reader:
            info = _cloud_topic(reader, topic, where)
            if info.msgcount == 0:
                raise ValueError(f"{where}: the topic holds no message")
            tf_conns = [
                c for c in reader.connections
                if c.topic in tf_topics + static_tf_topics and c.msgtype == TF_MESSAGE
            ]
            conns = info.connections + tf_conns
            for conn, _, raw in reader.messages(connections=conns):
                msg: Any = reader.deserialize(raw, conn.msgtype)
                if conn.msgtype == TF_MESSAGE:
                    tf.add(msg, conn.topic in static_tf_topics)
                    continue
                k = len(scans)
                pts = cloud_from_pointcloud2(msg, f"{where}, message {k}")
                stamp = int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)
                scans.append((msg.header.frame_id.lstrip("/"), stamp, pts))
    except (AnyReaderError, OSError) as e:
        raise ValueError(f"bag '{bag}': cannot be read: {e}") from None
    target = frame.lstrip("/")
    parts = []
    for k, (src, stamp, pts) in enumerate(scans):
        if src == target or len(pts) == 0:
            parts.append(pts)
            continue
        T = tf.lookup(target, src, stamp)
        if T is None:
            raise ValueError(
                f"{where}, message {k}: no transform from '{src}' to '{target}' at "
                f"{stamp / 1e9:.9f} s in the bag's tf (frames: {', '.join(tf.frames()) or 'none'})"
            )
        moved = pts.astype(np.float64) @ T[:3, :3].T + T[:3, 3]
        parts.append(moved.astype(np.float32))
    cloud = np.concatenate(parts) if parts else np.zeros((0, 3), np.float32)
    if len(cloud) == 0:
        raise ValueError(f"{where}: the clouds hold no finite point")
    return np.ascontiguousarray(cloud)


class _TfBuffer:
    """tf's transform tree from TFMessages: per child frame its parent and its samples."""

    def __init__(self) -> None:
        self.static: dict[str, tuple[str, npt.NDArray[np.float64]]] = {}
        self.dynamic: dict[str, tuple[str, list[tuple[int, npt.NDArray[np.float64]]]]] = {}

    def add(self, msg: Any, static: bool) -> None:
        for t in msg.transforms:
            child, parent = t.child_frame_id.lstrip("/"), t.header.frame_id.lstrip("/")
            tr, q = t.transform.translation, t.transform.rotation
            v = np.array([tr.x, tr.y, tr.z, q.x, q.y, q.z, q.w], dtype=np.float64)
            if static:
                self.static[child] = (parent, v)
            else:
                ns = int(t.header.stamp.sec) * 1_000_000_000 + int(t.header.stamp.nanosec)
                self.dynamic.setdefault(child, (parent, []))[1].append((ns, v))

    def frames(self) -> list[str]:
        names = set(self.static) | set(self.dynamic)
        names |= {p for p, _ in self.static.values()} | {p for p, _ in self.dynamic.values()}
        return sorted(names)

    def parent(self, child: str, ns: int) -> tuple[str, npt.NDArray[np.float64]] | None:
        """The parent of ``child`` and T_parent_child (4 × 4) at ``ns``, or None."""
        if child in self.static:
            parent, v = self.static[child]
            return parent, _matrix(v)
        if child not in self.dynamic:
            return None
        parent, samples = self.dynamic[child]
        samples.sort(key=lambda s: s[0])
        stamps = [s[0] for s in samples]
        i = int(np.searchsorted(stamps, ns))
        if i < len(samples) and stamps[i] == ns:
            return parent, _matrix(samples[i][1])
        if i == 0 or i == len(samples):
            return None  # extrapolation, which tf2 refuses too
        (t0, a), (t1, b) = samples[i - 1], samples[i]
        w = (ns - t0) / (t1 - t0)
        v = np.concatenate([a[:3] + w * (b[:3] - a[:3]), _slerp(a[3:], b[3:], w)])
        return parent, _matrix(v)

    def lookup(self, target: str, source: str, ns: int) -> npt.NDArray[np.float64] | None:
        """T_target_source (4 × 4) at ``ns`` through the frames' common ancestor, or None."""
        up: dict[str, npt.NDArray[np.float64]] = {source: np.eye(4)}  # frame -> T_frame_source
        f, M = source, np.eye(4)
        while (p := self.parent(f, ns)) is not None and p[0] not in up:
            f, M = p[0], p[1] @ M
            up[f] = M
        g, N = target, np.eye(4)  # N = T_g_target
        seen = {target}
        while g not in up:
            p = self.parent(g, ns)
            if p is None or p[0] in seen:
                return None
            g, N = p[0], p[1] @ N
            seen.add(g)
        return np.linalg.inv(N) @ up[g]


def _matrix(v: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """4 × 4 transform of translation v[:3] and quaternion v[3:] (x, y, z, w)."""
    x, y, z, w = v[3:] / np.linalg.norm(v[3:])
    T = np.eye(4)
    T[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    T[:3, 3] = v[:3]
    return T


def _slerp(a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], w: float
           ) -> npt.NDArray[np.float64]:
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    d = float(np.dot(a, b))
    if d < 0:
        b, d = -b, -d
    if d > 0.9995:
        q = a + w * (b - a)
        return q / np.linalg.norm(q)
    th = math.acos(d)
    return (math.sin((1 - w) * th) * a + math.sin(w * th) * b) / math.sin(th)


def read_path_csv(path: PathLike) -> npt.NDArray[np.float64]:
    """Read agronav's path CSV (header ``x,y,yaw,s``; ``agronav_plan plan -o``) as ``(M, 4)``
    float64 x [m], y [m], yaw [rad], s [m]. Raises ``ValueError`` naming the file and line."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise ValueError(f"path CSV '{path}': cannot be read: {e.strerror}") from None
    lines = list(csv.reader(text.splitlines()))
    if not lines or [c.strip() for c in lines[0]] != ["x", "y", "yaw", "s"]:
        got = ",".join(lines[0]) if lines else ""
        raise ValueError(f"path CSV '{path}': header must be 'x,y,yaw,s', got '{got}'")
    out = []
    for k, row in enumerate(lines[1:], start=2):
        if not row:
            continue
        try:
            vals = [float(c) for c in row]
        except ValueError:
            raise ValueError(f"path CSV '{path}': line {k}: not four numbers: {row}") from None
        if len(vals) != 4 or not all(math.isfinite(v) for v in vals):
            raise ValueError(f"path CSV '{path}': line {k}: not four finite numbers: {row}")
        out.append(vals)
    if not out:
        raise ValueError(f"path CSV '{path}': holds no pose")
    return np.asarray(out, dtype=np.float64)


def write_path_bag(
    bagdir: PathLike,
    poses: npt.ArrayLike,
    *,
    frame: str = "map",
    topic: str = "/plan",
    storage: str = "sqlite3",
    stamp_ns: int | None = None,
) -> None:
    """Write a path (``(M, 3)`` or more columns: x [m], y [m], yaw [rad], ...) as one
    ``nav_msgs/msg/Path`` message on ``topic`` into a new rosbag2 directory ``bagdir``
    (``storage`` ``"sqlite3"`` or ``"mcap"``). Each pose lies at z = 0 with the yaw about +z as
    its quaternion; the path and its poses carry ``frame`` and ``stamp_ns`` (default: now).
    Raises ``ValueError`` when ``bagdir`` exists or the poses are not ``(M, >=3)`` finite."""
    p = np.asarray(poses, dtype=np.float64)
    if p.ndim != 2 or p.shape[0] == 0 or p.shape[1] < 3 or not np.isfinite(p[:, :3]).all():
        raise ValueError(f"path bag '{bagdir}': poses must be a non-empty (M, 3) finite array, "
                         f"got shape {p.shape}")
    plugins = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
    if storage not in plugins:
        raise ValueError(f"path bag '{bagdir}': storage '{storage}' is not sqlite3 or mcap")
    if os.path.lexists(bagdir):
        raise ValueError(
            f"path bag '{bagdir}': already exists (a bag is written to a new directory)"
        )
    ns = time.time_ns() if stamp_ns is None else int(stamp_ns)
    t = _TYPESTORE.types
    stamp = t["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
    header = t["std_msgs/msg/Header"](stamp=stamp, frame_id=frame)
    pose_stamped, pose = t["geometry_msgs/msg/PoseStamped"], t["geometry_msgs/msg/Pose"]
    point, quat = t["geometry_msgs/msg/Point"], t["geometry_msgs/msg/Quaternion"]
    msg = t[PATH](
        header=header,
        poses=[
            pose_stamped(
                header=header,
                pose=pose(
                    position=point(x=float(x), y=float(y), z=0.0),
                    orientation=quat(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)),
                ),
            )
            for x, y, yaw in p[:, :3]
        ],
    )
    try:
        with Writer(Path(bagdir), version=8, storage_plugin=plugins[storage]) as writer:
            conn = writer.add_connection(topic, PATH, typestore=_TYPESTORE)
            writer.write(conn, ns, _TYPESTORE.serialize_cdr(msg, PATH))
    except WriterError as e:
        raise ValueError(f"path bag '{bagdir}': cannot be written: {e}") from None


def _bag_path(bag: PathLike) -> Path:
    """A rosbag2 directory for the directory itself or a file inside it (``.db3``, ``.mcap``)
    whose ``metadata.yaml`` sits beside it; any other file as given (a ROS 1 bag)."""
    p = Path(bag)
    if not p.exists():
        raise ValueError(f"bag '{bag}': no such file or directory")
    if p.is_file() and p.suffix in (".db3", ".mcap") and (p.parent / "metadata.yaml").is_file():
        return p.parent
    return p


def _pick(messages: Any, index: int) -> tuple[Any, bytes] | None:
    """The (connection, raw data) of message ``index`` of an iterator (negative from the end),
    keeping at most |index| raw messages; None when there are not that many."""
    if index >= 0:
        for k, (conn, _, raw) in enumerate(messages):
            if k == index:
                return conn, raw
        return None
    last: deque[tuple[Any, bytes]] = deque(maxlen=-index)
    for conn, _, raw in messages:
        last.append((conn, raw))
    return last[0] if len(last) == -index else None
