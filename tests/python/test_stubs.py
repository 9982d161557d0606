# SPDX-License-Identifier: Apache-2.0
"""The committed typing stub of agronav._core is what pybind11-stubgen makes of the module."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_committed_stub_matches_the_module() -> None:
    r = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "stubgen.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout + r.stderr
