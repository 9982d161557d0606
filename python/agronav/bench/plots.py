# SPDX-License-Identifier: Apache-2.0
"""Figures of the Table I benchmark (matplotlib, headless): each scene with every planner's
paths, clearance along the paths (as the right panels of the paper's Fig. 5), and error against
tree density."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..eval.metrics import truth_trunks
from .table1 import METHOD_LABELS, METHODS, Report, Scene

COLORS = {
    "astar": "tab:orange",
    "thetastar": "tab:purple",
    "ransac": "tab:green",
    "agronav": "tab:red",
}


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _draw_map(ax: Any, scene: Scene) -> None:
    cost = np.asarray(scene.orchard_map.cost.data, dtype=np.float64)
    g = scene.orchard_map.cost.geometry
    extent = (
        g.origin_x_m,
        g.origin_x_m + g.width * g.resolution_m,
        g.origin_y_m,
        g.origin_y_m + g.height * g.resolution_m,
    )
    shown = np.where(cost >= 255, 200.0, cost)
    ax.imshow(
        shown,
        origin="lower",
        extent=extent,
        cmap="Greys",
        vmin=0,
        vmax=300,
        interpolation="nearest",
    )
    trunks = truth_trunks(scene.truth)[0]
    ax.plot(trunks[:, 0], trunks[:, 1], "o", ms=2.0, color="saddlebrown", label="trunks")
    for c in scene.truth.corridors:
        line = np.asarray(c.centerline)
        ax.plot(line[:, 0], line[:, 1], ":", lw=0.6, color="steelblue")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def _draw_routes(ax: Any, scene: Scene, runs: dict[str, list[Any]], routes: list[int]) -> None:
    for m in METHODS:
        for k in routes:
            r = runs[m][k]
            if r.ok and len(r.poses):
                ax.plot(
                    r.poses[:, 0],
                    r.poses[:, 1],
                    lw=1.0,
                    color=COLORS[m],
                    alpha=0.9,
                    label=METHOD_LABELS[m] if k == routes[0] else None,
                )
    for k in routes:
        route = scene.routes[k]
        ax.plot(*route.start[:2], "o", color="limegreen", ms=6, mec="k")
        ax.plot(*route.goal[:2], "o", color="royalblue", ms=6, mec="k")
        ax.plot(route.via[:, 0], route.via[:, 1], "o", color="gold", ms=5, mec="k")


def scene_figure(scene: Scene, runs: dict[str, list[Any]], path: Path) -> None:
    """All routes of a scene with every planner's paths on its cost map."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(12, 6))
    _draw_map(ax, scene)
    _draw_routes(ax, scene, runs, list(range(len(scene.routes))))
    ax.set_title(f"{scene.name}: {scene.title}")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def clearance_figure(scene: Scene, runs: dict[str, list[Any]], path: Path) -> None:
    """Distance to the nearest trunk along each route's path, one panel per route."""
    plt = _plt()
    n = len(scene.routes)
    fig, axes = plt.subplots(n, 1, figsize=(9, 1.8 * n + 0.6), sharex=False, squeeze=False)
    for k in range(n):
        ax = axes[k][0]
        for m in METHODS:
            r = runs[m][k]
            if r.ok and len(r.clearance):
                ax.plot(r.clearance_s, r.clearance, lw=0.9, color=COLORS[m], label=METHOD_LABELS[m])
        ax.set_ylabel(f"route {k}\n[m]")
        ax.grid(alpha=0.3)
    axes[0][0].set_title(f"{scene.name}: trunk clearance along the path (higher is safer)")
    axes[-1][0].set_xlabel("arc length s [m]")
    axes[0][0].legend(loc="lower right", fontsize=7, ncol=4)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def density_figure(report: Report, path: Path) -> None:
    """Mean (± std) and max row-center error against tree density, per planner."""
    plt = _plt()
    pts = sorted(
        (sc.density, name)
        for name, sc in report.scenes.items()
        if name.startswith(("paper", "density"))
    )
    fig, ax = plt.subplots(figsize=(6, 4))
    for m in METHODS:
        d = [p[0] for p in pts]
        rows = [next(r for r in report.rows[n] if r.method == m) for _, n in pts]
        mean = [r.error.mean for r in rows]
        std = [r.error.std for r in rows]
        mx = [r.error.max for r in rows]
        ax.errorbar(
            d, mean, yerr=std, marker="o", capsize=3, color=COLORS[m], label=METHOD_LABELS[m]
        )
        ax.plot(d, mx, "--", marker="x", color=COLORS[m], alpha=0.6)
    ax.set_xlabel("tree density (fraction of trees kept)")
    ax.set_ylabel("row-center error [m] (solid: mean ± std, dashed: max)")
    ax.invert_xaxis()
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig5(scene: Scene, runs: dict[str, list[Any]], path: Path, route: int = 0) -> None:
    """The paper's Fig. 5 layout for one route: paths on the map (left), clearance (right)."""
    plt = _plt()
    fig, (ax_map, ax_c) = plt.subplots(
        1, 2, figsize=(14, 4.8), gridspec_kw={"width_ratios": [1.6, 1]}
    )
    _draw_map(ax_map, scene)
    _draw_routes(ax_map, scene, runs, list(range(len(scene.routes))))
    ax_map.set_title(f"{scene.title}: every route, every planner")
    ax_map.legend(loc="upper right", fontsize=7)
    for m in METHODS:
        r = runs[m][route]
        if r.ok and len(r.clearance):
            ax_c.plot(r.clearance_s, r.clearance, lw=0.9, color=COLORS[m], label=METHOD_LABELS[m])
    ax_c.set_title(f"route {route}: distance to the nearest trunk")
    ax_c.set_xlabel("arc length s [m]")
    ax_c.set_ylabel("clearance [m]")
    ax_c.grid(alpha=0.3)
    ax_c.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_plots(report: Report, out_dir: str | Path) -> list[Path]:
    """Writes every figure of a report into ``out_dir``; returns the files written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, scene in report.scenes.items():
        p = out / f"scene_{name}.png"
        scene_figure(scene, report.runs[name], p)
        written.append(p)
        p = out / f"clearance_{name}.png"
        clearance_figure(scene, report.runs[name], p)
        written.append(p)
    if sum(1 for n in report.scenes if n.startswith(("paper", "density"))) > 1:
        p = out / "error_vs_density.png"
        density_figure(report, p)
        written.append(p)
    first = next(iter(report.scenes))
    p = out / f"fig5_{first}.png"
    fig5(report.scenes[first], report.runs[first], p)
    written.append(p)
    return written
