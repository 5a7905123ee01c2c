#!/usr/bin/env bash
# vertebra-ik command line: bad input exits 2 naming the field; a small plan
# made with vertebra-solve converts to joints.csv + summary; the joint-limit
# verdict: beyond a limit exits 3 with one line naming the joint, the value,
# the limit and the time (files still written), within every limit exits 0.
# Usage: ik_cli.sh <bin dir> <source dir>
set -u
BIN=$1
SRC=$2
IK=$BIN/vertebra-ik
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0

# expect_bad PATTERN -- ARGS: exit status 2 and stderr containing PATTERN.
expect_bad() {
  local pattern=$1
  shift
  "$IK" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  if [[ $rc -ne 2 ]] || ! grep -q -- "$pattern" "$TMP/err"; then
    echo "FAIL: vertebra-ik $* -> exit $rc (want 2), stderr: $(cat "$TMP/err") (want '$pattern')"
    fails=$((fails + 1))
  else
    echo "ok: bad input '$pattern': $(head -c 200 "$TMP/err")"
  fi
}
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

# A small plan (trot, 0.5 m in 1 s).
# A generous budget: with the joint-space families (on by default) this trot
# takes 18 outer / 487 inner iterations, about 5 s optimized and over a minute
# in the sanitizer build.
if ! "$BIN/vertebra-solve" --out "$TMP/p" --gait trot --distance 0.5 --duration 1 --rate 100 --max-time 600 >"$TMP/solve.log" 2>&1; then
  echo "FAIL: vertebra-solve: $(tail -5 "$TMP/solve.log")"
  exit 1
fi
PLAN=$TMP/p/plan.json

# --- bad input (each exits 2 and names the field) -------------------------
expect_bad "--robot" --robot no_such_robot --plan "$PLAN"
expect_bad "--plan" --plan "$TMP/does_not_exist.json"
expect_bad "model_hash\|hash" --robot spot_rigid --plan "$PLAN"
echo '{"schema_version": 1' >"$TMP/broken.json"
expect_bad "--plan" --plan "$TMP/broken.json"
expect_bad "--base-pose: expected 6 numbers" --robot spot_articulated --base-pose 0,0,0.5,0,0 --foot LF=0.4,0.2,0
expect_bad "--base-pose: 'nan' is not finite" --robot spot_articulated --base-pose 0,0,nan,0,0,0 --foot LF=0.4,0.2,0
expect_bad "--foot: unknown foot 'XF'" --robot spot_articulated --base-pose 0,0,0.5,0,0,0 --foot XF=0.4,0.2,0
expect_bad "--foot LF: expected 3 numbers" --robot spot_articulated --base-pose 0,0,0.5,0,0,0 --foot LF=0.4,0.2
expect_bad "--torso: expected 2 numbers" --robot spot_articulated --base-pose 0,0,0.5,0,0,0 --torso 0.1 --foot LF=0.4,0.2,0
expect_bad "--rate" --plan "$PLAN" --rate -5 --out "$TMP/x.csv"
expect_bad "exactly one of" --plan "$PLAN" --trajectory "$TMP/p/trajectory.csv"
expect_bad "--robot: required" --trajectory "$TMP/p/trajectory.csv"
cut -d, -f1-5 "$TMP/p/trajectory.csv" >"$TMP/short.csv"
expect_bad "missing column" --robot spot_articulated --trajectory "$TMP/short.csv"
expect_bad "--out" --plan "$PLAN" --out "$TMP/no_such_dir/joints.csv"
expect_bad "--rate" --robot spot_articulated --trajectory "$TMP/p/trajectory.csv" --rate 0 --out "$TMP/x.csv"

# --- good runs ------------------------------------------------------------
# trajectory.csv (100 Hz) resampled to 200 Hz: 1 s -> 201 samples.
"$IK" --robot spot_articulated --trajectory "$TMP/p/trajectory.csv" --rate 200 --out "$TMP/joints_rs.csv" --quiet 2>"$TMP/err"
rc=$?
check "trajectory resampled run exits 0 or 3 (got $rc: $(cat "$TMP/err"))" test $rc -eq 0 -o $rc -eq 3
check "resampled joints.csv rows (201 + header)" test "$(wc -l <"$TMP/joints_rs.csv")" -eq 202
"$IK" --robot spot_articulated --plan "$PLAN" --rate 200 --out "$TMP/joints.csv" >"$TMP/summary_stdout.json" 2>"$TMP/err"
rc=$?
# Exit 0 exactly when the summary's verdict is "within" (else 3 and its message).
verdict=$(python3 -c 'import json,sys; b=json.load(open(sys.argv[1]))["joint_limits"]; print("0" if b["within"] else "3")' "$TMP/joints.summary.json" 2>/dev/null)
check "plan run exits as its verdict ($verdict; got $rc: $(cat "$TMP/err"))" test "$rc" = "$verdict"
check "joints.csv written" test -s "$TMP/joints.csv"
check "summary next to joints.csv" test -s "$TMP/joints.summary.json"
check "joints.csv header" grep -q '^t,torso_hind_pitch,torso_front_pitch,lf_haa,' "$TMP/joints.csv"
check "joints.csv rows (1 s at 200 Hz + header = 202 lines)" test "$(wc -l <"$TMP/joints.csv")" -eq 202
check "summary printed" grep -q '"model_accuracy"' "$TMP/summary_stdout.json"
python3 - "$TMP/joints.summary.json" <<'PY' || fails=$((fails + 1))
import json, math, sys
s = json.load(open(sys.argv[1]))
assert s["robot"]["id"] == "spot_articulated"
assert s["num_samples"] == 201
for k in ["max_joint_velocity", "position_limits", "velocity_limits", "singular", "torque", "ik"]:
    assert k in s, k
ma = s["model_accuracy"]
assert ma["at_collocation"]["count"] == 11, ma["at_collocation"]["count"]
for where in ["at_collocation", "between"]:
    for k in ["linear_max", "linear_rms", "angular_max", "angular_rms"]:
        assert math.isfinite(ma[where]["cd_vs_plan"][k])
print("ok: summary fields; CD vs plan at collocation: linear max %.3f m/s^2, angular max %.3f rad/s^2"
      % (ma["at_collocation"]["cd_vs_plan"]["linear_max"], ma["at_collocation"]["cd_vs_plan"]["angular_max"]))
PY

"$IK" --robot spot_articulated --trajectory "$TMP/p/trajectory.csv" --out "$TMP/j2.csv" --summary "$TMP/s2.json" --quiet 2>"$TMP/err"
rc=$?
check "trajectory.csv run exits 0 or 3 (got $rc: $(cat "$TMP/err"))" test $rc -eq 0 -o $rc -eq 3
check "trajectory.csv run rows (101 + header)" test "$(wc -l <"$TMP/j2.csv")" -eq 102
check "trajectory.csv run summary" test -s "$TMP/s2.json"

"$IK" --robot spot_articulated --base-pose 0,0,0.5,0,0,0 --foot LF=0.45,0.17,0 --foot RH=3,0,0 >"$TMP/q.json" 2>"$TMP/err"
rc=$?
check "single query exits 0 (got $rc: $(cat "$TMP/err"))" test $rc -eq 0
python3 - "$TMP/q.json" <<'PY' || fails=$((fails + 1))
import json, sys
q = json.load(open(sys.argv[1]))
lf, rh = q["feet"]["LF"], q["feet"]["RH"]
assert set(lf["joints"]) == {"lf_haa", "lf_hfe", "lf_kfe"}, lf
assert lf["reached"] and lf["distance"] < 1e-9, lf
assert rh["unreachable"] and rh["distance"] > 1.0, rh
assert "RF" not in q["feet"]
print("ok: single query LF", lf["q"], "RH unreachable, distance %.3f" % rh["distance"])
PY

# --- joint-limit verdict ----------------------------------------------------
# A standing plan (1 s) is within every limit of spot_articulated: exit 0. The
# same trajectory on copies of the robot whose URDF limits are scaled down
# (effort x 0.1; velocity x 1e-3; knee upper limit -0.255 -> -1.632 rad) is beyond
# them: exit 3, one line naming the joint, value, limit and time, which are
# the summary's worst; the files are written all the same.
if ! "$BIN/vertebra-solve" --out "$TMP/stand" --gait stand --distance 0 --duration 1 >"$TMP/stand.log" 2>&1; then
  echo "FAIL: vertebra-solve stand: $(tail -5 "$TMP/stand.log")"
  exit 1
fi
"$IK" --plan "$TMP/stand/plan.json" --rate 200 --quiet 2>"$TMP/err"
rc=$?
check "standing plan within every joint limit exits 0 (got $rc: $(cat "$TMP/err"))" test $rc -eq 0
check "standing plan: nothing on stderr" test ! -s "$TMP/err"
python3 - "$TMP/stand/joints.summary.json" <<'PY' || fails=$((fails + 1))
import json, sys
b = json.load(open(sys.argv[1]))["joint_limits"]
assert b["within"] is True and b["message"] == "", b
for k in ("position", "velocity", "torque", "torque_quasi_static"):
    w = b[k]
    assert 0 < w["ratio"] <= 1 and w["exceeded_samples"] == 0, (k, w)
print("ok: standing plan worst ratios: " + ", ".join("%s %s %.3f" % (k, b[k]["joint"], b[k]["ratio"])
                                           for k in ("position", "velocity", "torque", "torque_quasi_static")))
PY
SA=$SRC/config/robots/spot_articulated
for case in torque velocity position; do
  mkdir -p "$TMP/$case"
  cp "$SA.yaml" "$TMP/$case/spot_weak.yaml"
  python3 - "$SA.urdf" "$TMP/$case/spot_articulated.urdf" "$case" <<'PY'
import re, sys
src, dst, case = sys.argv[1:]
text = open(src).read()
def scale(attr, f, only=None):
    # Multiplies `attr` of every <limit> (of the joints whose name contains `only`) by f.
    global text
    def one(m):
        tag = m.group(0)
        v = float(re.search(attr + r'="([^"]+)"', tag).group(1))
        return re.sub(attr + r'="[^"]+"', '%s="%r"' % (attr, v * f), tag)
    parts = re.split(r'(<joint\b.*?</joint>)', text, flags=re.S)
    text = "".join(re.sub(r'<limit\b[^>]*>', one, p) if p.startswith("<joint") and (only is None or only in p) else p
                   for p in parts)
if case == "torque":
    scale("effort", 0.1)
elif case == "velocity":
    scale("velocity", 1e-3)
else:
    # Knee upper limit -0.255 -> -1.632 rad (and the role file's nominal knee -1.5 -> -1.7
    # to stay inside): the standing knee (-1.5 rad) is beyond it; the IK holds the knee at
    # the limit and the check reports the unbounded IK's knee angle.
    scale("upper", 6.4, "_kfe")
    role = dst.replace("spot_articulated.urdf", "spot_weak.yaml")
    yaml = open(role).read().replace("nominal: [0.0, 0.82, -1.5]", "nominal: [0.0, 0.82, -1.7]")
    open(role, "w").write(yaml)
open(dst, "w").write(text)
PY
  "$IK" --robot "$TMP/$case/spot_weak.yaml" --trajectory "$TMP/stand/trajectory.csv" --out "$TMP/$case/joints.csv" \
    --quiet 2>"$TMP/$case/err"
  rc=$?
  check "$case limits scaled down: exit 3 (got $rc: $(cat "$TMP/$case/err"))" test $rc -eq 3
  check "$case: joints.csv still written" test -s "$TMP/$case/joints.csv"
  check "$case: one line on stderr" test "$(wc -l <"$TMP/$case/err")" -eq 1
  python3 - "$TMP/$case/joints.summary.json" "$TMP/$case/err" "$case" <<'PY' || fails=$((fails + 1))
import json, re, sys
b = json.load(open(sys.argv[1]))["joint_limits"]
line = open(sys.argv[2]).read().strip()
case = sys.argv[3]
w = b[case]
assert not b["within"], b
m = re.match(r"vertebra-ik: joint limit exceeded: (\S+) (\w+) (\S+) (\S+(?: m)?) beyond (.+?) (\S+) \S+(?: m)? at t = (\S+) s", line)
assert m, line
joint, family, value, unit, what, limit, t = m.groups()
assert family == case and joint == w["joint"], (line, w)
assert abs(float(value) - w["value"]) <= 1e-3 * abs(w["value"]) + 1e-12, (value, w)
assert abs(float(limit) - w["limit"]) <= 1e-3 * abs(w["limit"]) + 1e-12, (limit, w)
assert abs(float(t) - w["t"]) <= 5e-4, (t, w)
assert w["ratio"] > 1 and w["exceeded_samples"] > 0, w
assert what == {"torque": "effort", "velocity": "velocity limit"}.get(case, w.get("bound", "") + " limit"), what
print("ok: %s: %s" % (case, line))
PY
done
# The torque case: a torso joint carries a full-body torque too (legs and segments on it).
python3 - "$TMP/torque/joints.csv" <<'PY' || fails=$((fails + 1))
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for j in ("torso_hind_pitch", "torso_front_pitch"):
    peak = max(abs(float(r["tau_" + j])) for r in rows)
    assert peak > 1.0, (j, peak)
print("ok: torso joint torques in joints.csv")
PY

if [[ $fails -ne 0 ]]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "all vertebra-ik CLI checks passed"
