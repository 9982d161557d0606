# SPDX-License-Identifier: Apache-2.0
"""Synthetic orchards with ground truth, the local ground model, and trunk detection.

Clouds are ``(N, 3)`` float32 arrays of x, y, z in metres (map frame, z up). Every default lives
in the C++ structs; the classes here are the native ones (``OrchardSpec``, ``OrchardBlockSpec``,
``GroundConfig``, ``TrunkDetectorConfig``) with read-write fields.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _core
from ._core import (
    CloudStats,
    CloudStatsConfig,
    GroundConfig,
    GroundModel,
    OrchardBlockSpec,
    OrchardCorridor,
    OrchardRow,
    OrchardSpec,
    OrchardTree,
    OrchardTruth,
    TrunkDetectorConfig,
    TrunkStats,
)


@dataclass(frozen=True)
class SyntheticOrchard:
    """A simulated cloud ``(N, 3)`` float32 [m] and its truth.

    ``truth.trees`` is ``(T, 3)``: x, y, radius [m] of every kept tree; ``truth.tree_block_row``
    is ``(T, 2)`` int32; ``truth.rows[i].line`` and ``truth.corridors[j].centerline`` are
    ``(K, 2)`` polylines [m]; ``truth.to_json()`` is the ``truth.json`` of the CLI.
    """

    cloud: np.ndarray
    truth: OrchardTruth

    def __repr__(self) -> str:
        return f"SyntheticOrchard({len(self.cloud)} points, {self.truth!r})"


def orchard_preset(name: str = "default") -> OrchardSpec:
    """A named :class:`OrchardSpec`; :func:`orchard_preset_names` lists them.

    ``"default"`` is 8 rows x 40 trees at 4.0 m x 2.5 m with slope, undulation and clutter
    (about 1.0 M points); ``"large"`` is the same at about 10 M points. ``"slam"``,
    ``"slam_sparse"`` (density 0.7) and ``"slam_half"`` (0.5) are 4 x 45 trees as a LIO-SAM map
    saves them (random ground with holes, sparse noisy trunk blobs, clutter, drift, far
    structures, 0.1 m voxels; about 0.1 M points). Raises ``ValueError`` for an unknown name.
    """
    return _core.orchard_preset(name)


def orchard_preset_names() -> list[str]:
    """The names :func:`orchard_preset` knows."""
    return list(_core.orchard_preset_names())


def simulate_orchard(spec: OrchardSpec | None = None) -> SyntheticOrchard:
    """Generate a SLAM-like orchard cloud with its truth; deterministic for ``spec.seed``.

    Raises ``ValueError`` naming the field of an impossible spec.
    """
    cloud, truth = _core.simulate_orchard(spec if spec is not None else OrchardSpec())
    return SyntheticOrchard(cloud, truth)


def orchard_ground_height(spec: OrchardSpec, x_m: float, y_m: float) -> float:
    """The true terrain height [m] of a synthetic orchard at a map-frame point."""
    return _core.orchard_ground_height(spec, x_m, y_m)


def estimate_ground(cloud: npt.ArrayLike, config: GroundConfig | None = None) -> GroundModel:
    """Estimate the local ground under an ``(N, 3)`` cloud [m] as a grid of heights.

    NaN or infinite points are ignored. Raises ``ValueError`` for a cloud without finite points.
    """
    return _core.estimate_ground(_as_cloud(cloud), config if config is not None else GroundConfig())


def detect_trunks(
    cloud: npt.ArrayLike,
    config: TrunkDetectorConfig | None = None,
    *,
    ground: GroundModel | None = None,
    return_stats: bool = False,
):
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
    "OrchardBlockSpec",
    "OrchardCorridor",
    "OrchardRow",
    "OrchardSpec",
    "OrchardTree",
    "OrchardTruth",
    "SyntheticOrchard",
    "TrunkDetectorConfig",
    "TrunkStats",
    "cloud_stats",
    "detect_trunks",
    "estimate_ground",
    "lio_sam_apple_reference",
    "orchard_ground_height",
    "orchard_preset",
    "orchard_preset_names",
    "simulate_orchard",
]
