# SPDX-License-Identifier: Apache-2.0
"""Pictures of a map: cost map, trunks, rows, graph, and optionally a path with its start, goal
and via points, with a title, a metre grid, a legend and a scale bar. :func:`render` draws them
with the C++ library (``agronav::render_map``, OpenCV); :func:`plot` draws the same with
matplotlib (the ``plots`` extra) for notebooks."""

from __future__ import annotations

from os import PathLike
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core

__all__ = ["plot", "render"]


def _overlay(
    result: Any,
    path: npt.ArrayLike | None,
    start: npt.ArrayLike | None,
    goal: npt.ArrayLike | None,
) -> tuple[np.ndarray | None, Any, np.ndarray | None, np.ndarray | None]:
    """The path, its kinds, start and goal: a result's poses (and its first and last pose as
    start and goal) unless given."""
    kinds = None
    poses = None if path is None else np.asarray(path, dtype=np.float64)
    if result is not None and path is None:
        poses = np.asarray(result.poses, dtype=np.float64)
        kinds = getattr(result, "pose_kind", None)
        if len(poses) > 1:
            start = poses[0] if start is None else start
            goal = poses[-1] if goal is None else goal
    return (
        poses,
        kinds,
        None if start is None else np.asarray(start, dtype=np.float64),
        None if goal is None else np.asarray(goal, dtype=np.float64),
    )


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
    title: str = "",
    legend: bool = True,
    scale_bar: bool = True,
    grid: bool = True,
) -> np.ndarray:
    """Draw ``orchard_map`` as an ``(H, W, 3)`` uint8 RGB image (top row first).

    Args:
        orchard_map: an OrchardMap.
        result: a plan result whose poses are drawn (or give ``path``: ``(M, 3)`` x, y, yaw),
            its first and last pose marked as start and goal unless those are given; a coverage
            result's rows, turns and transits in their own colours.
        start, goal: ``(x, y, yaw)`` markers with a heading arrow; via: ``(K, 2)`` points [m].
        output: also write the image as a PNG there. The format is not inferred: the name must
            end in ``.png``.
        max_side_px: the map's longer side [px] (at least one pixel per cell); the title, grid
            labels and legend add margins around it.
        title: the map's name, shown above it with the path's length.
        legend, scale_bar, grid: the legend of every colour drawn, a scale bar in metres under
            it, grid lines at round metres with labels. All off and no title: the map alone,
            one image pixel per ``max_side_px`` step, as before.

    Raises ``ValueError`` for a map without a cost map, a path, start, goal or via point off the
    map (how far off), or an output that is not a ``.png``.
    """
    poses, kinds, s, g = _overlay(result, path, start, goal)
    image, _ = _core.render_map(
        orchard_map,
        poses,
        s,
        g,
        None if via is None else np.asarray(via, dtype=np.float64),
        max_side_px,
        None if kinds is None else [int(k) for k in kinds],
        title,
        legend,
        scale_bar,
        grid,
    )
    if output is not None:
        _core.write_png(image, str(output))
    return image


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError(
            "agronav.plot needs matplotlib: pip install 'agronav[plots]' (or matplotlib)"
        ) from e
    return plt


def plot(
    orchard_map: Any,
    result: Any = None,
    ax: Any = None,
    *,
    path: npt.ArrayLike | None = None,
    start: npt.ArrayLike | None = None,
    goal: npt.ArrayLike | None = None,
    via: npt.ArrayLike | None = None,
    title: str = "",
    legend: bool = True,
    scale_bar: bool = True,
) -> Any:
    """Draw what :func:`render` draws on a matplotlib Axes, in the same colours, for notebooks:
    the cost map as an image in metres, graph edges, rows, trunks, the path (a coverage route's
    rows, turns and transits apart), start and goal with heading arrows, via points, a legend, a
    scale bar and the title (``title`` and the path's length).

    Args:
        orchard_map, result, path, start, goal, via, title: as in :func:`render`.
        ax: the Axes to draw on; a new figure's when None.
        legend, scale_bar: draw them (the axes are in metres either way).

    Returns the Axes. Needs matplotlib (the ``plots`` extra), imported only here; raises
    ``ImportError`` saying so when it is missing.
    """
    plt = _pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Patch

    palette = {k: tuple(c / 255 for c in v) for k, v in _core.render_palette().items()}
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 8))
    geo = orchard_map.cost.geometry
    x0, y0, res = geo.origin_x_m, geo.origin_y_m, geo.resolution_m
    extent = (x0, x0 + geo.width * res, y0, y0 + geo.height * res)
    ax.imshow(_core.cost_colors(orchard_map.cost), extent=extent, interpolation="nearest")
    handles: list[Any] = [
        Patch(facecolor=palette[k], edgecolor="0.3", label=label)
        for k, label in (("free", "free"), ("cost", "cost (near obstacles)"),
                         ("lethal", "lethal / inscribed"), ("unknown", "unknown"))
    ]

    graph = orchard_map.graph
    nodes = np.asarray(graph.nodes, dtype=np.float64).reshape(-1, 2)
    edges = np.asarray(graph.edges, dtype=np.int64).reshape(-1, 2)
    lateral = np.asarray(graph.edge_lateral, dtype=bool).reshape(-1)
    for key, mask, label in (("corridor_edge", ~lateral, "graph: corridor edge"),
                             ("headland_edge", lateral, "graph: headland edge")):
        if mask.any():
            segs = nodes[edges[mask]]
            ax.add_collection(LineCollection(segs, colors=[palette[key]], linewidths=0.8,
                                             label=label, zorder=2))
    for i, row in enumerate(orchard_map.rows):
        line = np.asarray(row.line, dtype=np.float64).reshape(-1, 2)
        ax.plot(line[:, 0], line[:, 1], color=palette["row"], linewidth=1.5, zorder=3,
                label="tree row" if i == 0 else None)
    trunks = np.asarray(orchard_map.trunks, dtype=np.float64).reshape(-1, 4)
    if len(trunks):
        ax.scatter(trunks[:, 0], trunks[:, 1], s=12, color=palette["trunk"], zorder=4,
                   label="trunk")

    poses, kinds, s, g = _overlay(result, path, start, goal)
    length = 0.0
    if poses is not None and len(poses) > 1:
        length = float(np.hypot(*np.diff(poses[:, :2], axis=0).T).sum())
        names = ("path_row", "path_turn", "path_transit")
        labels = ("route: row", "route: turn", "route: transit")
        if kinds is None or len(kinds) != len(poses):
            ax.plot(poses[:, 0], poses[:, 1], color=palette["path_row"], linewidth=2.5,
                    zorder=5, label="path")
        else:
            k = np.minimum(np.asarray(kinds, dtype=np.int64), 2)
            for code in range(3):
                segs = np.stack([poses[:-1, :2], poses[1:, :2]], axis=1)[k[:-1] == code]
                if len(segs):
                    ax.add_collection(LineCollection(segs, colors=[palette[names[code]]],
                                                     linewidths=2.5, zorder=5,
                                                     label=labels[code]))
    arrow = 0.04 * max(extent[1] - extent[0], extent[3] - extent[2])
    for pose, key, label in ((s, "start", "start (arrow: heading)"),
                             (g, "goal", "goal (arrow: heading)")):
        if pose is None:
            continue
        ax.scatter([pose[0]], [pose[1]], s=80, color=palette[key], edgecolors="k", zorder=7,
                   label=label)
        ax.annotate("", xy=(pose[0] + arrow * np.cos(pose[2]), pose[1] + arrow * np.sin(pose[2])),
                    xytext=(pose[0], pose[1]), zorder=7,
                    arrowprops={"arrowstyle": "->", "color": palette[key], "lw": 2})
    if via is not None:
        v = np.asarray(via, dtype=np.float64).reshape(-1, 2)
        if len(v):
            ax.scatter(v[:, 0], v[:, 1], s=40, color=palette["via"], edgecolors="k", zorder=6,
                       label="via point")

    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, color="0.6", linewidth=0.5, alpha=0.6)
    text = title + (f"{', ' if title else ''}route {length:.1f} m" if length > 0 else "")
    if text:
        ax.set_title(text)
    if legend:
        drawn, _ = ax.get_legend_handles_labels()
        ax.legend(handles=handles + drawn, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                  fontsize="small", frameon=False)
    if scale_bar:
        from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

        bar_m = _core.round_step_m(extent[1] - extent[0], 5.0)
        ax.add_artist(AnchoredSizeBar(ax.transData, bar_m, f"{bar_m:g} m", "lower right",
                                      pad=0.4, color="k", frameon=True, size_vertical=0))
    return ax
