# SPDX-License-Identifier: Apache-2.0
"""The path metrics of the AGRO-Nav paper's Table I, and the RANSAC midline baseline.

Every path is an ``(N, 2)`` array of map-frame points or an ``(N, 3)`` array of poses
``(x, y, yaw)``; metres and radians throughout. The computations run in the C++ core.

Definitions (the paper's, Sec. IV-A):

* reference points: ``points_per_corridor`` (11) points evenly spaced along each traversed
  corridor's true centerline, from its first to its last tree position;
* row-center error at a reference point: the minimum Euclidean distance from it to the path
  polyline;
* clearance at a reference point: from the path point nearest to it to the nearest trunk
  *centre* (the paper measures to trunk positions; ``min_trunk_surface_m`` subtracts radii);
* ``min_trunk_distance_m``: the closest approach of the whole path to a trunk centre;
* ``row_crossings``: intersections of path segments with the true tree-row lines;
* standard deviations are population standard deviations (ddof = 0).

A route's traversed corridors are either given (indices into ``truth.corridors``) or found:
a corridor counts when the path stays within half its row spacing of at least
``PathMetricsConfig.min_coverage`` (50 %) of its centerline.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from .._core import (
    MidlineEstimate,
    ObstacleModel,
    PathMetrics,
    PathMetricsConfig,
    RansacConfig,
    RowLineFit,
    Summary,
)
from ..planning.planner import PlanResult

__all__ = [
    "MidlineEstimate",
    "PathMetrics",
    "PathMetricsConfig",
    "RansacConfig",
    "RowLineFit",
    "Summary",
    "clearance_profile",
    "count_crossings",
    "estimate_midline",
    "evaluate_path",
    "evaluate_path_arrays",
    "path_xy",
    "ransac_midline_plan",
    "reference_points",
    "summarize",
    "traversed_corridors",
    "truth_row_extents",
    "truth_trunks",
]


def path_xy(path: ArrayLike) -> np.ndarray:
    """The ``(N, 2)`` float64 positions of a path given as ``(N, 2)`` points or ``(N, 3)`` poses."""
    a = np.asarray(path, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] not in (2, 3):
        raise ValueError(f"path: expected shape (N, 2) or (N, 3), got {a.shape}")
    return np.ascontiguousarray(a[:, :2])


def summarize(values: ArrayLike) -> Summary:
    """Mean, population std, min, max and count of a 1-D array of values."""
    return _core.summarize([float(v) for v in np.asarray(values, dtype=np.float64).ravel()])


def reference_points(centerline: ArrayLike, count: int = 11) -> np.ndarray:
    """``(count, 2)`` points evenly spaced by arc length along an ``(M, 2)`` centerline [m]."""
    return _core.reference_points(path_xy(centerline), count)


def clearance_profile(path: ArrayLike, trunks: ArrayLike) -> np.ndarray:
    """``(N,)`` distance from each path point to the nearest trunk centre [m]; trunks ``(T, 2)``."""
    return _core.clearance_profile(path_xy(path), path_xy(trunks))


def count_crossings(path: ArrayLike, lines: Sequence[ArrayLike]) -> int:
    """Number of intersections of the path's segments with the given ``(M, 2)`` polylines."""
    return int(_core.count_crossings(path_xy(path), [path_xy(line) for line in lines]))


def traversed_corridors(
    path: ArrayLike,
    centerlines: Sequence[ArrayLike],
    spacings_m: Sequence[float],
    config: PathMetricsConfig | None = None,
) -> list[int]:
    """Indices of the centerlines the path follows (coverage within half the spacing)."""
    return list(
        _core.traversed_corridors_of(
            path_xy(path),
            [path_xy(c) for c in centerlines],
            [float(s) for s in spacings_m],
            config or PathMetricsConfig(),
        )
    )


def truth_trunks(truth: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(T, 2)`` trunk centres [m] and ``(T,)`` radii [m] of an orchard truth.

    ``truth.trees`` may be a ``(T, 3)`` array of x, y, radius or a list of objects with
    ``center_m`` and ``radius_m``.
    """
    trees = truth.trees
    try:
        a = np.asarray(trees, dtype=np.float64)
        if a.ndim == 2 and a.shape[1] >= 3:
            return np.ascontiguousarray(a[:, :2]), np.ascontiguousarray(a[:, 2])
    except (TypeError, ValueError):
        pass
    xy = np.array([[float(t.center_m[0]), float(t.center_m[1])] for t in trees])
    return xy.reshape(-1, 2), np.array([float(t.radius_m) for t in trees])


def evaluate_path(
    path: ArrayLike,
    truth: Any,
    corridors: Sequence[int] | None = None,
    config: PathMetricsConfig | None = None,
) -> PathMetrics:
    """Every metric of a path against a synthetic orchard's ground truth.

    Args:
        path: ``(N, 2)`` points or ``(N, 3)`` poses [m, rad].
        truth: the truth of a synthetic orchard (``simulate_orchard(...).truth``): ``trees``,
            ``rows[i].line`` and ``corridors[i].centerline`` / ``.spacing_m``.
        corridors: indices into ``truth.corridors`` of the corridors the route traverses; when
            ``None`` they are found from the path (see the module docstring).
        config: the metric settings (11 reference points per corridor by default).
    """
    cfg = config or PathMetricsConfig()
    xy = path_xy(path)
    centerlines = [path_xy(c.centerline) for c in truth.corridors]
    if corridors is None:
        ids = traversed_corridors(xy, centerlines, [c.spacing_m for c in truth.corridors], cfg)
    else:
        ids = [int(c) for c in corridors]
        for i in ids:
            if not 0 <= i < len(centerlines):
                raise ValueError(f"corridors: index {i} outside [0, {len(centerlines)})")
    trunks, radii = truth_trunks(truth)
    return _core.evaluate_path_arrays(
        xy,
        [centerlines[i] for i in ids],
        trunks,
        [float(r) for r in radii],
        truth_row_extents(truth),
        cfg,
        ids,
    )


def truth_row_extents(truth: Any) -> list[np.ndarray]:
    """Each true row line from its first to its last standing tree, ``(M, 2)`` [m].

    A path beyond the last standing tree of a row does not cross it; through a gap of missing
    trees inside it, it does. Uses ``truth.tree_block_row`` ((T, 2) block and row within the
    block of each tree) when the truth has it, else the trees' ``block`` and ``row``.
    """
    trunks, _ = truth_trunks(truth)
    if hasattr(truth, "tree_block_row"):
        br = np.asarray(truth.tree_block_row, dtype=np.int64).reshape(-1, 2)
    else:
        br = np.array([[int(t.block), int(t.row)] for t in truth.trees]).reshape(-1, 2)
    out = []
    seen: dict[int, int] = {}
    for r in truth.rows:
        block = int(r.block)
        k = seen.get(block, 0)
        seen[block] = k + 1
        standing = trunks[(br[:, 0] == block) & (br[:, 1] == k)]
        line = path_xy(r.line)
        out.append(_core.row_extent(line, standing) if len(standing) else np.zeros((0, 2)))
    return [o for o in out if len(o) >= 2]


def evaluate_path_arrays(
    path: ArrayLike,
    centerlines: Sequence[ArrayLike],
    trunks: ArrayLike,
    trunk_radii: ArrayLike | None = None,
    rows: Sequence[ArrayLike] = (),
    config: PathMetricsConfig | None = None,
) -> PathMetrics:
    """Every metric of a path against explicit references.

    Args:
        path: ``(N, 2)`` points or ``(N, 3)`` poses.
        centerlines: the traversed corridors' true centerlines, each ``(M, 2)``.
        trunks: ``(T, 2)`` trunk centres [m]; ``trunk_radii``: ``(T,)`` radii or ``None``.
        rows: the true tree-row lines, each ``(M, 2)``, for counting crossings.
    """
    radii = [] if trunk_radii is None else [float(r) for r in np.asarray(trunk_radii).ravel()]
    return _core.evaluate_path_arrays(
        path_xy(path),
        [path_xy(c) for c in centerlines],
        path_xy(trunks),
        radii,
        [path_xy(r) for r in rows],
        config or PathMetricsConfig(),
        [],
    )


def estimate_midline(
    trunks: ArrayLike,
    pose: Sequence[float],
    config: RansacConfig | None = None,
    seed: int | None = None,
) -> MidlineEstimate:
    """One step of the RANSAC midline baseline at ``pose = (x, y, yaw)``; trunks ``(T, 2)``."""
    cfg = config or RansacConfig()
    return _core.estimate_midline(
        path_xy(trunks), tuple(float(v) for v in pose), cfg, cfg.seed if seed is None else seed
    )


def ransac_midline_plan(
    orchard_map: Any,
    start: Sequence[float],
    goal: Sequence[float],
    via: ArrayLike | None = None,
    config: RansacConfig | None = None,
    obstacles: ObstacleModel | None = None,
    resample_step_m: float = 0.05,
) -> PlanResult:
    """The RANSAC midline baseline (a reproduction of Jiang & Ahamed, Sensors 2023) on a map.

    ``start`` and ``goal`` are ``(x, y, yaw)``; ``via`` is ``(K, 2)`` or ``None``; ``obstacles``
    says which cost-map cells are obstacles. Returns a :class:`PlanResult`. ``Planner.plan(...,
    method="ransac")`` runs the same code with the default configuration and the planner's
    obstacle model.
    """
    v = np.zeros((0, 2)) if via is None or np.size(via) == 0 else path_xy(via)
    result = _core.ransac_midline_plan(
        orchard_map,
        tuple(float(x) for x in start),
        tuple(float(x) for x in goal),
        v,
        config or RansacConfig(),
        obstacles or ObstacleModel(),
        resample_step_m,
    )
    return PlanResult(result)
