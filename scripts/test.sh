#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs every test of agronav after scripts/setup.sh: GoogleTest (ctest), the symbol check of the
# robot library, pytest (including the check that the committed _core.pyi is current), ruff, mypy,
# and the standalone consumer in examples/ built against the install prefix.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
BUILD=${AGRONAV_BUILD_DIR:-$ROOT/build}
PREFIX=${AGRONAV_PREFIX:-$ROOT/install}
VENV=$ROOT/.venv

echo "== ctest"
ctest --test-dir "$BUILD" --output-on-failure -j 2

echo "== libagronav holds no simulator, metrics or baselines (they are in libagronav_eval)"
lib=$(find "$PREFIX" -name 'libagronav.so' | head -n 1)
[ -n "$lib" ] || { echo "libagronav.so not found under $PREFIX"; exit 1; }
if nm -C -D --defined-only "$lib" | grep -E 'simulate_orchard|orchard_preset|evaluate_path|ransac|plan_with|PlanMethod|PathMetrics'; then
  echo "error: $lib exports evaluation symbols (above)"
  exit 1
fi

echo "== pytest"
"$VENV/bin/python" -m pytest -q

echo "== ruff"
"$VENV/bin/ruff" check python tests benchmarks scripts

echo "== mypy (settings in pyproject.toml; the native module through python/agronav/_core.pyi)"
"$VENV/bin/mypy" python/agronav tests/python

echo "== examples/consumer against $PREFIX"
rm -rf "$BUILD/consumer"
cmake -S "$ROOT/examples/consumer" -B "$BUILD/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$PREFIX" >/dev/null
cmake --build "$BUILD/consumer" >/dev/null
"$BUILD/consumer/agronav_consumer"
echo "== all tests passed"
