# SPDX-License-Identifier: Apache-2.0
"""Benchmarks of agronav that reproduce the AGRO-Nav paper: ``python -m agronav.bench table1``.

``table1`` runs the paper's two simulation settings (4.0 m × 2.5 m rows, tree density 1.0 and
0.7, six serpentine routes with via points, ten timing repetitions) for the four planners
(agronav, astar, thetastar, ransac), then a density sweep, curved rows and two blocks, and times
the PyPI peers (pyastar2d, tcod.path, pathplanning's Theta*; ``pip install agronav[peers]``) on
the same cost map. ``--plots DIR`` writes the figures (matplotlib), ``--markdown FILE`` the tables.
"""

from __future__ import annotations

from .table1 import METHODS, Report, Settings, run_table1

__all__ = ["METHODS", "Report", "Settings", "run_table1"]
