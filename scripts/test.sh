#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs every test of agronav after scripts/setup.sh: GoogleTest (ctest), pytest, ruff, and the
# standalone consumer in examples/ built against the install prefix.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
BUILD=${AGRONAV_BUILD_DIR:-$ROOT/build}
PREFIX=${AGRONAV_PREFIX:-$ROOT/install}
VENV=$ROOT/.venv

echo "== ctest"
ctest --test-dir "$BUILD" --output-on-failure -j 2

echo "== pytest"
"$VENV/bin/python" -m pytest -q

echo "== ruff"
"$VENV/bin/ruff" check python tests benchmarks

echo "== examples/consumer against $PREFIX"
rm -rf "$BUILD/consumer"
cmake -S "$ROOT/examples/consumer" -B "$BUILD/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$PREFIX" >/dev/null
cmake --build "$BUILD/consumer" >/dev/null
"$BUILD/consumer/agronav_consumer"
echo "== all tests passed"
