#!/usr/bin/env bash
# Fresh machine -> dependencies installed, optimized build, and the main job:
# the thesis's example plan (articulated bound, 2.5 m in 3 s, flat ground)
# solved on embedded defaults and converted to joint space at 1 kHz, results
# written to results/, and a self-contained viewer page results/view.html.
#   bash tools/setup-and-run.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT_DIR="${1:-results}"
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target vertebra-solve vertebra-model vertebra-ik vertebra-view
./build/vertebra-solve --out "$OUT_DIR"
# The plan in joint space at 1 kHz, with its actuator-limit and model-accuracy summary.
# vertebra-ik exits 3 (files written) when some joint position, velocity or
# full-body torque is beyond its URDF limit: the job goes on to the view and
# reports it in one line; any other failure stops the job.
ik_rc=0
./build/vertebra-ik --plan "$OUT_DIR/plan.json" --rate 1000 --out "$OUT_DIR/joints.csv" --quiet \
  2>"$OUT_DIR/joints.err" || ik_rc=$?
if [[ $ik_rc -ne 0 && $ik_rc -ne 3 ]]; then
  cat "$OUT_DIR/joints.err" >&2
  exit "$ik_rc"
fi
# One HTML file (3-D playback, plots, report; opens offline from disk).
./build/vertebra-view "$OUT_DIR" --quiet
echo "wrote $OUT_DIR/trajectory.csv, $OUT_DIR/plan.json, $OUT_DIR/report.json, $OUT_DIR/dense.csv, $OUT_DIR/joints.csv, $OUT_DIR/joints.summary.json"
if [[ $ik_rc -eq 0 ]]; then
  echo "joint limits: the plan is within every joint position, velocity and torque limit (full-body inverse dynamics; $OUT_DIR/joints.summary.json)"
else
  echo "joint limits: NOT within: $(sed 's/^vertebra-ik: //' "$OUT_DIR/joints.err" | head -n 1) ($OUT_DIR/joints.summary.json)"
fi
rm -f "$OUT_DIR/joints.err"
echo "view: $(cd "$OUT_DIR" && pwd)/view.html"
