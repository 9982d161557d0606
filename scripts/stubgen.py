#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes python/agronav/_core.pyi, the typing stub of the native module agronav._core.

The stub is pybind11-stubgen's output for the agronav._core that this Python imports (an
installed wheel, or a source tree with the built module linked into python/agronav/). It is
committed so that type checkers and editors see the native classes in a fresh clone, and
tests/python/test_stubs.py runs `scripts/stubgen.py --check` so that it cannot go stale: after a
change to bindings/, rebuild and run `scripts/stubgen.py` to update it.

Two edits follow typeshed's conventions where pybind11's signatures are narrower than Python's
data model: a bound `==`/`!=` takes any object (pybind11 returns NotImplemented for other types),
and the `__hash__ = None` of a class with `==` but no hash is marked as the intended override.

Usage: stubgen.py [--check]   (--check: compare instead of writing; exit 1 with a diff)
"""

from __future__ import annotations

import argparse
import difflib
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUB = ROOT / "python" / "agronav" / "_core.pyi"


# pybind11's `py::self == py::self` signature (not an enum's overloads), and the unhashable
# marker of such a class.
_COMPARISON = re.compile(
    r"(?<!@typing\.overload\n    )def __(eq|ne)__\(self, \w+: [\w.]+\) -> bool:"
)
_NO_HASH = re.compile(r"^(\s*__hash__: typing\.ClassVar\[None\] = None)$", re.MULTILINE)


def typeshed_conventions(text: str) -> str:
    """The two edits of the module docstring."""
    text = _COMPARISON.sub(r"def __\1__(self, other: object) -> bool:", text)
    return _NO_HASH.sub(r"\1  # type: ignore[assignment]", text)


def generate() -> str:
    """The stub text pybind11-stubgen writes for the importable agronav._core."""
    with tempfile.TemporaryDirectory() as out:
        cmd = [sys.executable, "-m", "pybind11_stubgen", "agronav._core", "-o", out, "--exit-code"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"pybind11-stubgen failed ({' '.join(cmd)}):\n{r.stdout}{r.stderr}")
        return typeshed_conventions((Path(out) / "agronav" / "_core.pyi").read_text())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    args = parser.parse_args(argv)
    text = generate()
    if not args.check:
        STUB.write_text(text)
        print(f"wrote {STUB.relative_to(ROOT)}")
        return 0
    committed = STUB.read_text() if STUB.exists() else ""
    if committed == text:
        return 0
    diff = difflib.unified_diff(
        committed.splitlines(keepends=True),
        text.splitlines(keepends=True),
        "python/agronav/_core.pyi (committed)",
        "python/agronav/_core.pyi (generated from agronav._core)",
    )
    sys.stdout.writelines(diff)
    print("\nthe committed stub is stale: rebuild agronav._core and run scripts/stubgen.py")
    return 1


if __name__ == "__main__":
    sys.exit(main())
