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
  "spot_articulated 50.34"*) echo "ok: downstream program" ;;
  *) echo "unexpected output from the downstream program"; exit 1 ;;
esac

# Installed binaries read the installed config, not the source tree's: no
# VERTEBRA_CONFIG_DIR, run from a directory outside the source tree. A robot
# only the installed config has must load, and one removed from it must be
# unknown (naming the installed file) although the source tree has it.
cfg="$tmp/prefix/share/vertebra/config"
cp "$cfg/robots/spot_rigid.yaml" "$cfg/robots/installed_only.yaml"
rm "$cfg/robots/a1.yaml"
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
run() { env -u VERTEBRA_CONFIG_DIR LD_LIBRARY_PATH="$tmp/prefix/lib" "$@"; }
if ! run "$tmp/prefix/bin/vertebra-solve" --robot installed_only --gait stand --distance 0 --duration 1 \
    --out "$tmp/elsewhere/out" > "$tmp/solve.log" 2>&1; then
  echo "FAIL: installed vertebra-solve did not plan for a robot of the installed config:"; cat "$tmp/solve.log"; exit 1
fi
grep -q '"robot": "installed_only"' "$tmp/elsewhere/out/plan.json" || { echo "FAIL: plan.json robot"; exit 1; }
echo "ok: installed vertebra-solve reads the installed config"
if run "$tmp/prefix/bin/vertebra-solve" --robot a1 --gait stand --distance 0 --duration 1 \
    --out "$tmp/elsewhere/out_a1" > "$tmp/solve_a1.log" 2>&1; then
  echo "FAIL: installed vertebra-solve found robot a1 outside the installed config"; exit 1
fi
grep -q "$cfg/robots/a1.yaml" "$tmp/solve_a1.log" || { echo "FAIL: message does not name the installed file:"; cat "$tmp/solve_a1.log"; exit 1; }
echo "ok: installed vertebra-solve does not read the source tree's config"
echo "3 passed, 0 failed"
