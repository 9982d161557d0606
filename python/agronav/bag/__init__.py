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
    "extract_cloud",
    "cloud_from_pointcloud2",
    "read_path_csv",
    "write_path_bag",
]

PathLike = Union[str, "os.PathLike[str]"]

POINTCLOUD2 = "sensor_msgs/msg/PointCloud2"
PATH = "nav_msgs/msg/Path"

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
        raise ValueError(f"{what}: row_step {row_step} is less than width {width} × point_step {step}")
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
            topics = reader.topics
            if topic not in topics:
                have = ", ".join(f"{t} ({i.msgtype})" for t, i in topics.items()) or "none"
                raise ValueError(f"{where}: no such topic (the bag's topics: {have})")
            info = topics[topic]
            if info.msgtype != POINTCLOUD2:
                raise ValueError(f"{where}: the messages are {info.msgtype}, not {POINTCLOUD2}")
            raws = _pick(reader.messages(connections=info.connections), index)
            if raws is None:
                count = info.msgcount
                if count == 0:
                    raise ValueError(f"{where}: the topic holds no message")
                raise ValueError(f"{where}: message index {index} is out of range ({count} held)")
            conn, raw = raws
            msg = reader.deserialize(raw, conn.msgtype)
    except AnyReaderError as e:
        raise ValueError(f"bag '{bag}': cannot be read: {e}") from None
    cloud = cloud_from_pointcloud2(msg, where)
    if len(cloud) == 0:
        raise ValueError(f"{where}: the cloud holds no finite point")
    return cloud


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
        raise ValueError(f"path bag '{bagdir}': already exists (a bag is written to a new directory)")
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
