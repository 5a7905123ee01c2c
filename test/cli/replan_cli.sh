#!/usr/bin/env bash
# Command-line checks of replanning (issue 14): vertebra-solve --initial-state and
# --warm-start. Every malformed initial-state field exits 2 with a message naming it;
# a valid state plans (exit 0) and the plan starts exactly there; a warm start from the
# written plan.json replans from that plan's state.
#
# Usage (ctest): replan_cli.sh <dir of the vertebra binaries> <source dir>
set -u
set -o pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <bin dir> <source dir>" >&2
  exit 2
fi
BIN_DIR=$1
SOLVE="$BIN_DIR/vertebra-solve"
if [[ ! -x "$SOLVE" ]]; then
  echo "FATAL: $SOLVE is not an executable" >&2
  exit 1
fi

CLI_NAME=replan_cli
# shellcheck source=../support/cli_expect.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_expect.sh"

# expect <name> <exit code> <text the output must contain> -- <args...>
expect() { expect_run 300 "$SOLVE" "$@"; }

# The rest state of spot_articulated at the origin (feet at the nominal footholds).
# state <file> <python expression editing the dict s>
state() {
  python3 - "$1" "$2" <<'PY'
import json, sys
s = {
  "base": {"position": [0.0, 0.0, 0.5085], "euler": [0, 0, 0], "velocity": [0, 0, 0], "euler_rates": [0, 0, 0]},
  "torso": {"positions": [0.0, 0.0], "velocities": [0.0, 0.0]},
  "feet": {
    "LF": {"position": [0.3006508501611842, 0.165945, 0.0], "in_contact": True, "phase_time": 0.0},
    "RF": {"position": [0.3006508501611842, -0.165945, 0.0], "in_contact": True, "phase_time": 0.0},
    "LH": {"position": [-0.29504914983881575, 0.165945, 0.0], "in_contact": True, "phase_time": 0.0},
    "RH": {"position": [-0.29504914983881575, -0.165945, 0.0], "in_contact": True, "phase_time": 0.0},
  },
}
exec(sys.argv[2])
text = json.dumps(s)
text = text.replace('"__NAN__"', '.nan').replace('"__INF__"', '1e999')
open(sys.argv[1], "w").write(text)
PY
}

cat >"$TMP/trot.yaml" <<'Y'
schema_version: 1
robot: spot_articulated
gait: trot
duration: 1.5
goal: {x: 0.3}
gait_cycle: {rule: fixed}
Y
COMMON=(--config "$TMP/trot.yaml")

state "$TMP/nan.json" 's["base"]["position"][0] = "__NAN__"'
expect nan_position 2 "initial_state.base.position" -- "${COMMON[@]}" --initial-state "$TMP/nan.json" --out "$TMP/o"
state "$TMP/inf.json" 's["base"]["velocity"][1] = "__INF__"'
expect inf_velocity 2 "initial_state.base.velocity" -- "${COMMON[@]}" --initial-state "$TMP/inf.json" --out "$TMP/o"
state "$TMP/rates.json" 's["base"]["euler_rates"] = [0, 1]'
expect short_rates 2 "initial_state.base.euler_rates" -- "${COMMON[@]}" --initial-state "$TMP/rates.json" --out "$TMP/o"
state "$TMP/nobase.json" 'del s["base"]["euler"]'
expect missing_euler 2 "initial_state.base.euler" -- "${COMMON[@]}" --initial-state "$TMP/nobase.json" --out "$TMP/o"
state "$TMP/key.json" 's["base"]["omega"] = [0, 0, 0]'
expect unknown_key 2 "initial_state.base.omega" -- "${COMMON[@]}" --initial-state "$TMP/key.json" --out "$TMP/o"
state "$TMP/air.json" 's["feet"]["LF"]["position"][2] = 0.05'
expect stance_off_terrain 2 "initial_state.feet.LF.position" -- "${COMMON[@]}" --initial-state "$TMP/air.json" --out "$TMP/o"
state "$TMP/reach.json" 's["feet"]["LH"]["position"][0] = -1.0'
expect out_of_reach 2 "initial_state.feet.LH.position" -- "${COMMON[@]}" --initial-state "$TMP/reach.json" --out "$TMP/o"
state "$TMP/beyond.json" 's["feet"]["LF"].update(in_contact=False, phase_time=0.5); s["feet"]["RH"].update(in_contact=False, phase_time=0.5); s["feet"]["LF"]["position"][2] = 0.05; s["feet"]["RH"]["position"][2] = 0.05'
expect phase_beyond 2 "initial_state.feet.LF.phase_time" -- "${COMMON[@]}" --initial-state "$TMP/beyond.json" --out "$TMP/o"
state "$TMP/negative.json" 's["feet"]["RF"]["phase_time"] = -0.1'
expect phase_negative 2 "initial_state.feet.RF.phase_time" -- "${COMMON[@]}" --initial-state "$TMP/negative.json" --out "$TMP/o"
state "$TMP/contact.json" 's["feet"]["RF"]["in_contact"] = "sometimes"'
expect contact_not_bool 2 "initial_state.feet.RF.in_contact" -- "${COMMON[@]}" --initial-state "$TMP/contact.json" --out "$TMP/o"
state "$TMP/nofoot.json" 'del s["feet"]["RH"]'
expect missing_foot 2 "initial_state.feet.RH" -- "${COMMON[@]}" --initial-state "$TMP/nofoot.json" --out "$TMP/o"
state "$TMP/torso.json" 's["torso"]["positions"] = [0.0, 0.0, 0.0]'
expect torso_length 2 "initial_state.torso.positions" -- "${COMMON[@]}" --initial-state "$TMP/torso.json" --out "$TMP/o"
state "$TMP/joint.json" 's["torso"]["velocities"] = {"no_such_joint": 0.1}'
expect torso_name 2 "initial_state.torso.velocities.no_such_joint" -- "${COMMON[@]}" --initial-state "$TMP/joint.json" --out "$TMP/o"
expect state_missing_file 2 "--initial-state" -- "${COMMON[@]}" --initial-state "$TMP/none.json" --out "$TMP/o"
expect elapsed_alone 2 "--elapsed" -- "${COMMON[@]}" --elapsed 0.1 --out "$TMP/o"
expect warm_missing 2 "--warm-start" -- "${COMMON[@]}" --warm-start "$TMP/none/plan.json" --out "$TMP/o"
# The block in a problem file: the same messages.
{ cat "$TMP/trot.yaml"; echo "initial_state:"; python3 -c "import json,sys; print('  ' + json.dumps(json.load(open(sys.argv[1]))))" "$TMP/reach.json"; } >"$TMP/in_file.yaml"
expect in_problem_file 2 "initial_state.feet.LH.position" -- --config "$TMP/in_file.yaml" --out "$TMP/o"

# A valid state plans and the plan starts exactly there; then a warm start from it.
state "$TMP/rest.json" 'pass'
expect plan_from_state 0 "success" -- "${COMMON[@]}" --initial-state "$TMP/rest.json" --out "$TMP/p0"
if [[ -f "$TMP/p0/trajectory.csv" ]]; then
  python3 - "$TMP/p0/trajectory.csv" "$TMP/rest.json" <<'PY' || fail "plan_from_state: the plan does not start at the state"
import csv, json, sys
row = next(csv.DictReader(open(sys.argv[1])))
s = json.load(open(sys.argv[2]))
ok = True
for col, v in zip(("x", "y", "z"), s["base"]["position"]):
    for name in (col, "base_" + col, "r_" + col):
        if name in row and abs(float(row[name]) - v) > 1e-9:
            print("start", name, row[name], "!=", v); ok = False
sys.exit(0 if ok else 1)
PY
fi
expect elapsed_beyond 2 "--elapsed" -- "${COMMON[@]}" --warm-start "$TMP/p0/plan.json" --elapsed 9 --out "$TMP/o"
expect warm_replan 0 "success" -- "${COMMON[@]}" --warm-start "$TMP/p0/plan.json" --elapsed 0.4 --out "$TMP/p1"
if [[ -f "$TMP/p1/report.json" ]]; then
  python3 - "$TMP/p1/report.json" "$TMP/p1/plan.json" <<'PY' || fail "warm_replan: report.json/plan.json lack the warm start or the state"
import json, sys
r = json.load(open(sys.argv[1])); p = json.load(open(sys.argv[2]))
w = r["warm_start"]
assert w["elapsed_s"] == 0.4 and isinstance(w["guess_worst_violation"], float), w
assert "not carried" in w["multipliers"], w
st = p["problem"]["initial_state"]
assert st["feet"]["LF"]["in_contact"] is False and abs(st["feet"]["LF"]["phase_time"] - 0.1) < 1e-9, st["feet"]
PY
fi

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "all replan CLI checks passed"
