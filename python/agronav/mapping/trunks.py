# SPDX-License-Identifier: Apache-2.0
"""The local ground model and trunk detection (the mapping stage's first steps).

Clouds are ``(N, 3)`` float32 arrays of x, y, z in metres (map frame, z up). ``GroundConfig`` and
``TrunkDetectorConfig`` are the native config structs with read-write fields.
"""

from __future__ import annotations

from typing import Literal, overload

import numpy as np
import numpy.typing as npt

from .. import _core
from .._core import (
    CloudStats,
    CloudStatsConfig,
    GroundConfig,
    GroundModel,
    TrunkDetectorConfig,
    TrunkStats,
)


def estimate_ground(cloud: npt.ArrayLike, config: GroundConfig | None = None) -> GroundModel:
    """Estimate the local ground under an ``(N, 3)`` cloud [m] as a grid of heights.

    NaN or infinite points are ignored. Raises ``ValueError`` for a cloud without finite points.
    """
    return _core.estimate_ground(_as_cloud(cloud), config if config is not None else GroundConfig())


@overload
def detect_trunks(
    cloud: npt.ArrayLike,
    config: TrunkDetectorConfig | None = ...,
    *,
    ground: GroundModel | None = ...,
    return_stats: Literal[False] = ...,
) -> np.ndarray: ...
@overload
def detect_trunks(
    cloud: npt.ArrayLike,
    config: TrunkDetectorConfig | None = ...,
    *,
    ground: GroundModel | None = ...,
    return_stats: Literal[True],
) -> tuple[np.ndarray, TrunkStats]: ...
@overload
def detect_trunks(
    cloud: npt.ArrayLike,
    config: TrunkDetectorConfig | None = ...,
    *,
    ground: GroundModel | None = ...,
    return_stats: bool = ...,
) -> np.ndarray | tuple[np.ndarray, TrunkStats]: ...


def detect_trunks(
    cloud: npt.ArrayLike,
    config: TrunkDetectorConfig | None = None,
    *,
    ground: GroundModel | None = None,
    return_stats: bool = False,
) -> np.ndarray | tuple[np.ndarray, TrunkStats]:
    """Detect tree trunks in an ``(N, 3)`` cloud [m].

    Returns an ``(M, 4)`` float64 array, one row per trunk: x, y, radius [m] and the number of
    cloud points that support it; with ``return_stats=True``, ``(trunks, TrunkStats)``. NaN or
    infinite points are dropped and counted in ``TrunkStats.dropped_points``. With ``ground`` (from
    :func:`estimate_ground`), heights are taken above that model instead of a new one. A float32
    C-contiguous array is used without a copy. Raises ``ValueError`` for an empty cloud.
    """
    trunks, stats = _core.detect_trunks(
        _as_cloud(cloud), config if config is not None else TrunkDetectorConfig(), ground
    )
    return (trunks, stats) if return_stats else trunks


def cloud_stats(
    cloud: npt.ArrayLike,
    trunks: npt.ArrayLike | None = None,
    config: CloudStatsConfig | None = None,
) -> CloudStats:
    """Figures of an ``(N, 3)`` cloud [m] around trunk centres ``(T, >=2)`` [m] (x, y first).

    Points per m^2 of the block (the trunks' extent + 5 m), ground points per m^2, empty ground
    cells, ground spacing, band points per trunk, their spread and centroid offset, band points
    that are not trunk, canopy points per tree and the bounding box over the block; compare with
    :func:`lio_sam_apple_reference`. Without trunks the block is the cloud's robust extent and the
    per-tree figures are 0.
    """
    t = np.zeros((0, 2)) if trunks is None else np.asarray(trunks, dtype=np.float64)
    if t.ndim != 2 or (len(t) and t.shape[1] < 2):
        raise ValueError(f"trunks: must have shape (T, 2) or more columns, got {t.shape}")
    centres = [(float(x), float(y)) for x, y in t[:, :2]] if len(t) else []
    return _core.cloud_stats(
        _as_cloud(cloud), centres, config if config is not None else CloudStatsConfig()
    )


def lio_sam_apple_reference() -> CloudStats:
    """The figures of a real LIO-SAM apple-orchard map (0 where the survey gives none)."""
    return _core.lio_sam_apple_reference()


def _as_cloud(cloud: npt.ArrayLike) -> np.ndarray:
    a = np.asarray(cloud)
    if a.dtype != np.float32 or not a.flags.c_contiguous:
        a = np.ascontiguousarray(a, dtype=np.float32)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"cloud: must have shape (N, 3), got {a.shape}")
    return a


__all__ = [
    "CloudStats",
    "CloudStatsConfig",
    "GroundConfig",
    "GroundModel",
    "TrunkDetectorConfig",
    "TrunkStats",
    "cloud_stats",
    "detect_trunks",
    "estimate_ground",
    "lio_sam_apple_reference",
]
