# SPDX-License-Identifier: Apache-2.0
"""Property sweep of the planner over random orchards and random queries.

Each orchard is a random tree layout (rows, trees per row, row and tree spacing, heading,
density, position noise) whose true row lines are known here; its map is built by
``build_map_from_trees`` (the library's row fitting, graph and cost map). Each query has a
random start, goal (random yaws) and zero to two random via points anywhere on the map. Counted
over every result:

- results without a status message;
- row crossings: path segments crossing a true row line (from its first tree's centre to its
  last's);
- paths that touch a lethal (254) cell of the map's cost map;
- paths with an unreported reversal: more places where consecutive steps point more than 90°
  apart than ``cusps`` says.

    python benchmarks/query_properties.py [--orchards 200] [--queries 10] [--seed 1]

Exits 1 when any count other than the refusals is non-zero.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass, field

import numpy as np

import agronav


@dataclass
class Counts:
    queries: int = 0
    ok: int = 0
    statuses: dict[str, int] = field(default_factory=dict)
    silent: int = 0
    crossings: int = 0
    lethal: int = 0
    unreported_cusps: int = 0
    cusps: int = 0
    warned: int = 0
    maps_refused: int = 0

    def failures(self) -> int:
        return self.silent + self.crossings + self.lethal + self.unreported_cusps


def random_layout(rng: np.random.Generator):
    """Trees (N, 3) and the true row lines [(a, b), ...] of one random block."""
    rows = int(rng.integers(3, 9))
    trees = int(rng.integers(8, 25))
    row_sp = rng.uniform(3.2, 4.8)
    tree_sp = rng.uniform(1.5, 3.0)
    heading = rng.uniform(-np.pi / 2, np.pi / 2)
    density = rng.uniform(0.75, 1.0)
    noise = rng.uniform(0.0, 0.04)
    u = np.array([np.cos(heading), np.sin(heading)])
    v = np.array([-u[1], u[0]])
    origin = rng.uniform(-20, 20, 2)
    pts, lines = [], []
    for r in range(rows):
        kept = [t for t in range(trees) if t in (0, trees - 1) or rng.random() < density]
        for t in kept:
            p = origin + u * t * tree_sp + v * r * row_sp + rng.normal(0, noise, 2)
            pts.append([p[0], p[1], rng.uniform(0.08, 0.14)])
        # From the first tree's centre to the last's, as placed (with the noise): a path round
        # the end of the row outside its end tree does not cross it.
        lines.append((np.array(pts[-len(kept)][:2]), np.array(pts[-1][:2])))
    return np.array(pts), lines


def crossings(path: np.ndarray, lines) -> int:
    """Path segments crossing one of the row lines."""
    p1, p2 = path[:-1, :2], path[1:, :2]
    n = 0
    for a, b in lines:
        def side(q, s, t):
            return (t[..., 0] - s[..., 0]) * (q[..., 1] - s[..., 1]) - (t[..., 1] - s[..., 1]) * (
                q[..., 0] - s[..., 0]
            )

        a_, b_ = np.broadcast_to(a, p1.shape), np.broadcast_to(b, p1.shape)
        d1, d2 = side(p1, a_, b_), side(p2, a_, b_)
        d3, d4 = side(a_, p1, p2), side(b_, p1, p2)
        n += int(np.count_nonzero(((d1 > 0) != (d2 > 0)) & ((d3 > 0) != (d4 > 0))))
    return n


def touches_lethal(path: np.ndarray, cost: np.ndarray, geo) -> bool:
    """Any cell of a pose, or of a point between two poses, lethal (254)."""
    mids = 0.5 * (path[:-1, :2] + path[1:, :2])
    pts = np.vstack([path[:, :2], mids])
    col = np.floor((pts[:, 0] - geo.origin_x_m) / geo.resolution_m).astype(int)
    row = np.floor((pts[:, 1] - geo.origin_y_m) / geo.resolution_m).astype(int)
    inside = (col >= 0) & (row >= 0) & (col < geo.width) & (row < geo.height)
    if not inside.all():
        return True
    return bool(np.any(cost[row, col] == 254))


def reversals(path: np.ndarray) -> int:
    """Places where consecutive steps point more than 90° apart (one per 0.5 m)."""
    d = np.diff(path[:, :2], axis=0)
    flips = np.nonzero(np.einsum("ij,ij->i", d[:-1], d[1:]) < 0)[0] + 1
    n, last = 0, None
    for i in flips:
        if last is None or np.linalg.norm(path[i, :2] - path[last, :2]) > 0.5:
            n += 1
            last = i
    return n


def sweep(orchards: int, queries: int, seed: int) -> Counts:
    rng = np.random.default_rng(seed)
    c = Counts()
    for _ in range(orchards):
        trees, lines = random_layout(rng)
        try:
            m = agronav.build_map_from_trees(trees)
        except ValueError:
            c.maps_refused += 1
            continue
        planner = agronav.Planner(m)
        geo = m.cost.geometry
        cost = m.cost.data
        lo = np.array([geo.origin_x_m, geo.origin_y_m])
        size = np.array([geo.width, geo.height]) * geo.resolution_m

        def pose(lo: np.ndarray = lo, size: np.ndarray = size) -> tuple[float, float, float]:
            x, y = lo + rng.random(2) * size
            return (float(x), float(y), float(rng.uniform(-np.pi, np.pi)))

        for _ in range(queries):
            via = [pose()[:2] for _ in range(int(rng.integers(0, 3)))]
            r = planner.plan(pose(), pose(), np.array(via).reshape(-1, 2))
            c.queries += 1
            c.statuses[r.status.name] = c.statuses.get(r.status.name, 0) + 1
            c.silent += 0 if r.message else 1
            if not r.ok:
                continue
            c.ok += 1
            c.cusps += r.cusps
            c.warned += 1 if r.warnings else 0
            c.crossings += crossings(r.poses, lines)
            c.lethal += 1 if touches_lethal(r.poses, cost, geo) else 0
            c.unreported_cusps += 1 if reversals(r.poses) > r.cusps else 0
    return c


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orchards", type=int, default=200)
    ap.add_argument("--queries", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    t0 = time.perf_counter()
    c = sweep(a.orchards, a.queries, a.seed)
    print(f"{a.orchards} orchards x {a.queries} queries = {c.queries} queries "
          f"({time.perf_counter() - t0:.1f} s)")
    print(f"layouts the map build refused: {c.maps_refused}")
    print("statuses:", ", ".join(f"{k} {v}" for k, v in sorted(c.statuses.items())))
    print(f"paths: {c.ok}, with warnings {c.warned}, cusps reported {c.cusps}")
    print(f"without a message: {c.silent}")
    print(f"row crossings: {c.crossings}")
    print(f"paths touching a lethal cell: {c.lethal}")
    print(f"paths with an unreported reversal: {c.unreported_cusps}")
    return 1 if c.failures() else 0


if __name__ == "__main__":
    sys.exit(main())
