#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CI's reliability steps, after scripts/test.sh (see .ci/run), each timed:
#   asan      (the default) one clang build with AddressSanitizer + UBSan, libFuzzer coverage and
#             -Werror (build-fuzz): the whole ctest suite, then scripts/fuzz.sh: every fuzz target
#             over the regression corpus, then 30 s each
#   sanitize  gcc with AddressSanitizer + UBSan and -Werror (build-asan): the whole ctest suite
#   clang     clang with -Werror, uninstrumented (build-clang): the whole ctest suite
#   fuzz      scripts/fuzz.sh alone (no ctest)
#
#   scripts/ci_extra.sh deps          install what the steps need (clang, libFuzzer, strace)
#   scripts/ci_extra.sh [STEP...]     run the steps (default: asan)
# Environment: AGRONAV_FUZZ_SECONDS (default 30). The Python module is not built here.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD

if [ "${1:-}" = deps ]; then
  need=()
  for p in clang libclang-rt-14-dev strace ccache; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
  done
  if ((${#need[@]})); then
    echo "== installing Debian packages: ${need[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
  fi
  exit 0
fi

STEPS=("$@")
((${#STEPS[@]})) || STEPS=(asan)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
common=(-G Ninja -DAGRONAV_WERROR=ON -DAGRONAV_BUILD_PYTHON=OFF "${launcher[@]}")
ubsan=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

step_sanitize() {
  # -O1, as ASan's authors advise, and no CLI (ctest runs only the GoogleTest suites): gcc's -O3
  # with ASan took most of this step's time.
  cmake -S "$ROOT" -B "$ROOT/build-asan" "${common[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O1 -DNDEBUG" \
    -DAGRONAV_BUILD_CLI=OFF -DAGRONAV_SANITIZE=ON >/dev/null
  cmake --build "$ROOT/build-asan"
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=$ubsan \
    ctest --test-dir "$ROOT/build-asan" --output-on-failure -j 2
}

step_clang() {
  cmake -S "$ROOT" -B "$ROOT/build-clang" "${common[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
  cmake --build "$ROOT/build-clang"
  ctest --test-dir "$ROOT/build-clang" --output-on-failure -j 2
}

step_fuzz() {
  # The seed map is made with the main build's agronav_plan (scripts/setup.sh) when there is one,
  # so that the fuzz build compiles only the library, the targets (and with asan the tests).
  local plan=${AGRONAV_BUILD_DIR:-$ROOT/build}/agronav_plan
  if [ -z "${AGRONAV_PLAN:-}" ] && [ -x "$plan" ]; then export AGRONAV_PLAN=$plan; fi
  bash "$ROOT/scripts/fuzz.sh" "${AGRONAV_FUZZ_SECONDS:-30}"
}

step_asan() {
  AGRONAV_FUZZ_CTEST=1 step_fuzz
}

summary=()
for s in "${STEPS[@]}"; do
  echo "== ci_extra: $s"
  t0=$(date +%s)
  "step_$s"
  summary+=("$(printf '%-9s %5d s' "$s" $(($(date +%s) - t0)))")
done
echo "== ci_extra step times"
printf '%s\n' "${summary[@]}"
