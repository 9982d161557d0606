# SPDX-License-Identifier: Apache-2.0
"""Map construction: from a point cloud (or tree positions, tree lines, a Nav2 map) to an
:class:`OrchardMap` of occupancy, cost, trunks, tree rows and the topological graph.

Every default lives in the C++ config structs; :class:`MapConfig` exposes them and
:func:`dump_config` writes them as YAML that :func:`load_map_config` reads back.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Callable, Union

import numpy as np
import numpy.typing as npt

from .. import _core
from .._core import (
    BuildReport,
    CostMap,
    GridConfig,
    GroundModel,
    MapConfig,
    OccupancyGrid,
    OrchardMap,
    TreeRow,
)

PathLike = Union[str, "os.PathLike[str]"]
Progress = Callable[[str, float, str], None]
"""``progress(stage, fraction, message)``: called as each stage of a build (or each file of a
save) ends; ``fraction`` is the share of the steps done, in (0, 1]; ``message`` says what the
step found (``"8 rows"``) or wrote (``"0.35 MB"``). An exception it raises ends the job and
propagates as itself."""

__all__ = [
    "BuildReport",
    "GridConfig",
    "MapConfig",
    "OrchardMap",
    "Progress",
    "build_costmap",
    "build_map",
    "build_map_from_occupancy",
    "build_map_from_rows",
    "build_map_from_trees",
    "build_occupancy",
    "dump_config",
    "linear_cost",
    "load_map",
    "load_map_config",
    "save_map",
]


def _cloud(cloud: npt.ArrayLike) -> np.ndarray:
    pts = np.asarray(cloud)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"cloud must have shape (N, 3), got {pts.shape}")
    # Only a cloud that is not already C-contiguous float32 is converted here, explicitly.
    if pts.dtype != np.float32 or not pts.flags.c_contiguous:
        pts = np.ascontiguousarray(pts, dtype=np.float32)
    return pts


def build_map(
    cloud: npt.ArrayLike,
    config: MapConfig | None = None,
    *,
    progress: Progress | None = None,
) -> OrchardMap:
    """Build the map of an orchard from its point cloud.

    ``cloud`` is an ``(N, 3)`` array of x, y, z in the map frame [m], z up (float32 is used as
    given; other dtypes are converted). Points with a NaN or infinite coordinate are dropped and
    counted in ``report.dropped_points``. ``progress(stage, fraction, message)`` is called as each
    stage ends: filter, ground, trunks, rows, graph, occupancy, cost, connectors (see
    :data:`Progress`). Runs without the GIL (taken for each call of ``progress``).

    Raises ``ValueError`` for an empty cloud, and with the failing stage first in the message
    ("row fitting: no tree rows found ...", "graph: no corridor ...") when a stage finds nothing.
    A graph in several pieces is not an error: ``report.components`` counts them.
    """
    return _core.build_map(_cloud(cloud), config or MapConfig(), progress)


def build_map_from_trees(
    trees: npt.ArrayLike,
    config: MapConfig | None = None,
    *,
    progress: Progress | None = None,
) -> OrchardMap:
    """Build a map from tree positions: an ``(N, 2..4)`` array of x, y[, radius[, points]] [m]
    (the trunk arrays of agronav, e.g. from ``read_tree_csv``; radius 0 draws
    ``config.grid.trunk_radius_m``).

    The occupancy is rasterised from the trunk discs over the trees' extent and is free
    elsewhere (no cloud exists to say otherwise). ``progress`` as in :func:`build_map`.
    """
    arr = np.asarray(trees, dtype=np.float64)
    if arr.ndim != 2 or not 2 <= arr.shape[1] <= 4:
        raise ValueError(f"trees must have shape (N, 2..4), got {arr.shape}")
    return _core.build_map_from_trees(np.ascontiguousarray(arr), config or MapConfig(), progress)


def build_map_from_rows(
    rows: Sequence[TreeRow],
    config: MapConfig | None = None,
    *,
    progress: Progress | None = None,
) -> OrchardMap:
    """Build a map from surveyed tree lines (a list of ``TreeRow``, e.g. from
    ``read_tree_lines_geojson``). The occupancy is a band of ``config.grid.line_half_width_m``
    along each line, free elsewhere. ``progress`` as in :func:`build_map`."""
    return _core.build_map_from_rows(list(rows), config or MapConfig(), progress)


def build_map_from_occupancy(
    occupancy: OccupancyGrid,
    config: MapConfig | None = None,
    *,
    progress: Progress | None = None,
) -> OrchardMap:
    """Build a map from an existing Nav2 occupancy grid (trunks and poles are its small occupied
    blobs); the grid itself is the map's occupancy. ``progress`` as in :func:`build_map`."""
    return _core.build_map_from_occupancy(occupancy, config or MapConfig(), progress)


def save_map(
    orchard_map: OrchardMap, path: PathLike, *, progress: Progress | None = None
) -> None:
    """Write the map directory (map.yaml + map.pgm, costmap.pgm + costmap.yaml, trunks.csv,
    rows.geojson, graph.geojson: the Nav2 Route Server graph at ``graph.route_spacing_m``,
    planning_graph.geojson: the planning graph itself, agronav.yaml). Written to a temporary
    sibling and renamed into place: a failure, or an exception raised by ``progress(file,
    fraction, size)`` (called after each file), leaves nothing behind. Same as
    ``orchard_map.save(path, progress)``."""
    _core.save_map(orchard_map, os.fspath(path), progress)


def load_map(path: PathLike) -> OrchardMap:
    """Read a map directory; raises ``ValueError`` naming a missing or bad file. Same as
    ``OrchardMap.load(path)``."""
    return _core.load_map(os.fspath(path))


def load_map_config(path: PathLike) -> MapConfig:
    """Read a :class:`MapConfig` from YAML (sections trunks, ground, rows, grid, graph, poles), or
    from a map directory's ``agronav.yaml``. Missing keys keep their defaults; unknown keys and
    values of the wrong type raise ``ValueError`` naming the key and the file."""
    return _core.load_map_config(os.fspath(path))


def dump_config(config: MapConfig | None = None) -> str:
    """Every map parameter (the defaults unless ``config`` is given) as YAML."""
    return _core.dump_map_config(config or MapConfig())


def build_occupancy(
    cloud: npt.ArrayLike, ground: GroundModel, config: GridConfig | None = None
) -> OccupancyGrid:
    """Occupancy grid of a cloud over a ``GroundModel``: 100 where obstacle-band points fall, 0
    where ground was seen, -1 where there is no data (``grid.data`` is ``(height, width)``)."""
    return _core.build_occupancy(_cloud(cloud), ground, config or GridConfig())


def build_costmap(occupancy: OccupancyGrid, d_max_m: float | None = None) -> CostMap:
    """Linear cost map in Nav2 values: 254 at occupied cells, ``min(252, round(254 (1 - d /
    d_max)))`` up to ``d_max_m`` [m], 0 beyond, 255 unknown."""
    return _core.build_costmap(occupancy, GridConfig().d_max_m if d_max_m is None else d_max_m)


def linear_cost(d_m: float, d_max_m: float) -> int:
    """The cost formula of :func:`build_costmap` for one distance [m]."""
    return _core.linear_cost(d_m, d_max_m)
