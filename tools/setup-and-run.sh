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
./build/vertebra-ik --plan "$OUT_DIR/plan.json" --rate 1000 --out "$OUT_DIR/joints.csv" --quiet
# One HTML file (3-D playback, plots, report; opens offline from disk).
./build/vertebra-view "$OUT_DIR" --quiet
echo "wrote $OUT_DIR/trajectory.csv, $OUT_DIR/plan.json, $OUT_DIR/report.json, $OUT_DIR/dense.csv, $OUT_DIR/joints.csv, $OUT_DIR/joints.summary.json"
echo "view: $(cd "$OUT_DIR" && pwd)/view.html"
