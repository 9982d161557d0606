#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds agronav's libFuzzer targets (clang, ASan + UBSan, -Werror) and runs them.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
# First every target reads every file of the regression corpus (tests/fuzz/corpus/regressions)
# once; then each target fuzzes for SECONDS (default 60; 0 runs the regression corpus only) from
# seeds made of the shared real data (../shared/data) and of files agronav and PCL write, with
# -rss_limit_mb=1024. Crashers go to $BUILD/crashes/TARGET/: add each to the regression corpus
# (tests/fuzz/corpus/regressions/TARGET/). A summary line per target gives the executions, the
# time, the peak RSS and the crashes found.
# Environment: AGRONAV_FUZZ_BUILD_DIR (default ./build-fuzz), AGRONAV_DATA (default ../shared/data),
# AGRONAV_FUZZ_JOBS (parallel fuzz processes, default 1), AGRONAV_FUZZ_RSS_MB (libFuzzer's
# -rss_limit_mb, default 1024; a single allocation beyond 1024 MB always fails the run:
# -malloc_limit_mb), AGRONAV_FUZZ_RUNS (stop a target after
# this many executions, summed over its processes, if that comes before SECONDS), AGRONAV_PLAN
# (an agronav_plan to make the seed map with, e.g. build/agronav_plan; by default one is built
# here with the fuzz targets, which takes about as long again as the targets themselves),
# AGRONAV_FUZZ_RSS_CHECK=1 (after fuzzing, run every corpus input once in one process without
# ASan's quarantine and print its peak RSS, a bound on what any one input takes; needs GNU
# time), AGRONAV_FUZZ_CTEST=1 (build the GoogleTest suites in the same clang ASan + UBSan build
# and run ctest before fuzzing: CI's sanitizer and clang step).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
BUILD=${AGRONAV_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
DATA=${AGRONAV_DATA:-$ROOT/../shared/data}
REG=$ROOT/tests/fuzz/corpus/regressions
FZ=$BUILD/tests/fuzz  # the fuzz executables
SECONDS_EACH=${1:-60}
shift || true
TARGETS=("$@")
if ((${#TARGETS[@]} == 0)); then
  TARGETS=(fuzz_pcd fuzz_ply fuzz_nav2 fuzz_mapdir fuzz_tree_csv fuzz_geojson fuzz_config fuzz_tmap)
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# allocator_release_to_os_interval_ms: ASan hands freed memory back to the system once a second;
# without it a long run's RSS creeps past -rss_limit_mb from memory no input holds any more.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1:allocator_release_to_os_interval_ms=1000}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
CTEST=${AGRONAV_FUZZ_CTEST:-0}
PLAN=${AGRONAV_PLAN:-}
testing=OFF; cli=OFF
[ "$CTEST" = 1 ] && testing=ON
[ -n "$PLAN" ] || cli=ON
# -O1 and line tables only, as the sanitizers' authors advise: it halves the build against -O2 -g
# and keeps the stack traces of a finding readable.
opt="-O1 -gline-tables-only -DNDEBUG"
echo "== building the fuzz targets in $BUILD"
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$opt" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
  -DAGRONAV_FUZZ=ON -DAGRONAV_WERROR=ON -DBUILD_SHARED_LIBS=OFF -DBUILD_TESTING=$testing \
  -DAGRONAV_BUILD_CLI=$cli -Wno-dev >/dev/null
[ -n "$PLAN" ] || PLAN=$BUILD/agronav_plan
if [ "$CTEST" = 1 ]; then
  # The same instrumented build runs the GoogleTest suites first: CI's sanitizer and clang step.
  cmake --build "$BUILD"
  echo "== ctest in $BUILD (clang, ASan + UBSan)"
  t0=$(date +%s)
  ctest --test-dir "$BUILD" --output-on-failure -j 2
  echo "== ctest took $(($(date +%s) - t0)) s"
else
  build_targets=(fuzz_make_seeds "${TARGETS[@]}")
  [ "$cli" = OFF ] || build_targets+=(agronav_plan)
  cmake --build "$BUILD" --target "${build_targets[@]}"
fi

WORK=$BUILD/fuzz-work
rm -rf "$WORK"
mkdir -p "$WORK"

# ---- seeds and regression inputs, one directory per target ------------------------------------
seeds() { mkdir -p "$BUILD/seeds/$1" && echo "$BUILD/seeds/$1"; }
make_inputs() {
  rm -rf "$BUILD/seeds" "$WORK/reg"
  mkdir -p "$WORK/reg"
  local s m
  m=$WORK/map
  printf 'x,y,radius\n' >"$WORK/trees.csv"
  for r in 0 1 2; do for i in 0 1 2 3 4; do printf '%d,%d,0.1\n' $((2 * i)) $((4 * r)); done; done >>"$WORK/trees.csv"
  # The map fuzz_mapdir saves for itself (tests/fuzz/fuzz_mapdir.cpp), so its seeds fit it.
  printf 'grid:\n  resolution_m: 0.2\ngraph:\n  l_max_m: 2.0\n' >"$WORK/coarse.yaml"
  "$PLAN" map "$WORK/trees.csv" --config "$WORK/coarse.yaml" -o "$m" -q >/dev/null
  "$FZ/fuzz_make_seeds" "$WORK"

  s=$(seeds fuzz_pcd)
  cp "$WORK"/*.pcd "$DATA/lfuji_vlp16/frame_0000.pcd" "$s/"
  s=$(seeds fuzz_ply)
  cp "$WORK"/*.ply "$s/"
  s=$(seeds fuzz_tree_csv)
  cp "$WORK/trees.csv" "$m/trunks.csv" "$DATA/jojo_vineyard/jojo_rows_enu.csv" "$s/"
  s=$(seeds fuzz_geojson)
  cp "$m/graph.geojson" "$m/planning_graph.geojson" "$m/rows.geojson" "$s/"
  head -c 60000 "$DATA/jojo_vineyard/jojo.geojson" >"$s/jojo_head.geojson"
  s=$(seeds fuzz_tmap)
  cp "$DATA"/polytunnel_maps/*.tmap "$s/"
  s=$(seeds fuzz_config)
  cp "$m/agronav.yaml" "$ROOT"/examples/configs/*.yaml "$WORK/coarse.yaml" "$s/"
  "$PLAN" dump-config >"$s/defaults.yaml"
  s=$(seeds fuzz_nav2)
  nav2_input "$m/map.yaml" "$m/map.pgm" >"$s/agronav_map"
  for y in "$DATA"/polytunnel_maps/*.yaml; do
    python3 - "$y" "${y%.yaml}.pgm" >"$s/$(basename "${y%.yaml}")" <<'PY'
import sys
# The YAML, and a 64 x 64 crop of the PGM (a whole map is megabytes).
yaml, pgm = open(sys.argv[1], "rb").read(), open(sys.argv[2], "rb").read()
fields, at = [], 0
while len(fields) < 4:  # magic, width, height, maxval; '#' starts a comment line
    while pgm[at:at + 1].isspace():
        at += 1
    if pgm[at:at + 1] == b"#":
        at = pgm.index(b"\n", at) + 1
        continue
    end = at
    while not pgm[end:end + 1].isspace():
        end += 1
    fields.append(pgm[at:end])
    at = end
body = pgm[at + 1:]
w, h = int(fields[1]), int(fields[2])
rows = [body[r * w + w // 2: r * w + w // 2 + 64] for r in range(h // 2, h // 2 + 64)]
sys.stdout.buffer.write(yaml + b"\n---image---\n" + b"P5\n64 64\n255\n" + b"".join(rows))
PY
  done
  # PNG maps of several colour types (gray, gray + alpha, palette with tRNS, 16-bit RGB, Adam7)
  python3 - "$s" "$m/map.yaml" <<'PY'
import struct, sys, zlib
out, yaml = sys.argv[1], open(sys.argv[2], "rb").read().replace(b"map.pgm", b"map.png")
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
def png(name, depth, ctype, row, extra=b"", interlace=0, rows=8):
    # 8 x 8 pixels; an Adam7 image of 1-byte rows has 15 rows in its seven passes
    ihdr = struct.pack(">IIBBBBB", 8, 8, depth, ctype, 0, 0, interlace)
    idat = zlib.compress(b"".join(b"\0" + row for _ in range(rows)))
    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra + chunk(b"IDAT", idat)
            + chunk(b"IEND", b""))
    open(f"{out}/png_{name}", "wb").write(yaml + b"\n---image---\n" + data)
png("gray8", 8, 0, bytes(range(0, 256, 32)))
png("gray_alpha", 8, 4, bytes([0, 255, 254, 128] * 4))
plte = chunk(b"PLTE", bytes([0, 0, 0, 254, 254, 254, 205, 205, 205, 9, 99, 199]))
png("palette_trns", 2, 3, bytes([0x1b, 0xe4]), plte + chunk(b"tRNS", bytes([255, 255, 0])))
png("rgb16", 16, 2, bytes(range(48)))
png("gray1_adam7", 1, 0, bytes([0xa5]), interlace=1, rows=15)
PY
  s=$(seeds fuzz_mapdir)
  local k=0
  for f in map.yaml map.pgm costmap.pgm trunks.csv rows.geojson graph.geojson agronav.yaml planning_graph.geojson; do
    { printf "\\x$(printf %02x $k)"; cat "$m/$f"; } >"$s/$f"
    k=$((k + 1))
  done

  # The regression corpus in each target's input form.
  mkdir -p "$WORK/reg/"{fuzz_pcd,fuzz_ply,fuzz_tree_csv,fuzz_geojson,fuzz_config,fuzz_nav2,fuzz_mapdir,fuzz_tmap}
  cp "$REG"/cloud/*.pcd "$WORK/reg/fuzz_pcd/"
  cp "$REG"/cloud/*.ply "$WORK/reg/fuzz_ply/"
  cp "$REG"/trees/* "$WORK/reg/fuzz_tree_csv/"
  cp "$REG"/lines/* "$WORK/reg/fuzz_geojson/"
  cp "$REG"/config/* "$WORK/reg/fuzz_config/"
  cp "$REG"/tmap/* "$WORK/reg/fuzz_tmap/"
  for d in "$REG"/nav2/*/; do
    img=$(find "$d" -name 'map.p*' | head -1)
    nav2_input "$d/map.yaml" "$img" >"$WORK/reg/fuzz_nav2/$(basename "$d")"
  done
  for d in "$REG"/mapdir/*/; do
    for f in "$d"*; do
      k=0
      for g in map.yaml map.pgm costmap.pgm trunks.csv rows.geojson graph.geojson agronav.yaml planning_graph.geojson; do
        [ "$(basename "$f")" = "$g" ] && break
        k=$((k + 1))
      done
      { printf "\\x$(printf %02x $k)"; cat "$f"; } >"$WORK/reg/fuzz_mapdir/$(basename "$d")_$(basename "$f")"
    done
  done
  for t in "${TARGETS[@]}"; do
    if [ -d "$REG/$t" ]; then cp "$REG/$t"/* "$WORK/reg/$t/" 2>/dev/null || true; fi
  done
}

nav2_input() {  # YAML, then the image (when there is one) after the separator line
  cat "$1"
  if [ -n "${2:-}" ] && [ -f "$2" ]; then printf '\n---image---\n'; cat "$2"; fi
}

make_inputs

status=0
touch "$WORK/start"  # crashers of this run only are counted
printf '%-14s %10s %12s %8s %9s %8s %8s\n' target regressions executions seconds exec/s peak_MB \
  crashes >"$WORK/summary"
for t in "${TARGETS[@]}"; do
  mkdir -p "$BUILD/crashes/$t" "$BUILD/corpus/$t"
  nreg=$(find "$WORK/reg/$t" -type f | wc -l)
  echo "== $t: $nreg regression inputs"
  if ! find "$WORK/reg/$t" -type f -print0 | xargs -0 -r "$FZ/$t" -rss_limit_mb=1024 \
      -timeout=30 >"$WORK/$t.regressions.log" 2>&1; then
    echo "!! $t failed on a regression input:"; tail -30 "$WORK/$t.regressions.log"; status=1
  fi
  execs=0; speed=0; rss=0; took=0
  jobs=${AGRONAV_FUZZ_JOBS:-1}
  runs=()
  [ -z "${AGRONAV_FUZZ_RUNS:-}" ] || runs=(-runs=$(((AGRONAV_FUZZ_RUNS + jobs - 1) / jobs)))
  if ((SECONDS_EACH > 0)); then
    echo "== $t: fuzzing for ${SECONDS_EACH}s${runs:+ or ${AGRONAV_FUZZ_RUNS} executions}"
    t0=$(date +%s)
    "$FZ/$t" "$BUILD/corpus/$t" "$BUILD/seeds/$t" -max_total_time="$SECONDS_EACH" "${runs[@]}" \
      -rss_limit_mb="${AGRONAV_FUZZ_RSS_MB:-1024}" -malloc_limit_mb=1024 -timeout=10 \
      -max_len=8192 -print_final_stats=1 \
      -artifact_prefix="$BUILD/crashes/$t/" -jobs="$jobs" -workers="$jobs" >"$WORK/$t.log" 2>&1 || true
    took=$(($(date +%s) - t0))
    # With -jobs, each process writes fuzz-N.log, and the main log may repeat the last one's
    # statistics: count the per-process logs when there are any.
    logs=(fuzz-*.log)
    [ -f "${logs[0]}" ] || logs=("$WORK/$t.log")
    for log in "${logs[@]}"; do [ -f "$log" ] || continue
      e=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
      r=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
      execs=$((execs + ${e:-0})); ((${r:-0} > rss)) && rss=${r:-0}
    done
    rm -f fuzz-*.log
    speed=$((execs / (took > 0 ? took : 1)))
  fi
  if [ -n "${AGRONAV_FUZZ_RSS_CHECK:-}" ]; then
    # Every input of the corpus (and every crasher) once, in one process without ASan's
    # quarantine: an input's allocations are all live in that process at some point beside what
    # the process already holds, so its peak RSS bounds the peak of any one input alone. (One
    # process per input took 0.45 s each, 50 minutes for fuzz_mapdir's 6,800 files.)
    mapfile -d '' inputs < <(find "$BUILD/corpus/$t" "$BUILD/crashes/$t" -type f -print0)
    kb=0
    if ((${#inputs[@]} > 0)); then
      kb=$(ASAN_OPTIONS="$ASAN_OPTIONS:quarantine_size_mb=0" /usr/bin/time -f %M \
        "$FZ/$t" -rss_limit_mb=0 "${inputs[@]}" 2>&1 >/dev/null | tail -1)
    fi
    echo "== $t: ${#inputs[@]} corpus inputs in one process, without ASan's quarantine: peak RSS" \
      "$((kb / 1024)) MB (a bound on any one input alone)"
  fi
  crashes=$(find "$BUILD/crashes/$t" -type f -newer "$WORK/start" | wc -l)
  ((crashes == 0)) || { status=1; echo "!! $t: crashers in $BUILD/crashes/$t"; }
  printf '%-14s %10d %12d %8d %9d %8d %8d\n' "$t" "$nreg" "$execs" "$took" "$speed" "$rss" "$crashes" \
    >>"$WORK/summary"
done
cat "$WORK/summary"
exit $status
