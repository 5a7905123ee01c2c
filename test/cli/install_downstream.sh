#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds a downstream project
# that uses find_package(vertebra) and links vertebra::vertebra.
#   install_downstream.sh <build dir> <source dir>
set -euo pipefail
build="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
cmake -S "$src/test/data/downstream" -B "$tmp/ds" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release > "$tmp/cfg.log"
cmake --build "$tmp/ds" > "$tmp/build.log"
out="$(VERTEBRA_CONFIG_DIR="$tmp/prefix/share/vertebra/config" LD_LIBRARY_PATH="$tmp/prefix/lib" "$tmp/ds/ds")"
echo "downstream: $out"
case "$out" in
  "spot_articulated 50.34"*) echo "1 passed, 0 failed" ;;
  *) echo "unexpected output from the downstream program"; exit 1 ;;
esac
