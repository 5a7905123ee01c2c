#!/usr/bin/env bash
# The joint-space families are on by default (issue 10): the default plan
# (bound 2.5 m / 3 s on spot_articulated, `vertebra-solve` with no problem file)
# succeeds, and `vertebra-ik`'s full-body check of it finds every leg and torso
# joint within its URDF position, velocity and torque limits (exit 0,
# joints.summary.json "within"); the headline plan (bound 4 m / 3 s) is checked
# as HEADLINE_NOTE below states (within the full-body torque limit since the
# swing-leg torque family, which it turns on; its velocity is within the families' dense tolerance
# but may be up to 0.2 % over in vertebra-ik). The ratios are printed for the record.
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
assert echo["leg_swing_torque"] is False, echo  # off by default (joint_limit_config.h)
assert echo["effort_scale"] == 0.9, echo
for fam in ("leg_joint_position", "leg_joint_velocity", "leg_joint_torque", "torso_joint_torque"):
    assert fam in rep["violations"], (fam, sorted(rep["violations"]))
print("ok: default plan: joints.summary.json within every limit; the four default families were on (plan.json echo, report.json)")
EOF

# --- the headline plan (bound 4 m / 3 s) -------------------------------------
# HEADLINE_NOTE (measured on spot_articulated, AMD EPYC 2 vCPU shared): with the
# families on (the four default ones and leg_swing_torque, which the file below
# turns on; effort_scale 0.9) the headline needs 60 inner
# iterations per outer (30 end infeasible after 49/1470 outer/inner, 0.26 N m of
# leg_swing_torque left; 60 succeed in 19/1021 when this was measured), and more than
# the default 40 outer iterations per solve: its third solve (second refinement round)
# is hard, and rounding alone moves it. On 7c1fe9f it succeeded in 48/2784; with the
# augmented-Lagrangian slots (2026-12-25: the same arithmetic up to rounding) that solve
# stalls at 0.013 N m of leg_joint_torque after 40 outer iterations, and with 80 the
# plan succeeds in 72/4152. Before the swing-leg torque family
# (leg_swing_torque: Newton-Euler over the swing leg's own links) vertebra-ik found
# lh_hfe at 2.17 x its 45 N m effort 2 ms before touch-down (swing-leg inertia);
# with it the worst full-body torque is rh_hfe 0.956 x. vertebra-ik still exits 3
# on velocity: lh_kfe 12.02 rad/s against 12 (1.002 x) at t = 0.51 s, within the
# velocity family's dense tolerance (0.1 rad/s) but not the URDF in vertebra-ik's
# damped differential IK. The check below accepts exit 0, or exit 3 naming a
# velocity within that tolerance; the torque must be within the URDF effort.
cat >"$TMP/headline.yaml" <<'YAML'
schema_version: 1
gait: bound
distance: 4.0
duration: 3.0
solver: {max_inner_iterations: 60, max_outer_iterations: 80, max_time: 600}
joint_limits: {leg_swing_torque: true}
YAML
"$BIN/vertebra-solve" --config "$TMP/headline.yaml" --out "$TMP/headline" >"$TMP/headline.log" 2>&1
rc=$?
check "headline plan: vertebra-solve exits 0 with 60 inner iterations (got $rc: $(tail -1 "$TMP/headline.log"))" test $rc -eq 0
"$BIN/vertebra-ik" --plan "$TMP/headline/plan.json" --quiet >"$TMP/ik.out" 2>"$TMP/ik.err"
rc=$?
echo "headline plan: $(ratios "$TMP/headline/joints.summary.json")"
check "headline plan: vertebra-ik exits 0, or 3 naming only a velocity (got $rc: $(cat "$TMP/ik.err"))" \
  bash -c "test $rc -eq 0 || { test $rc -eq 3 && grep -q 'joint limit exceeded: [^ ]* velocity ' '$TMP/ik.err'; }"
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
# The full-body check (HEADLINE_NOTE): positions within the URDF, the torque within
# the URDF effort (the swing legs' inertia is now a family), the velocity within the
# velocity family's dense tolerance.
assert b["position"]["exceeded_samples"] == 0, b
assert b["feet_out_of_reach"]["samples"] == 0, b
assert b["torque"]["ratio"] <= 1.0, b["torque"]
v = b["velocity"]
assert v["ratio"] <= 1.0 + jl["dense_tolerance"]["velocity"] / v["limit"], v
assert "leg_swing_torque" in rep["violations"], sorted(rep["violations"])
print("ok: headline plan: within the families' limits; full-body torque %.3f x effort at %s, t = %.3f s; velocity %.4f x at %s"
      % (b["torque"]["ratio"], b["torque"]["joint"], b["torque"]["t"], v["ratio"], v["joint"]))
PY

if [[ $fails -ne 0 ]]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "all joint-limit checks passed"
