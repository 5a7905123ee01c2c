#!/usr/bin/env bash
# Issue 15 ("Why"): every bad input an independent probe found accepted, or
# answered with a crash, a runaway or NaN output, is fed here exactly as found
# and must exit with status 2 and a message naming the field or file, within
# a time limit (2 s) and an address-space limit (1 GiB).
#
# Usage (ctest): hardening_cli.sh <dir of the vertebra binaries> <source dir>
# VERTEBRA_HARDEN_TIMEOUT (s, default 2) and VERTEBRA_HARDEN_NO_ULIMIT=1 relax
# the limits for sanitizer builds (ASan reserves terabytes of address space).
set -u
set -o pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <bin dir> <source dir>" >&2
  exit 2
fi
BIN=$1
SRC=$2
for tool in vertebra-solve vertebra-ik vertebra-model; do
  if [[ ! -x "$BIN/$tool" ]]; then
    echo "FATAL: $BIN/$tool is not an executable" >&2
    exit 1
  fi
done
LIMIT_S=${VERTEBRA_HARDEN_TIMEOUT:-2}
LIMIT_KB=1048576  # 1 GiB of address space

TMP=$(mktemp -d "${TMPDIR:-/tmp}/hardening_cli.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

failures=0
checks=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect <name> <text that stderr must contain> -- <tool> <args...>
# Exit status must be 2, within LIMIT_S seconds and 1 GiB of address space;
# stderr must contain the text (fixed string) and no number of 30+ digits.
expect() {
  local name=$1 text=$2
  shift 2
  [[ "$1" == "--" ]] && shift
  local tool=$1
  shift
  checks=$((checks + 1))
  local err="$TMP/$name.stderr" code
  if [[ "${VERTEBRA_HARDEN_NO_ULIMIT:-0}" == 1 ]]; then
    timeout -s KILL "$LIMIT_S" "$BIN/$tool" "$@" >"$TMP/$name.stdout" 2>"$err"
  else
    (ulimit -v $LIMIT_KB && exec timeout -s KILL "$LIMIT_S" "$BIN/$tool" "$@") >"$TMP/$name.stdout" 2>"$err"
  fi
  code=$?
  if [[ $code -ne 2 ]]; then
    fail "$name: exit status $code, expected 2 (137: killed after ${LIMIT_S} s; $tool $*); stderr:"
    sed 's/^/    /' "$err" | head -n 5 >&2
    return
  fi
  if ! grep -qF -- "$text" "$err"; then
    fail "$name: stderr does not contain '$text' ($tool $*); stderr:"
    sed 's/^/    /' "$err" | head -n 5 >&2
    return
  fi
  if grep -qE '[0-9]{30}' "$err"; then
    fail "$name: the message prints a number of 30 or more digits:"
    sed 's/^/    /' "$err" | head -n 5 >&2
    return
  fi
  echo "ok: $name: $(head -n 1 "$err")"
}

yaml() {  # yaml <name> <text> -> path of $TMP/<name>.yaml
  printf '%s\n' "$2" >"$TMP/$1.yaml"
  echo "$TMP/$1.yaml"
}

# A loader-test robot (test/data/bad/good.*) copied so that one line can be changed.
ROBOT_SRC=$SRC/test/data/bad
robot_variant() {  # robot_variant <name> <sed script for the URDF> [<sed script for the role file>]
  local dir="$TMP/robot_$1"
  mkdir -p "$dir"
  sed -e "$2" "$ROBOT_SRC/good.urdf" >"$dir/good.urdf"
  sed -e "${3:-}" "$ROBOT_SRC/good.yaml" >"$dir/good.yaml"
  echo "$dir/good.yaml"
}

# The unchanged variant must load (else every case below proves nothing).
GOOD=$(robot_variant good '')
if ! "$BIN/vertebra-model" --robot "$GOOD" >"$TMP/good.json" 2>"$TMP/good.err"; then
  echo "FATAL: the unchanged test robot does not load: $(cat "$TMP/good.err")" >&2
  exit 1
fi

# ------------------------------------------------ problem caps (vertebra-solve)
expect dynamics_dt_1e-9 "discretization.dynamics_dt" -- vertebra-solve \
  --config "$(yaml dyn 'discretization: {dynamics_dt: 1e-9}')" --out "$TMP/o1"
for f in contact_dt dynamics_dt rom_dt; do
  expect "${f}_1e308" "discretization.$f" -- vertebra-solve \
    --config "$(yaml "big_$f" "discretization: {$f: 1e308}")" --out "$TMP/o_$f"
done
expect goal_x_1e308 "goal.x" -- vertebra-solve --config "$(yaml gx 'goal: {x: 1e308, y: 0}')" --out "$TMP/o2"
expect goal_y_1e308 "goal.y" -- vertebra-solve --config "$(yaml gy 'goal: {x: 1, y: 1e308}')" --out "$TMP/o3"
expect initial_velocity_1e308 "initial.velocity" -- vertebra-solve \
  --config "$(yaml iv 'initial: {velocity: [1e308, 0, 0]}')" --out "$TMP/o4"
expect duplicate_yaml_key "field 'gait': key given twice" -- vertebra-solve \
  --config "$(yaml dup $'gait: trot\ngait: bound')" --out "$TMP/o5"
expect duplicate_nested_key "discretization.rom_dt': key given twice" -- vertebra-solve \
  --config "$(yaml dup2 $'discretization:\n  rom_dt: 0.08\n  rom_dt: 0.1')" --out "$TMP/o5b"
expect empty_distance "--distance" -- vertebra-solve --distance '' --out "$TMP/o6"
expect empty_gait "--gait: must not be empty" -- vertebra-solve --gait '' --out "$TMP/o7"
expect empty_robot "--robot: must not be empty" -- vertebra-solve --robot '' --out "$TMP/o8"
expect height_map_dev_urandom "/dev/urandom': not a regular file" -- vertebra-solve \
  --config "$(yaml hm 'terrain: {name: height_map, file: /dev/urandom}')" --out "$TMP/o9"
expect role_urdf_dev_zero "URDF '/dev/zero': not a regular file" -- vertebra-solve \
  --robot "$(robot_variant devzero '' 's|^urdf: .*|urdf: /dev/zero|')" --out "$TMP/o10"

# --------------------------------------------------- robots (vertebra-model)
expect urdf_origin_1e308 "joint 'lf_hfe' <origin xyz>" -- vertebra-model --robot \
  "$(robot_variant origin '0,/<origin xyz="0.1 0.15 0"/s//<origin xyz="1e308 0.15 0"/')"
expect urdf_self_loop "self-loop" -- vertebra-model --robot \
  "$(robot_variant loop '0,/<child link="lf_thigh"\/>/s//<child link="front"\/>/')"
expect urdf_mass_1e308 "link 'body' <mass value>" -- vertebra-model --robot \
  "$(robot_variant mass '0,/<mass value="5.0"\/>/s//<mass value="1e308"\/>/')"
expect urdf_inertia_triangle "triangle inequality" -- vertebra-model --robot \
  "$(robot_variant tri '0,/ixx="0.05" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/s//ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.1"/')"
expect urdf_inertia_missing_attribute "link 'body' <inertia izz>: attribute missing" -- vertebra-model --robot \
  "$(robot_variant miss '0,/ iyz="0" izz="0.1"/s// iyz="0"/')"
expect torso_nominal_outside_limits "torso_nominal[0]" -- vertebra-model --robot \
  "$(robot_variant tn '' 's|^torso_nominal: .*|torso_nominal: [3.0]|')"
expect rom_center_1e308 "legs.LF.range_of_motion.center" -- vertebra-model --robot \
  "$(robot_variant rom '' '0,/center: \[0.1, 0.15, -0.35\]/s//center: [1e308, 0.15, -0.35]/')"
expect foot_offset_1e308 "legs.LF.foot.offset" -- vertebra-model --robot \
  "$(robot_variant off '' '0,/offset: \[0.0, 0.0, -0.01\]/s//offset: [0.0, 1e308, -0.01]/')"
# q of the right size (6 + joints), its first entry 1e308.
nq=$("$BIN/vertebra-model" --robot spot_articulated | awk '/^  "q": \[/{s=1; next} s && /^  \]/{exit} s{n++} END{print n}')
{ printf '{"q": [1e308'; for ((i = 1; i < nq; ++i)); do printf ', 0'; done; printf ']}\n'; } >"$TMP/state_big.json"
expect state_q_1e308 "q[0]" -- vertebra-model --robot spot_articulated --state "$TMP/state_big.json"
printf '{"q_typo": []}\n' >"$TMP/state_key.json"
expect state_unknown_key "field 'q_typo': unknown key" -- vertebra-model --robot spot_articulated \
  --state "$TMP/state_key.json"
expect model_empty_robot "--robot: must not be empty" -- vertebra-model --robot ''

# ------------------------------------------------------- IK (vertebra-ik)
expect ik_rate_1e6 "--rate" -- vertebra-ik --robot spot_articulated --trajectory "$TMP/none.csv" --rate 1e6
expect ik_collocation_dt_1e-12 "--collocation-dt" -- vertebra-ik --plan "$TMP/none.json" --collocation-dt 1e-12
expect ik_single_query_1e308 "--foot LF" -- vertebra-ik --robot spot_articulated \
  --base-pose 0,0,0.5,0,0,0 --foot LF=1e308,0.2,0
expect ik_empty_robot "--robot: must not be empty" -- vertebra-ik --robot '' --plan "$TMP/none.json"

# A real plan (short trot) for the plan.json / trajectory.csv cases.
if "$BIN/vertebra-solve" --out "$TMP/p" --gait trot --distance 0.3 --duration 1 --rate 50 \
  >"$TMP/solve.log" 2>&1 || [[ -f "$TMP/p/plan.json" ]]; then
  # plan.json: the first base_position node value -> 1e300.
  awk 'BEGIN{s=0} /"base_position"/{s=1} s==1 && /"nodes"/{s=2; print; next}
       s==2 && /^[ ]*-?[0-9]/ {sub(/-?[0-9][-0-9.eE+]*/, "1e300"); s=3} {print}' \
    "$TMP/p/plan.json" >"$TMP/plan_big.json"
  expect plan_node_1e300 "base_position.nodes[0][0]" -- vertebra-ik --plan "$TMP/plan_big.json" \
    --out "$TMP/j1.csv"
  # trajectory.csv: row 3, column x -> 1e308; LF_contact -> 0.5 and 7.
  awk -F, 'BEGIN{OFS=","} NR==4{$2="1e308"} {print}' "$TMP/p/trajectory.csv" >"$TMP/traj_big.csv"
  expect trajectory_cell_1e308 "column 'x'" -- vertebra-ik --robot spot_articulated \
    --trajectory "$TMP/traj_big.csv" --out "$TMP/j2.csv"
  col=$(head -n 1 "$TMP/p/trajectory.csv" | tr ',' '\n' | grep -nx 'LF_contact' | cut -d: -f1)
  for v in 0.5 7; do
    awk -F, -v c="$col" -v v="$v" 'BEGIN{OFS=","} NR==4{$c=v} {print}' "$TMP/p/trajectory.csv" \
      >"$TMP/traj_contact_$v.csv"
    expect "trajectory_LF_contact_$v" "column 'LF_contact': expected 0 or 1" -- vertebra-ik \
      --robot spot_articulated --trajectory "$TMP/traj_contact_$v.csv" --out "$TMP/j3.csv"
  done
  # Nothing was written by a rejected run.
  for f in j1.csv j2.csv j3.csv; do
    [[ -e "$TMP/$f" ]] && fail "$f was written by a rejected run"
  done
else
  fail "vertebra-solve did not produce a plan for the plan.json / trajectory.csv cases: $(tail -3 "$TMP/solve.log")"
fi

echo "$checks checks, $failures failures"
[[ $failures -eq 0 ]]
