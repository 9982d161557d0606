# SPDX-License-Identifier: Apache-2.0
from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """The shared real data: $AGRONAV_DATA or ../shared/data beside the project."""
    return Path(os.environ.get("AGRONAV_DATA", ROOT.parent / "shared" / "data"))


@pytest.fixture
def real(data_dir: Path):
    """Return a path inside the real data, skipping (or failing in CI) when it is absent."""

    def get(rel: str) -> Path:
        p = data_dir / rel
        if not p.exists():
            if os.environ.get("AGRONAV_REQUIRE_DATA") == "1":
                pytest.fail(f"missing real data: {p}")
            pytest.skip(f"real data not found: {p}")
        return p

    return get
