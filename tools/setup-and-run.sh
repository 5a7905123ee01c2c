#!/usr/bin/env bash
# Fresh machine -> dependencies installed, optimized build, and the main job:
# the thesis's example plan (articulated bound, 2.5 m in 3 s, flat ground)
# solved on embedded defaults, results written to results/.
#   bash tools/setup-and-run.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT_DIR="${1:-results}"
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target vertebra-solve vertebra-model
./build/vertebra-solve --out "$OUT_DIR"
echo "wrote $OUT_DIR/trajectory.csv, $OUT_DIR/plan.json, $OUT_DIR/report.json"
