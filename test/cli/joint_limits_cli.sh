#!/usr/bin/env bash
# The joint-space families are on by default (issue 10): the default plan
# (bound 2.5 m / 3 s on spot_articulated, `vertebra-solve` with no problem file)
# succeeds, and `vertebra-ik`'s full-body check of it finds every leg and torso
# joint within its URDF position, velocity and torque limits (exit 0,
# joints.summary.json "within"); the headline plan (bound 4 m / 3 s) is checked
# as HEADLINE_NOTE below states (it is not within the full-body torque limit;
# the note gives the measured reason). The ratios are printed for the record.
# Usage: joint_limits_cli.sh <bin dir> <source dir>
set -u
BIN=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

# ratios SUMMARY: prints the worst full-body torque, quasi-static torque,
# velocity and position ratios of a joints.summary.json.
ratios() {
  python3 - "$1" <<'EOF'
import json, sys
b = json.load(open(sys.argv[1]))["joint_limits"]
def r(k):
    w = b.get(k)
    return "%s %.3f at %.3f s" % (w["joint"], w["ratio"], w["t"]) if isinstance(w, dict) and "ratio" in w else "-"
print("within %s; torque %s; quasi-static torque %s; velocity %s; position %s" %
      (b["within"], r("torque"), r("torque_quasi_static"), r("velocity"), r("position")))
EOF
}

# --- the default plan -------------------------------------------------------
"$BIN/vertebra-solve" --out "$TMP/default" >"$TMP/default.log" 2>&1
rc=$?
check "default plan: vertebra-solve exits 0 (got $rc: $(tail -1 "$TMP/default.log"))" test $rc -eq 0
"$BIN/vertebra-ik" --plan "$TMP/default/plan.json" --quiet >"$TMP/ik.out" 2>"$TMP/ik.err"
rc=$?
check "default plan: vertebra-ik exits 0, every joint within its limits (got $rc: $(cat "$TMP/ik.err"))" test $rc -eq 0
echo "default plan: $(ratios "$TMP/default/joints.summary.json")"
python3 - "$TMP/default/joints.summary.json" "$TMP/default/report.json" <<'EOF' || fails=$((fails + 1))
import json, sys
b = json.load(open(sys.argv[1]))["joint_limits"]
rep = json.load(open(sys.argv[2]))
assert b["within"] is True and b["message"] == "", b
for k in ("torque", "velocity", "position"):
    w = b.get(k)
    assert w is None or w["ratio"] <= 1.0, (k, w)
assert b["feet_out_of_reach"]["samples"] == 0, b["feet_out_of_reach"]
# The families were constraints of this solve (their default), with 0.9 of the effort.
echo = json.load(open(sys.argv[1].replace("joints.summary.json", "plan.json")))["problem"]["joint_limits"]
assert all(echo[k] is True for k in ("leg_position", "leg_velocity", "leg_torque", "torso_torque")), echo
assert echo["effort_scale"] == 0.9, echo
for fam in ("leg_joint_position", "leg_joint_velocity", "leg_joint_torque", "torso_joint_torque"):
    assert fam in rep["violations"], (fam, sorted(rep["violations"]))
print("ok: default plan: joints.summary.json within every limit; the four families were on (plan.json echo, report.json)")
EOF

# --- the headline plan (bound 4 m / 3 s) -------------------------------------
# HEADLINE_NOTE (measured on spot_articulated, threads 1): with the families on
# (their default, effort_scale 0.9) the headline needs 60 inner iterations per
# outer (30 end infeasible after 40/1200 outer/inner; 60 succeed in 11/437). Its
# plan is then within the families' limits (massless-leg torque at most 0.9 x
# effort plus the 1 N m dense tolerance, leg velocity 0.999 x 12 rad/s), and
# vertebra-ik finds every joint position and velocity within the URDF. It is NOT
# within the URDF effort in the full-body check: lh_hfe needs 97.6 N m, 2.17 x
# its 45 N m, at t = 0.618 s, 2 ms before LH touches down, when the swing foot
# decelerates by 240 m/s^2 (qdd 708 rad/s^2): the swing legs' own inertia, which
# no family models (the torque family holds the stance torque of massless legs).
# No effort_scale makes it within; what it needs is a swing-leg torque family.
cat >"$TMP/headline.yaml" <<'YAML'
schema_version: 1
gait: bound
distance: 4.0
duration: 3.0
solver: {max_inner_iterations: 60, max_time: 600}
YAML
"$BIN/vertebra-solve" --config "$TMP/headline.yaml" --out "$TMP/headline" >"$TMP/headline.log" 2>&1
rc=$?
check "headline plan: vertebra-solve exits 0 with 60 inner iterations (got $rc: $(tail -1 "$TMP/headline.log"))" test $rc -eq 0
"$BIN/vertebra-ik" --plan "$TMP/headline/plan.json" --quiet >"$TMP/ik.out" 2>"$TMP/ik.err"
rc=$?
echo "headline plan: $(ratios "$TMP/headline/joints.summary.json")"
check "headline plan: vertebra-ik exits 3 naming a hip torque (got $rc: $(cat "$TMP/ik.err"))" \
  bash -c "test $rc -eq 3 && grep -q 'joint limit exceeded: .._hfe torque' '$TMP/ik.err'"
python3 - "$TMP/headline" <<'PY' || fails=$((fails + 1))
import json, sys
d = sys.argv[1]
rep = json.load(open(d + "/report.json"))
b = json.load(open(d + "/joints.summary.json"))["joint_limits"]
jl = json.load(open(d + "/plan.json"))["problem"]["joint_limits"]
# Within the families' limits: their own ratios, up to the dense tolerances.
r = rep["joint_limit_ratios"]
assert r["leg_torque"]["ratio"] <= 1.0 + jl["dense_tolerance"]["torque"] / r["leg_torque"]["limit"], r
assert r["leg_velocity"]["ratio"] <= 1.0 + jl["dense_tolerance"]["velocity"] / r["leg_velocity"]["limit"], r
assert r["torso_torque"]["ratio"] <= 1.0, r
# The full-body check: positions and velocities within the URDF, the torque beyond
# it (HEADLINE_NOTE: measured 2.17 x, from the swing legs' inertia).
assert b["position"]["exceeded_samples"] == 0 and b["velocity"]["exceeded_samples"] == 0, b
assert b["feet_out_of_reach"]["samples"] == 0, b
assert not b["within"] and 1.0 < b["torque"]["ratio"] < 3.0, b["torque"]
print("ok: headline plan: within the families' limits; full-body torque %.3f x effort at %s, t = %.3f s (HEADLINE_NOTE)"
      % (b["torque"]["ratio"], b["torque"]["joint"], b["torque"]["t"]))
PY

if [[ $fails -ne 0 ]]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "all joint-limit checks passed"
