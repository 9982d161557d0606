# SPDX-License-Identifier: Apache-2.0
"""Random orchards from tree positions, and the check of a map built from them.

Tooling for the row and graph sweep (``benchmarks/orchard_sweep.py`` and its small version in the
test suite): layouts are drawn here, every algorithm runs in agronav's C++ core through
:func:`agronav.build_map_from_trees`.

A layout has one or two blocks. A block has 2–20 rows of 5–60 tree places, rows 2.5–6 m apart,
trees 1–4 m apart along the row (at most 0.8 of the row spacing: trees that stand farther apart
along a row than the rows themselves leave no row direction to find from positions alone), a
density of 0.3–1.0 (the share of places that hold a tree; runs of missing trees are capped at 4
and every row keeps at least 4 trees), any heading; a quarter of the blocks are curved
(concentric arcs, at most 60° of turn). A second block stands beside the first across a lane of
2–4 row spacings, or behind it along the rows across a headland. Trees carry 5 cm of position
noise.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

import agronav


@dataclasses.dataclass
class Block:
    """One block of a layout: its rows as arrays of tree positions (M, 2) [m]."""

    rows: list[np.ndarray]
    spacing_m: float
    tree_spacing_m: float
    density: float
    curved: bool


@dataclasses.dataclass
class Layout:
    """A random orchard: its blocks, and every tree as an (N, 2) array [m]."""

    seed: int
    blocks: list[Block]

    @property
    def trees(self) -> np.ndarray:
        return np.vstack([r for b in self.blocks for r in b.rows])

    @property
    def true_rows(self) -> int:
        return sum(len(b.rows) for b in self.blocks)

    @property
    def true_corridors(self) -> int:
        return sum(len(b.rows) - 1 for b in self.blocks)

    def describe(self) -> str:
        parts = []
        for b in self.blocks:
            parts.append(
                f"{len(b.rows)} rows x {max(len(r) for r in b.rows)} trees, rows "
                f"{b.spacing_m:.2f} m, trees {b.tree_spacing_m:.2f} m, density {b.density:.2f}"
                + (", curved" if b.curved else "")
            )
        return f"seed {self.seed}: " + " | ".join(parts)


def _present(rng: np.random.Generator, n: int, density: float) -> np.ndarray:
    """Which of n tree places hold a tree: at most 4 missing in a row, at least 4 trees."""
    while True:
        keep = rng.random(n) < density
        run = 0
        for k in range(n):
            run = 0 if keep[k] else run + 1
            if run > 4:
                keep[k] = True
                run = 0
        if keep.sum() >= 4:
            return keep


def _block(
    rng: np.random.Generator, origin: np.ndarray, heading: float, n_rows: int, n_trees: int,
    spacing: float, tree_spacing: float, density: float, curved: bool, noise_m: float,
) -> Block:
    u = np.array([math.cos(heading), math.sin(heading)])
    v = np.array([-u[1], u[0]])
    length = (n_trees - 1) * tree_spacing
    radius = 0.0
    if curved:
        # Concentric arcs: at most 60 deg of turn over the innermost row, bending either way.
        width = (n_rows - 1) * spacing
        radius = max(length / (math.pi / 3.0), 25.0, 2.0 * width) * rng.uniform(1.0, 3.0)
        radius *= rng.choice([-1.0, 1.0])
    rows = []
    for i in range(n_rows):
        keep = _present(rng, n_trees, density)
        s = np.arange(n_trees) * tree_spacing
        off = i * spacing
        x: np.ndarray
        y: np.ndarray
        if curved:
            # A circle centred at (0, radius) in the block frame; row i at radius rr.
            ang = s / abs(radius)
            rr = abs(radius - off)
            sign = 1.0 if radius > 0 else -1.0
            x = rr * np.sin(ang)
            y = sign * (abs(radius) - rr * np.cos(ang))
        else:
            x = s
            y = np.full_like(s, off)
        pts = origin + np.outer(x, u) + np.outer(y, v)
        pts = pts + rng.normal(0.0, noise_m, pts.shape)
        rows.append(pts[keep])
    return Block(rows, spacing, tree_spacing, density, curved)


def random_layout(seed: int, noise_m: float = 0.05) -> Layout:
    """A random orchard of one or two blocks (see the module's description)."""
    rng = np.random.default_rng(seed)
    heading = rng.uniform(0.0, math.pi)
    u = np.array([math.cos(heading), math.sin(heading)])
    v = np.array([-u[1], u[0]])

    def draw() -> dict[str, Any]:
        spacing = rng.uniform(2.5, 6.0)
        return dict(
            n_rows=int(rng.integers(2, 21)),
            n_trees=int(rng.integers(5, 61)),
            spacing=spacing,
            tree_spacing=rng.uniform(1.0, min(4.0, 0.8 * spacing)),
            density=rng.uniform(0.3, 1.0),
            curved=bool(rng.random() < 0.25),
        )

    origin = rng.uniform(-50.0, 50.0, 2)
    first = draw()
    blocks = [_block(rng, origin, heading, noise_m=noise_m, **first)]
    if rng.random() < 0.25:
        second = draw()
        second["curved"] = False
        if rng.random() < 0.5:  # beside: across a lane of 2-4 row spacings
            lane = rng.uniform(2.0, 4.0) * max(first["spacing"], second["spacing"])
            across = (first["n_rows"] - 1) * first["spacing"] + lane
            along = rng.uniform(-0.3, 0.3) * (first["n_trees"] - 1) * first["tree_spacing"]
        else:  # behind: along the rows, across a headland wider than 4 missing trees
            first["curved"] = False
            blocks = [_block(rng, origin, heading, noise_m=noise_m, **first)]
            gap = 25.0 + rng.uniform(0.0, 10.0)
            along = (first["n_trees"] - 1) * first["tree_spacing"] + gap
            across = rng.uniform(-0.5, 0.5) * first["spacing"]
        o2 = origin + along * u + across * v
        blocks.append(_block(rng, o2, heading, noise_m=noise_m, **second))
    return Layout(seed, blocks)


def _crossings(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> int:
    """How many segments p1-p2 (E, 2) cross some segment q1-q2 (S, 2)."""
    if len(p1) == 0 or len(q1) == 0:
        return 0

    def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]

    hits = 0
    for k in range(0, len(p1), 256):
        a, b = p1[k:k + 256, None, :], p2[k:k + 256, None, :]
        r, s = b - a, (q2 - q1)[None, :, :]
        den = cross(r, s)
        qp = q1[None, :, :] - a
        with np.errstate(divide="ignore", invalid="ignore"):
            t = cross(qp, s) / den
            w = cross(qp, r) / den
        hit = (np.abs(den) > 1e-12) & (t >= 0) & (t <= 1) & (w >= 0) & (w <= 1)
        hits += int(np.count_nonzero(hit.any(axis=1)))
    return hits


def check_build(layout: Layout, config: agronav.MapConfig | None = None) -> dict[str, Any]:
    """Builds the map of a layout and compares it with the truth.

    Returns a dict with ``ok`` and, when not ok, ``why``: rows or corridors found against the
    truth, a block whose corridors fall into several graph components, a lateral (headland) edge
    that crosses a true row, or the build's error message; and the map report's ``warnings``
    (what a user without the truth is told).
    """
    cfg = config or agronav.MapConfig()
    out: dict[str, Any] = {"seed": layout.seed, "layout": layout.describe()}
    try:
        m = agronav.build_map_from_trees(layout.trees, cfg)
    except ValueError as e:
        out.update(ok=False, why=f"build failed: {e}")
        return out
    why = []
    rows, corr = len(m.rows), len(m.graph.corridors)
    out.update(rows=rows, corridors=corr, components=m.report.components,
               warnings=list(m.report.warnings))
    if rows != layout.true_rows:
        why.append(f"rows {rows} of {layout.true_rows}")
    if corr != layout.true_corridors:
        why.append(f"corridors {corr} of {layout.true_corridors}")
    g = m.graph
    nodes = np.asarray(g.nodes)
    comp_of = np.empty(len(nodes), dtype=int)
    for k, comp in enumerate(g.components()):
        comp_of[np.asarray(comp)] = k
    # Each corridor belongs to the block of the tree nearest to its centerline's middle.
    block_trees = [np.vstack(b.rows) for b in layout.blocks]
    comps_of_block: list[set[int]] = [set() for _ in layout.blocks]
    for cor in g.corridors:
        line = np.asarray(cor.centerline)
        mid = line[len(line) // 2]
        b = int(np.argmin([np.min(np.linalg.norm(t - mid, axis=1)) for t in block_trees]))
        comps_of_block[b].add(int(comp_of[cor.nodes[0]]))
    for b, comps in enumerate(comps_of_block):
        if len(comps) > 1:
            why.append(f"block {b} in {len(comps)} components")
    edges = np.asarray(g.edges)
    lateral = edges[np.asarray(g.edge_lateral, dtype=bool)]
    segs = [(r[:-1], r[1:]) for blk in layout.blocks for r in blk.rows]
    q1 = np.vstack([a for a, _ in segs])
    q2 = np.vstack([b for _, b in segs])
    crossings = _crossings(nodes[lateral[:, 0]], nodes[lateral[:, 1]], q1, q2)
    if crossings:
        why.append(f"{crossings} lateral edge pieces cross a true row")
    out.update(ok=not why, why="; ".join(why))
    return out


def sweep_config() -> agronav.MapConfig:
    """The default config with a 0.2 m grid: the sweep checks rows and graph, not occupancy."""
    cfg = agronav.MapConfig()
    cfg.grid.resolution_m = 0.2
    return cfg
