# SPDX-License-Identifier: Apache-2.0
"""Pictures of a map: cost map, trunks, rows, graph, and optionally a path with its start, goal
and via points, drawn by the C++ library (``agronav::render_map``)."""

from __future__ import annotations

from os import PathLike
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core

__all__ = ["render"]


def render(
    orchard_map: Any,
    result: Any = None,
    *,
    path: npt.ArrayLike | None = None,
    start: npt.ArrayLike | None = None,
    goal: npt.ArrayLike | None = None,
    via: npt.ArrayLike | None = None,
    output: str | PathLike[str] | None = None,
    max_side_px: int = 2400,
) -> np.ndarray:
    """Draw ``orchard_map`` as an ``(H, W, 3)`` uint8 RGB image (top row first).

    Args:
        orchard_map: an OrchardMap.
        result: a plan result whose poses are drawn (or give ``path``: ``(M, 3)`` x, y, yaw);
            a coverage result's rows, turns and transits in their own colours.
        start, goal: ``(x, y, yaw)`` markers with a heading tick; via: ``(K, 2)`` points [m].
        output: also write the image as a PNG there (the name must end in ``.png``).
        max_side_px: the longer image side [px] (at least one pixel per cell).

    Raises ``ValueError`` for a map without a cost map or an output that is not a ``.png``.
    """
    kinds = None
    if result is not None and path is None:
        path = result.poses
        kinds = getattr(result, "pose_kind", None)
    image = _core.render_map(
        orchard_map,
        None if path is None else np.asarray(path, dtype=np.float64),
        None if start is None else np.asarray(start, dtype=np.float64),
        None if goal is None else np.asarray(goal, dtype=np.float64),
        None if via is None else np.asarray(via, dtype=np.float64),
        max_side_px,
        None if kinds is None else [int(k) for k in kinds],
    )
    if output is not None:
        _core.write_png(image, str(output))
    return image
