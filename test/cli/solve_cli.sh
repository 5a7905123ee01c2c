#!/usr/bin/env bash
# Command-line checks of vertebra-solve: bad input exits with status 2 and a
# message on stderr naming the offending field; --help exits 0 and documents
# the exit codes; an infeasible request is rejected with status 3.
#
# Usage (ctest): solve_cli.sh <dir of the vertebra binaries> <source dir>
set -u
set -o pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <bin dir> <source dir>" >&2
  exit 2
fi
BIN_DIR=$1
SRC_DIR=$2
SOLVE="$BIN_DIR/vertebra-solve"
if [[ ! -x "$SOLVE" ]]; then
  echo "FATAL: $SOLVE is not an executable" >&2
  exit 1
fi
if [[ ! -d "$SRC_DIR/config/problems" ]]; then
  echo "FATAL: $SRC_DIR/config/problems does not exist" >&2
  exit 1
fi

TMP=$(mktemp -d "${TMPDIR:-/tmp}/solve_cli.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

failures=0
checks=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect <name> <expected exit code> <text that stderr must contain> -- <args...>
# Runs vertebra-solve with a 120 s timeout, checks the exit status and that
# stderr contains the text (fixed string, case-sensitive).
expect() {
  local name=$1 want=$2 text=$3
  shift 3
  [[ "$1" == "--" ]] && shift
  checks=$((checks + 1))
  local out="$TMP/$name.stdout" err="$TMP/$name.stderr" code
  timeout 120 "$SOLVE" "$@" >"$out" 2>"$err"
  code=$?
  if [[ $code -ne $want ]]; then
    fail "$name: exit status $code, expected $want (args: $*); stderr:"
    sed 's/^/    /' "$err" >&2
    return
  fi
  if ! grep -qF -- "$text" "$err"; then
    fail "$name: stderr does not contain '$text' (args: $*); stderr:"
    sed 's/^/    /' "$err" >&2
    return
  fi
  echo "ok: $name (exit $code): $(head -n 1 "$err")"
}

# A YAML problem file in $TMP.
yaml() {
  local name=$1 text=$2
  printf '%s\n' "$text" >"$TMP/$name.yaml"
  echo "$TMP/$name.yaml"
}

# Bad input: exit status 2, the field is named. Every case must fail before
# any solve, so none of them may leave a report.json behind.
expect unknown_gait 2 "gait" -- --gait canter --out "$TMP/o_unknown_gait"
expect negative_duration 2 "duration" -- --duration -1 --out "$TMP/o_negative_duration"
expect zero_duration 2 "duration" -- --duration 0 --out "$TMP/o_zero_duration"
expect nan_distance 2 "distance" -- --distance nan --out "$TMP/o_nan_distance"
expect inf_max_time 2 "max-time" -- --max-time inf --out "$TMP/o_inf_max_time"
expect distance_not_a_number 2 "distance" -- --distance abc --out "$TMP/o_distance_not_a_number"
expect missing_robot 2 "robot" -- --robot nosuchrobot --out "$TMP/o_missing_robot"
expect unknown_terrain 2 "terrain" -- --terrain lava --out "$TMP/o_unknown_terrain"
expect missing_out 2 "--out" -- --gait trot
expect unknown_option 2 "--speed" -- --speed 3 --out "$TMP/o_unknown_option"
expect negative_rate 2 "output.rate" -- --rate -5 --out "$TMP/o_negative_rate"
expect missing_config_file 2 "$TMP/does_not_exist.yaml" -- --config "$TMP/does_not_exist.yaml" --out "$TMP/o_missing_config_file"

f=$(yaml zero_friction "friction_coefficient: 0")
expect yaml_zero_friction 2 "friction_coefficient" -- --config "$f" --out "$TMP/o_yaml_zero_friction"
f=$(yaml negative_friction "friction_coefficient: -0.5")
expect yaml_negative_friction 2 "friction_coefficient" -- --config "$f" --out "$TMP/o_yaml_negative_friction"
f=$(yaml unreadable_height_map "terrain: {name: height_map, file: /nonexistent.yaml}")
expect yaml_unreadable_height_map 2 "/nonexistent.yaml" -- --config "$f" --out "$TMP/o_yaml_unreadable_height_map"
f=$(yaml unknown_key "speed: 3")
expect yaml_unknown_key 2 "speed" -- --config "$f" --out "$TMP/o_yaml_unknown_key"
f=$(yaml unknown_nested_key "solver: {max_tme: 3}")
expect yaml_unknown_nested_key 2 "max_tme" -- --config "$f" --out "$TMP/o_yaml_unknown_nested_key"
f=$(yaml duration_string 'duration: "abc"')
expect yaml_duration_string 2 "duration" -- --config "$f" --out "$TMP/o_yaml_duration_string"
f=$(yaml duration_list 'duration: [1, 2]')
expect yaml_duration_list 2 "duration" -- --config "$f" --out "$TMP/o_yaml_duration_list"
f=$(yaml yaml_unknown_gait 'gait: canter')
expect yaml_unknown_gait 2 "gait" -- --config "$f" --out "$TMP/o_yaml_unknown_gait"
f=$(yaml non_integer_pieces 'discretization: {swing_pieces: 1.5}')
expect yaml_non_integer_pieces 2 "discretization.swing_pieces" -- --config "$f" --out "$TMP/o_yaml_non_integer_pieces"
f=$(yaml bad_sparse_library 'solver: {sparse_library: mkl}')
expect yaml_bad_sparse_library 2 "solver.sparse_library" -- --config "$f" --out "$TMP/o_yaml_bad_sparse_library"
f=$(yaml gap_width_nan 'terrain: {name: gap, width: .nan}')
expect yaml_gap_width_nan 2 "terrain.width" -- --config "$f" --out "$TMP/o_yaml_gap_width_nan"
f=$(yaml not_yaml 'duration: [1, 2')
expect yaml_syntax_error 2 "not valid YAML" -- --config "$f" --out "$TMP/o_yaml_syntax_error"
f=$(yaml height_min_above_max 'bounds: {base_height_min: 1.3, base_height_max: 1.2}')
expect yaml_height_min_above_max 2 "bounds.base_height_min" -- --config "$f" --out "$TMP/o_yaml_height_min_above_max"

for d in "$TMP"/o_*; do
  [[ -e "$d" ]] || continue
  if [[ -e "$d/report.json" ]]; then
    fail "bad input wrote $d/report.json"
  fi
done

# An infeasible request (20 m in 1 s, far above the Froude-number bound) is
# rejected up front: status 3, a report saying so, never success.
expect infeasible_rejected 3 "infeasible" -- --gait trot --distance 20 --duration 1 --out "$TMP/o_infeasible"
checks=$((checks + 1))
if [[ ! -f "$TMP/o_infeasible/report.json" ]]; then
  fail "infeasible_rejected: no report.json written"
elif ! grep -q '"status": "rejected_infeasible"' "$TMP/o_infeasible/report.json"; then
  fail "infeasible_rejected: report.json does not say rejected_infeasible:"
  sed 's/^/    /' "$TMP/o_infeasible/report.json" >&2
else
  echo "ok: infeasible_rejected report.json"
fi

# Joint limits (issue 10): standing with motors at 2 % of the URDF effort needs more
# torque than they give: exit 3, the message names the joint family; the same
# problem with the torque families off succeeds.
f=$(yaml weak_motors 'gait: stand
distance: 0
duration: 1
joint_limits: {effort_scale: 0.02, leg_position: true, leg_velocity: true, leg_torque: true, torso_torque: true}
solver: {max_outer_iterations: 10}')
expect weak_motors_infeasible 3 "joint limit exceeded: leg_joint_torque" -- --config "$f" --out "$TMP/o_weak_motors"
f=$(yaml weak_motors_off 'gait: stand
distance: 0
duration: 1
joint_limits: {effort_scale: 0.02, leg_position: true, leg_velocity: true, leg_torque: false, torso_torque: false}
solver: {max_outer_iterations: 10}')
expect weak_motors_limits_off 0 "success" -- --config "$f" --out "$TMP/o_weak_motors_off"
f=$(yaml joint_limits_bad_scale 'joint_limits: {effort_scale: -1}')
expect yaml_joint_limits_bad_scale 2 "joint_limits.effort_scale" -- --config "$f" --out "$TMP/o_yaml_joint_limits_bad_scale"
f=$(yaml joint_limits_unknown_key 'joint_limits: {torque: false}')
expect yaml_joint_limits_unknown_key 2 "joint_limits.torque" -- --config "$f" --out "$TMP/o_yaml_joint_limits_unknown_key"

# --max-time: a hard request (walk 6 m in 3 s, stride beyond the range of motion) with a 1 s budget
# exits with 4 and writes the best iterate. The promise is 10 % + 0.1 s on the
# solve; the whole process (robot loading, building, dense check, writing) is
# allowed 2.5 s here so that a loaded machine does not make the check flaky.
checks=$((checks + 1))
start_ns=$(date +%s%N)
timeout 120 "$SOLVE" --gait walk --distance 6 --duration 3 --max-time 1 --out "$TMP/o_max_time" \
  >/dev/null 2>"$TMP/max_time.stderr"
code=$?
end_ns=$(date +%s%N)
elapsed_ms=$(((end_ns - start_ns) / 1000000))
echo "info: --max-time 1 on walk 6 m in 3 s: exit $code after ${elapsed_ms} ms (process wall time)"
if [[ $code -ne 4 ]]; then
  fail "max_time: exit status $code, expected 4; stderr:"
  sed 's/^/    /' "$TMP/max_time.stderr" >&2
elif [[ $elapsed_ms -gt 2500 ]]; then
  fail "max_time: took ${elapsed_ms} ms with --max-time 1"
else
  for f in report.json plan.json trajectory.csv; do
    [[ -s "$TMP/o_max_time/$f" ]] || fail "max_time: $f not written"
  done
  grep -q '"best_iterate": true' "$TMP/o_max_time/report.json" || fail "max_time: report.json lacks best_iterate true"
  grep -q '"status": "time_limit"' "$TMP/o_max_time/report.json" || fail "max_time: report.json lacks status time_limit"
  echo "ok: max_time"
fi

# --help: exit 0, documents the exit codes.
checks=$((checks + 1))
help_out="$TMP/help.txt"
"$SOLVE" --help >"$help_out" 2>&1
code=$?
if [[ $code -ne 0 ]]; then
  fail "--help: exit status $code, expected 0"
else
  for text in "Exit codes" "0 success" "2 bad input" "3 not feasible" "4 time budget" "--out" "--config"; do
    if ! grep -qF -- "$text" "$help_out"; then
      fail "--help: output does not contain '$text'"
    fi
  done
  echo "ok: --help"
fi

# Every shipped problem file parses: an invalid value would exit 2 before the
# solve, so a 0.05 s budget is enough to tell (exit 0, 3 or 4 are all fine).
for f in "$SRC_DIR"/config/problems/*.yaml; do
  [[ "$(basename "$f")" == gaits.yaml ]] && continue
  checks=$((checks + 1))
  name=$(basename "$f" .yaml)
  timeout 120 "$SOLVE" --config "$f" --max-time 0.05 --out "$TMP/shipped_$name" >/dev/null 2>"$TMP/shipped_$name.err"
  code=$?
  if [[ $code -ne 0 && $code -ne 3 && $code -ne 4 ]]; then
    fail "shipped problem $f: exit status $code:"
    sed 's/^/    /' "$TMP/shipped_$name.err" >&2
  else
    echo "ok: shipped problem $name parses (exit $code)"
  fi
done

echo "$checks checks, $failures failures"
if [[ $failures -ne 0 ]]; then
  exit 1
fi
exit 0
