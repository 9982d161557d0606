# SPDX-License-Identifier: Apache-2.0
"""SLAM-realism sweep: trunk detection on the ``slam`` presets and their cloud statistics.

    python benchmarks/slam_realism.py [--seeds 20] [--markdown FILE]

Sweeps the presets slam / slam_sparse / slam_half (tree density 1.0, 0.7, 0.5) x ground at 5, 8,
15 and 25 points per m^2 x seeds, and prints recall, precision, centre RMSE and detect time per
cell, then the clouds' statistics beside a real LIO-SAM apple block (the same as
``python -m agronav.bench slam``; the code is agronav.bench.slam).
"""

from __future__ import annotations

import sys

from agronav.bench.__main__ import main

if __name__ == "__main__":
    sys.exit(main(["slam", *sys.argv[1:]]))
