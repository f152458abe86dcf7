#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's "Benchmarks": builds what they need and prints their figures (docs/benchmarks.md).
#   tools/bench/run-benchmarks.sh [BUILD_DIR]      (default: build, the default preset's directory)
# Environment: DR_BENCH_ROWS (replay trace rows, default 360000: an hour at 100 Hz), DR_BENCH_SAMPLES (AVR trace
# samples, default 20000).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build "$build" -j "$jobs" --target drtool bench_replay bench_metadata
avr_ok=1
cmake --build "$build" -j "$jobs" --target bench_avr_cycles || avr_ok=0

echo "== machine"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') ($(nproc) cores)"
echo "os: $(uname -sr); $(g++ --version | head -1); $(avr-gcc --version 2>/dev/null | head -1 || echo 'avr-gcc missing')"

echo "== AVR cycles per pose update (ATmega1284P in simavr, avr-gcc -Os)"
if [ "$avr_ok" = 1 ]; then
  b="$build/tools/bench"
  "$b/bench_avr_cycles" "$b/bench_fixed.elf" "$b/bench_float.elf" \
    --samples "${DR_BENCH_SAMPLES:-20000}" --profile "$b/bench_fixed.elf.nm"
else
  echo "bench_avr_cycles could not be built (avr-gcc, avr-libc, libsimavr-dev: tools/ensure-deps.sh)" >&2
fi

echo "== host replay time"
"$build/tools/bench/bench_replay" "$build/tools/drtool" --rows "${DR_BENCH_ROWS:-360000}"

echo "== metadata lines: time per byte"
"$build/tools/bench/bench_metadata" "$build/tools/drtool"
[ "$avr_ok" = 1 ]
