# SPDX-License-Identifier: Apache-2.0
"""Synthetic orchards with ground truth (the evaluation stage).

Clouds are ``(N, 3)`` float32 arrays of x, y, z in metres (map frame, z up). Every default lives
in the C++ structs; ``OrchardSpec`` and ``OrchardBlockSpec`` are the native ones with read-write
fields.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .._core import (
    OrchardBlockSpec,
    OrchardCorridor,
    OrchardRow,
    OrchardSpec,
    OrchardTree,
    OrchardTruth,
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


__all__ = [
    "OrchardBlockSpec",
    "OrchardCorridor",
    "OrchardRow",
    "OrchardSpec",
    "OrchardTree",
    "OrchardTruth",
    "SyntheticOrchard",
    "orchard_ground_height",
    "orchard_preset",
    "orchard_preset_names",
    "simulate_orchard",
]
