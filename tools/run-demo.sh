#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's demo command: the paper's Table II path (our reconstruction, tools/examples/table2_path.csv)
# end to end. Builds drtool, then runs the firmware itself (firmware/app, unchanged) on the simulated robot
# (drtool fw-sim: PS/2 mice at the bit level, the LCD model, virtual time), shows the LCD's final text,
# checks that the serial log replays bit for bit to the on-board pose, replays it through the core,
# evaluates it against the ground truth and plots it. Prints the final pose and error and where the SVGs are.
#
#   DEMO_SOURCE=simulate tools/run-demo.sh   the differential-drive model alone (drtool simulate), no firmware
#
#   tools/run-demo.sh            builds with the default preset (build/), output in build/demo/
#   DEMO_OUT=dir tools/run-demo.sh
#   DEMO_BUILD_DIR=dir tools/run-demo.sh   use (configure) that build directory instead of the preset's
#   DEMO_DRTOOL=path tools/run-demo.sh     use that drtool as it is: no package check, no build (CTest
#                                          tools_run_demo_* runs the demo this way, so CI runs it too)
#
# The trace comes from one step, make_trace, so that running the firmware itself on the simulated robot
# (the firmware issue) is one more case there; the replay, eval and plot steps do not change.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
if [ -n "${DEMO_DRTOOL:-}" ]; then
  build=$(dirname "$(dirname "$DEMO_DRTOOL")")
elif [ -n "${DEMO_BUILD_DIR:-}" ]; then
  tools/ensure-deps.sh
  build=$DEMO_BUILD_DIR
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$build" --target drtool -j "$jobs" >/dev/null
else
  tools/ensure-deps.sh
  build=build
  cmake --preset default >/dev/null
  cmake --build --preset default --target drtool -j "$jobs" >/dev/null
fi

drtool=${DEMO_DRTOOL:-$build/tools/drtool}
table=tools/examples/table2_path.csv
out=${DEMO_OUT:-$build/demo}
mkdir -p "$out"
trace=$out/table2_trace.csv
replayed=$out/table2_replay.csv

# Step 1: the trace (counts of both mice per sample, with the ground truth).
make_trace() {
  case "${DEMO_SOURCE:-firmware}" in
    firmware)  # the firmware on the simulated robot; its serial log with the ground truth appended
      "$drtool" fw-sim -o "$trace" --log "$out/table2_serial_log.csv" --svg "$out/table2_firmware.svg"
      echo "-- the serial log replayed as the board ran it (bit for bit):"
      "$drtool" replay "$out/table2_serial_log.csv" --check-board ;;
    simulate)  # the differential-drive model driven open loop by the path table (docs/tools.md)
      "$drtool" simulate --path-table "$table" -o "$trace" ;;
    *)
      echo "run-demo: unknown DEMO_SOURCE '${DEMO_SOURCE}' (firmware, simulate)" >&2
      exit 2 ;;
  esac
}

echo "== 1. ${DEMO_SOURCE:-firmware}: $table -> $trace"
make_trace
echo "== 2. replay through the fixed-point core -> $replayed"
"$drtool" replay "$trace" -o "$replayed"
echo "== 3. eval against the ground truth"
"$drtool" eval "$replayed" --cpi 400
"$drtool" eval "$replayed" --cpi 400 --format json -o "$out/table2_eval.json"
echo "== 4. plot"
"$drtool" plot "$trace" --reference --title "Table II path: replayed, float64 reference, ground truth" -o "$out/table2.svg"
"$drtool" plot "$replayed" --cpi 400 --kind error --title "Table II path: position error against distance" \
  -o "$out/table2_error.svg"

json() { sed -n "s/^  \"$1\": \\(.*\\),\$/\\1/p; s/^  \"$1\": \\(.*\\)\$/\\1/p" "$out/table2_eval.json"; }
printf '\nFinal pose (replayed): x = %.4f in, y = %.4f in, theta = %.4f deg\n' "$(json final_x_in)" "$(json final_y_in)" \
  "$(json final_theta_deg)"
printf 'Ground truth:          x = %.4f in, y = %.4f in, theta = %.4f deg\n' "$(json true_final_x_in)" "$(json true_final_y_in)" \
  "$(json true_final_theta_deg)"
printf 'Final error %.4f in (%.2f counts) after %.2f in travelled: drift %.4f %%; heading error %.5f deg\n' \
  "$(json final_error_in)" "$(json final_error_counts)" "$(json distance_in)" "$(json drift_pct)" "$(json final_heading_error_deg)"
[ -f "$out/table2_firmware.svg" ] && echo "Firmware plot:   $out/table2_firmware.svg (true and on-board trajectories)"
echo "Trajectory plot: $out/table2.svg"
echo "Error plot:      $out/table2_error.svg"
