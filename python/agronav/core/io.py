# SPDX-License-Identifier: Apache-2.0
"""Point-cloud files (PCD, PLY) and Nav2 map_server maps (YAML + PGM/PNG)."""

from __future__ import annotations

import os
from typing import Literal, Union, overload

import numpy as np
import numpy.typing as npt

from .. import _core
from .._core import (
    CloudInfo,
    CostMap,
    GridGeometry,
    MapMetadata,
    ObstacleModel,
    OccupancyGrid,
)

PathLike = Union[str, "os.PathLike[str]"]


@overload
def read_cloud(path: PathLike, *, return_dropped: Literal[False] = ...) -> np.ndarray: ...
@overload
def read_cloud(path: PathLike, *, return_dropped: Literal[True]) -> tuple[np.ndarray, int]: ...
@overload
def read_cloud(
    path: PathLike, *, return_dropped: bool = ...
) -> np.ndarray | tuple[np.ndarray, int]: ...


def read_cloud(
    path: PathLike, *, return_dropped: bool = False
) -> np.ndarray | tuple[np.ndarray, int]:
    """Read the x, y, z of a PCD (ascii, binary, binary_compressed) or PLY file.

    Returns an ``(N, 3)`` float32 array in metres. Points with a NaN or infinite coordinate are
    dropped; with ``return_dropped=True`` the result is ``(points, n_dropped)``.

    Raises ``ValueError`` naming the file when it is missing, truncated, or lacks x/y/z.
    """
    points, dropped = _core.read_cloud(os.fspath(path))
    return (points, dropped) if return_dropped else points


def inspect_cloud(path: PathLike) -> CloudInfo:
    """Describe a cloud file: format, point count, field names and bounds."""
    return _core.inspect_cloud(os.fspath(path))


def write_cloud_pcd(path: PathLike, points: npt.ArrayLike, *, ascii: bool = False) -> None:
    """Write an ``(N, 3)`` array of x, y, z [m] as a PCD file (binary unless ``ascii``)."""
    pts = np.ascontiguousarray(points, dtype=np.float32)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"points must have shape (N, 3), got {pts.shape}")
    _core.write_cloud_pcd(os.fspath(path), pts, ascii)


def read_nav2_map(path: PathLike) -> tuple[OccupancyGrid, MapMetadata]:
    """Read a Nav2 map_server map: a YAML file, or a directory holding ``map.yaml``.

    Pixels become occupancy exactly as map_server does (``negate``, ``occupied_thresh``,
    ``free_thresh``, ``mode``); ``origin`` is the lower-left pixel. Returns the grid
    (``grid.data`` is ``(height, width)`` int8: 0 free .. 100 occupied, -1 unknown) and the YAML's
    fields. Raises ``ValueError`` naming the file and the problem.
    """
    return _core.read_nav2_map(os.fspath(path))


def write_nav2_map(
    yaml_path: PathLike,
    grid: OccupancyGrid,
    *,
    mode: Literal["auto", "trinary", "scale", "raw"] = "auto",
    image_extension: Literal[".pgm", ".png"] = ".pgm",
) -> None:
    """Write ``<stem>.yaml`` and its image beside it, readable by map_server and read_nav2_map.

    ``auto`` writes trinary when the grid holds only -1, 0 and 100, raw otherwise, so that reading
    the map back gives the same grid.
    """
    _core.write_nav2_map(os.fspath(yaml_path), grid, mode, image_extension)


def write_cost_image(path: PathLike, costmap: CostMap) -> None:
    """Write a cost map as an 8-bit grayscale image (pixel value = Nav2 cost, top row first)."""
    _core.write_cost_image(os.fspath(path), costmap)


def read_cost_image(path: PathLike, geometry: GridGeometry) -> CostMap:
    """Read a cost image written by :func:`write_cost_image` onto ``geometry``."""
    return _core.read_cost_image(os.fspath(path), geometry)


__all__ = [
    "CloudInfo",
    "CostMap",
    "GridGeometry",
    "MapMetadata",
    "ObstacleModel",
    "OccupancyGrid",
    "inspect_cloud",
    "read_cloud",
    "read_cost_image",
    "read_nav2_map",
    "write_cloud_pcd",
    "write_cost_image",
    "write_nav2_map",
]
