# SPDX-License-Identifier: Apache-2.0
"""The SLAM-realism sweep: trunk detection on clouds as LIO-SAM saves them.

For each ``slam`` preset (tree density 1.0, 0.7, 0.5) x ground density (points per m^2) x seed,
simulates the orchard, detects the trunks with the default settings and matches them one to one
with the truth (closest pairs first, within 0.3 m). Precision counts the detections in the
orchard (the trees' extent grown by 2 m); posts and corners of the far structures are poles,
counted apart ("poles outside", mean per seed). Prints one row per preset x ground density
(pooled recall and precision, the worst seed's, centre RMSE, median detect time) and the
cloud statistics of each preset beside the real map's figures (``agronav.cloud_stats``). Each
run also builds the whole map with the defaults (``agronav.build_map``): the seeds whose map
has the true number of rows, the largest unknown share inside the orchard, the median build
time.

The tables are lists of columns (:class:`Column`): a column added to ``SWEEP_COLUMNS`` (say, rows
found, unknown cells inside the orchard, map time) needs a name, a format and a function of the
:class:`Cell` of runs.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import agronav

PRESETS = ("slam", "slam_sparse", "slam_half")
GROUND_DENSITIES = (5.0, 8.0, 15.0, 25.0)
GATE_M = 0.3


def match(found: np.ndarray, trees: np.ndarray, gate: float = GATE_M) -> tuple[int, list[float]]:
    """One-to-one matching of found ``(M, >=2)`` to true ``(T, >=2)`` centres [m], closest
    pairs first, within ``gate``: the number of matches and their distances [m]."""
    if len(found) == 0 or len(trees) == 0:
        return 0, []
    d = np.linalg.norm(found[:, None, :2] - trees[None, :, :2], axis=2)
    pairs = sorted(zip(*np.nonzero(d <= gate)), key=lambda ij: d[ij])
    used_f: set[int] = set()
    used_t: set[int] = set()
    errs: list[float] = []
    for i, j in pairs:
        if i in used_f or j in used_t:
            continue
        used_f.add(int(i))
        used_t.add(int(j))
        errs.append(float(d[i, j]))
    return len(errs), errs


@dataclass
class Run:
    """One seed of one preset x ground density."""

    trees: int
    found: int
    errors: list[float]
    detect_ms: float
    stats: Any = None  # agronav.TrunkStats
    extra: dict[str, float] = field(default_factory=dict)  # room for more measurements

    @property
    def recall(self) -> float:
        return len(self.errors) / self.trees if self.trees else 1.0

    @property
    def precision(self) -> float:
        return len(self.errors) / self.found if self.found else 1.0


@dataclass
class Cell:
    """The runs of one preset x ground density."""

    preset: str
    density: float
    ground_per_m2: float
    runs: list[Run]

    def pooled(self, attr: str) -> float:
        matched = sum(len(r.errors) for r in self.runs)
        total = sum(getattr(r, attr) for r in self.runs)
        return matched / total if total else 1.0

    @property
    def rmse_m(self) -> float:
        errs = [e for r in self.runs for e in r.errors]
        return float(np.sqrt(np.mean(np.square(errs)))) if errs else 0.0


@dataclass(frozen=True)
class Column:
    name: str
    fmt: str
    value: Callable[[Cell], Any]


def _true_rows(c: Cell) -> str:
    """How many seeds' maps have the true number of rows, of all seeds."""
    ok = sum(r.extra["rows"] == r.extra["true_rows"] for r in c.runs)
    return f"{ok}/{len(c.runs)}"


SWEEP_COLUMNS: list[Column] = [
    Column("preset", "{}", lambda c: c.preset),
    Column("density", "{:.1f}", lambda c: c.density),
    Column("ground /m2", "{:.0f}", lambda c: c.ground_per_m2),
    Column("seeds", "{}", lambda c: len(c.runs)),
    Column("recall", "{:.3f}", lambda c: c.pooled("trees")),
    Column("min recall", "{:.3f}", lambda c: min(r.recall for r in c.runs)),
    Column("precision", "{:.3f}", lambda c: c.pooled("found")),
    Column("min precision", "{:.3f}", lambda c: min(r.precision for r in c.runs)),
    Column("RMSE [m]", "{:.3f}", lambda c: c.rmse_m),
    Column(
        "poles outside", "{:.1f}", lambda c: statistics.mean(r.extra["outside"] for r in c.runs)
    ),
    Column("detect [ms]", "{:.0f}", lambda c: statistics.median(r.detect_ms for r in c.runs)),
    Column("seeds with the true rows", "{}", lambda c: _true_rows(c)),
    Column(
        "unknown inside, max", "{:.2%}", lambda c: max(r.extra["unknown_inside"] for r in c.runs)
    ),
    Column("map [ms]", "{:.0f}", lambda c: statistics.median(r.extra["map_ms"] for r in c.runs)),
]

# (label, CloudStats attribute, format) of the realism table.
STATS_ROWS = [
    ("points per m2 (block + 5 m)", "points_per_m2", "{:.1f}"),
    ("ground points per m2", "ground_points_per_m2", "{:.1f}"),
    ("block cells without ground", "ground_empty_cell_fraction", "{:.2f}"),
    ("ground NN spacing, median [m]", "ground_nn_median_m", "{:.3f}"),
    ("band points within 0.3 m of a trunk, median", "band_points_median", "{:.0f}"),
    ("band points within 0.3 m of a trunk, min", "band_points_min", "{:.0f}"),
    ("band spread around centroid, rms [m]", "band_spread_rms_median_m", "{:.3f}"),
    ("centroid offset, median [m]", "centroid_offset_median_m", "{:.3f}"),
    ("centroid offset, p90 [m]", "centroid_offset_p90_m", "{:.3f}"),
    ("band points not trunk", "band_non_trunk_fraction", "{:.2f}"),
    ("0.8-2.0 m points within 1 m of a tree", "canopy_points_median", "{:.0f}"),
    ("bbox area / block area", "bbox_to_block", "{:.1f}"),
]


def run_one(
    preset: str, ground: float | None, seed: int, with_stats: bool = False
) -> tuple[agronav.OrchardSpec, Run, agronav.CloudStats | None]:
    spec = agronav.orchard_preset(preset)
    spec.seed = seed
    if ground is not None:
        spec.ground_points_per_m2 = ground
    orchard = agronav.simulate_orchard(spec)
    t0 = time.perf_counter()
    every, tstats = agronav.detect_trunks(orchard.cloud, return_stats=True)
    ms = 1e3 * (time.perf_counter() - t0)
    trees = orchard.truth.trees
    # Precision over the orchard (the trees' extent and 2 m): the far structures' posts and
    # corners are poles, not trees of the truth; they are counted apart.
    lo, hi = trees[:, :2].min(axis=0) - 2.0, trees[:, :2].max(axis=0) + 2.0
    found = every[np.all((every[:, :2] >= lo) & (every[:, :2] <= hi), axis=1)]
    _, errs = match(found, trees)
    # The whole map with the defaults: rows found, unknown inside the orchard, build time.
    t1 = time.perf_counter()
    m = agronav.build_map(orchard.cloud)
    map_ms = 1e3 * (time.perf_counter() - t1)
    extra = {
        "outside": len(every) - len(found),
        "rows": len(m.rows),
        "true_rows": len(orchard.truth.rows),
        "unknown_inside": m.report.unknown_inside,
        "map_ms": map_ms,
    }
    run = Run(len(trees), len(found), errs, ms, tstats, extra)
    cstats = agronav.cloud_stats(orchard.cloud, trees[:, :2]) if with_stats else None
    return spec, run, cstats


def markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def sweep_table(cells: Sequence[Cell], columns: Sequence[Column] = SWEEP_COLUMNS) -> str:
    rows = [[col.fmt.format(col.value(c)) for col in columns] for c in cells]
    return markdown([c.name for c in columns], rows)


def stats_table(per_preset: dict[str, list[Any]]) -> str:
    """Median of each figure over the seeds of each preset, beside the real map's."""
    ref = agronav.lio_sam_apple_reference()
    header = ["figure", "real map"]
    for p in per_preset:
        header += [p, "ratio"]
    rows = []
    for label, attr, fmt in STATS_ROWS:
        real = getattr(ref, attr)
        row = [label, fmt.format(real)]
        for stats in per_preset.values():
            v = statistics.median(getattr(s, attr) for s in stats)
            row += [fmt.format(v), f"{v / real:.2f}" if real else "-"]
        rows.append(row)
    return markdown(header, rows)


@dataclass
class Report:
    cells: list[Cell]
    stats: dict[str, list[Any]]
    seconds: float

    @property
    def markdown(self) -> str:
        return (
            "Trunk detection, default settings (matched within 0.3 m):\n\n"
            + sweep_table(self.cells)
            + "\n\nCloud statistics (median over seeds, preset ground density) against the real"
            " LIO-SAM apple block:\n\n"
            + stats_table(self.stats)
        )


def run_sweep(
    seeds: int = 20,
    presets: Sequence[str] = PRESETS,
    grounds: Sequence[float] = GROUND_DENSITIES,
    log: Callable[[str], None] = lambda s: None,
) -> Report:
    t0 = time.perf_counter()
    cells: list[Cell] = []
    stats: dict[str, list[Any]] = {}
    for preset in presets:
        density = agronav.orchard_preset(preset).density
        stats[preset] = [run_one(preset, None, s, True)[2] for s in range(1, seeds + 1)]
        for ground in grounds:
            runs = [run_one(preset, ground, s)[1] for s in range(1, seeds + 1)]
            cell = Cell(preset, density, ground, runs)
            cells.append(cell)
            log(
                f"{preset} ground {ground:g}: recall {cell.pooled('trees'):.3f}, precision "
                f"{cell.pooled('found'):.3f}, RMSE {cell.rmse_m:.3f} m"
            )
    return Report(cells, stats, time.perf_counter() - t0)
