#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Sets agronav up on Debian 12 as root, from nothing: the Debian packages, the C++ build and its
# install prefix, a Python venv with the agronav package, then runs `agronav_plan demo`.
# Environment: AGRONAV_PREFIX (install prefix, default ./install), AGRONAV_BUILD_DIR (default
# ./build), AGRONAV_WERROR=ON to treat warnings as errors (CI).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
BUILD=${AGRONAV_BUILD_DIR:-$ROOT/build}
PREFIX=${AGRONAV_PREFIX:-$ROOT/install}
VENV=$ROOT/.venv

APT_PACKAGES=(
  build-essential cmake ninja-build pkg-config git python3 python3-venv python3-dev
  libeigen3-dev libpcl-dev libopencv-dev libpng-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libompl-dev
  libgtest-dev libgmock-dev
)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "== installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

echo "== building the C++ library, CLI and tests in $BUILD"
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DAGRONAV_WERROR="${AGRONAV_WERROR:-OFF}" -DCMAKE_INSTALL_PREFIX="$PREFIX"
cmake --build "$BUILD"
cmake --install "$BUILD" >/dev/null
echo "== installed into $PREFIX (agronav_plan in $PREFIX/bin)"

echo "== installing the Python package into $VENV"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --disable-pip-version-check "$ROOT[test,plots]" ruff

echo "== agronav_plan demo"
"$PREFIX/bin/agronav_plan" demo -o "$ROOT/out/demo"
