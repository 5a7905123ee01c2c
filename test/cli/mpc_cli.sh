#!/usr/bin/env bash
# vertebra-mpc (issue 14): bad flags exit 2 naming the flag; a straight trot to a goal
# 3 m ahead at 0.8 m/s with a replan every 50 ms (1 s horizon) reaches the goal, without
# and with a sideways push of 0.5 m/s at t = 1.5 s, and with the joint-space families on;
# the executed motion is continuous and starts at rest; warm starts that carry the
# multipliers (the default) take fewer inner iterations than warm starts from the curves
# only (--curves-only). No timing assertions: the replan budget (--replan-time 30) is far above
# what a replan takes, so the iteration limits, not the clock, end a failing replan and
# the run is the same on a loaded machine.
#
# Usage (ctest): mpc_cli.sh <dir of the vertebra binaries> <source dir>
set -u
set -o pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <bin dir> <source dir>" >&2
  exit 2
fi
MPC="$1/vertebra-mpc"
if [[ ! -x "$MPC" ]]; then
  echo "FATAL: $MPC is not an executable" >&2
  exit 1
fi
CLI_NAME=mpc_cli
# shellcheck source=../support/cli_expect.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_expect.sh"

# expect <name> <exit code> <text the output must contain> -- <args...>
expect() { expect_run 600 "$MPC" "$@"; }

expect period_zero 2 "--period" -- --period 0 --out "$TMP/o"
expect period_off_grid 2 "--period" -- --period 0.00005 --out "$TMP/o"
expect push_alone 2 "--push-time" -- --push-velocity 0,0.5 --out "$TMP/o"
expect push_malformed 2 "--push-velocity" -- --push-time 1 --push-velocity 0.5 --out "$TMP/o"
expect velocity_and_goal 2 "--velocity" -- --velocity 0.5 --goal-x 1 --out "$TMP/o"
expect bad_robot 2 "no_such_robot" -- --robot no_such_robot --out "$TMP/o"
expect curves_and_carry 2 "--curves-only" -- --curves-only --carry-multipliers --out "$TMP/o"

# check_run <dir> <push: 0|1>
check_run() {
  python3 - "$1" "$2" <<'PY'
import csv, json, math, sys
d, push = sys.argv[1], sys.argv[2] == "1"
s = json.load(open(d + "/summary.json"))
assert s["goal_reached"] is True, s
assert s["final_goal_error_m"] <= 0.05, s
rows = list(csv.DictReader(open(d + "/executed.csv")))
assert len(rows) > 50, len(rows)
assert abs(float(rows[0]["x"])) < 1e-9 and abs(float(rows[0]["vx"])) < 1e-9, rows[0]
# Continuous: at 100 Hz the base moves less than 3 cm per row (and the rows are in time order).
for a, b in zip(rows, rows[1:]):
    assert float(b["t"]) > float(a["t"]), (a["t"], b["t"])
    dx = math.hypot(float(b["x"]) - float(a["x"]), float(b["y"]) - float(a["y"]))
    assert dx < 0.03, (a["t"], dx)
replans = list(csv.DictReader(open(d + "/replans.csv")))
assert len(replans) == s["replans"] and len(replans) >= 20, len(replans)
assert sum(r["warm"] == "1" for r in replans) == len(replans) - 1
assert sum(r["status"] == "success" for r in replans) >= len(replans) // 2
if push:
    assert s["push"]["replan"] >= 0 and len(s["push"]["replans_around"]) > 0, s["push"]
    # The push shows in the executed motion: a lateral velocity of about 0.5 m/s right after it.
    t_push = s["push"]["time_s"]
    after = [r for r in rows if t_push <= float(r["t"]) < t_push + 0.06]
    assert max(abs(float(r["vy"])) for r in after) > 0.4, "no push visible"
print("summary:", json.dumps({k: s[k] for k in ("goal_reached", "reached_time_s", "replans", "wall_ms")}))
PY
}

# The joint-space families are off in the first loops (they take a third of the time);
# the last loop has them on (the problem default). With them and the 2 s replan budget,
# warm starts from the curves alone ran out of plan at t = 4.9 s in two of three runs
# (2026-12-18 and 2026-12-25: replans hit the budget); with a 30 s budget, as here, they
# reach the goal in 141 replans, and with the multipliers carried (the default) in 99.
printf 'gait: trot\njoint_limits: {leg_position: false, leg_velocity: false, leg_torque: false, torso_torque: false}\n' \
  >"$TMP/no_joint_families.yaml"
if expect straight 0 "goal_reached" -- --config "$TMP/no_joint_families.yaml" --goal-x 3 --speed 0.8 --period 0.05 --horizon 1 --replan-time 30 --out "$TMP/straight"; then
  check_run "$TMP/straight" 0 || fail "straight: outputs"
fi
if expect push 0 "goal_reached" -- --config "$TMP/no_joint_families.yaml" --goal-x 3 --speed 0.8 --period 0.05 --horizon 1 --replan-time 30 \
    --push-time 1.5 --push-velocity 0,0.5 --out "$TMP/push"; then
  check_run "$TMP/push" 1 || fail "push: outputs"
fi
if expect straight_joint_families 0 "goal_reached" -- --goal-x 3 --speed 0.8 --period 0.05 --horizon 1 --replan-time 30 \
    --out "$TMP/straight_joint_families"; then
  check_run "$TMP/straight_joint_families" 0 || fail "straight_joint_families: outputs"
fi

# Carried multipliers against the curves only, trot 1 m (measured 2026-12-25: median
# 93 against 178 inner iterations per warm replan).
if expect short 0 "goal_reached" -- --config "$TMP/no_joint_families.yaml" --goal-x 1 --replan-time 30 --out "$TMP/short" &&
  expect short_curves_only 0 "goal_reached" -- --config "$TMP/no_joint_families.yaml" --goal-x 1 --replan-time 30 \
    --curves-only --out "$TMP/short_curves"; then
  python3 - "$TMP/short" "$TMP/short_curves" <<'PY' || fail "short: carried multipliers are not cheaper than the curves only"
import csv, json, statistics, sys
for d, carried in ((sys.argv[1], True), (sys.argv[2], False)):
    s = json.load(open(d + "/summary.json"))
    assert s["warm_start"] is True and s["warm_start_multipliers"] is carried, (d, s["warm_start"], s.get("warm_start_multipliers"))
def median_warm(d):
    rows = [r for r in csv.DictReader(open(d + "/replans.csv")) if r["warm"] == "1"]
    assert len(rows) >= 10, (d, len(rows))
    return statistics.median(int(r["inner_iterations"]) for r in rows)
carried, curves = median_warm(sys.argv[1]), median_warm(sys.argv[2])
print("median inner iterations per warm replan: carried %s, curves only %s" % (carried, curves))
assert carried < curves, (carried, curves)
PY
fi

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "all vertebra-mpc checks passed"
