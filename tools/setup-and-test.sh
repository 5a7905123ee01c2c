#!/usr/bin/env bash
# Fresh machine -> dependencies installed, optimized build, all tests passing.
#   bash tools/setup-and-test.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
bash tools/install-deps.sh
# VERTEBRA_WERROR=ON (set by .ci/run) turns every compiler warning into an error.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVERTEBRA_WERROR="${VERTEBRA_WERROR:-OFF}"
cmake --build "$BUILD_DIR" -j "$(nproc)"
cd "$BUILD_DIR"
ctest --output-on-failure -j "$(nproc)"
