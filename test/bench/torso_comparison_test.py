#!/usr/bin/env python3
"""Checks of `vertebra-bench --torso-comparison` (issue 17).

  torso_comparison_test.py run BIN_DIR OUT_DIR
      runs the comparison (cycle rule fixed, bound at 4, 5 and 6 m, articulated
      and rigid: 6 solves, max-time 12 s each) into OUT_DIR, plus bad-flag checks.
  torso_comparison_test.py consistency OUT_DIR
      every comparison row agrees with its plan's report.json and
      joints.summary.json (consistency, not a particular outcome).
  torso_comparison_test.py measures OUT_DIR
      the physical measures of one plan recomputed here from its trajectory.csv
      and joints.csv (Python csv, independent of the C++ code) agree to 1e-9.
Python 3 standard library only.
"""
import csv
import importlib.util
import json
import math
import os
import subprocess
import sys

FEET = ["LF", "RF", "LH", "RH"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def close(a, b, what, tol=1e-9):
    if a is None or b is None:
        if a is not b:
            fail("%s: %r vs %r" % (what, a, b))
        return
    if abs(a - b) > tol * max(1.0, abs(a), abs(b)):
        fail("%s: %.17g vs %.17g" % (what, a, b))


def run(bin_dir, out_dir):
    exe = os.path.join(bin_dir, "vertebra-bench")
    # Bad input names the flag and exits 2 (before any solve).
    for args, word in [(["--rules", "sometimes"], "--rules"), (["--modes", "bendy"], "--modes"),
                       (["--gaits", "hop"], "--gaits"), (["--max-time", "0"], "--max-time"),
                       (["--distances", "-1"], "--distances")]:
        p = subprocess.run([exe, "--torso-comparison", "--out-dir", out_dir + "_bad"] + args,
                           capture_output=True, text=True)
        if p.returncode != 2 or word not in p.stderr:
            fail("%s: exit %d, stderr %r" % (args, p.returncode, p.stderr))
    p = subprocess.run([exe, "--torso-comparison", "--gaits", "bound", "--distances", "4,5,6", "--rules", "fixed",
                        "--max-time", "12", "--threads", "1", "--out-dir", out_dir], capture_output=True, text=True)
    print(p.stdout)
    print(p.stderr, file=sys.stderr)
    if p.returncode != 0:
        fail("comparison exited %d" % p.returncode)
    data = json.load(open(os.path.join(out_dir, "comparison.json")))
    if len(data["cells"]) != 6:
        fail("expected 6 cells, got %d" % len(data["cells"]))
    html = open(os.path.join(out_dir, "comparison.html")).read()
    if "new Chart" not in html or '"cells"' not in html:
        fail("comparison.html lacks the charts or the data")
    # The page in real headless chromium (the viewer's driver): every chart built, no console error.
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    spec = importlib.util.spec_from_file_location(
        "vertebra_view_browser", os.path.join(src, "tools", "view", "vertebra-view-browser.py"))
    vb = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(vb)
    with vb.Browser(width=1400, height=1000) as b:
        b.open(os.path.join(out_dir, "comparison.html"))
        attrs = b.attributes()
        if b.console_errors:
            fail("comparison.html: console errors %s" % b.console_errors)
        if attrs.get("charts") != "10":
            fail("comparison.html: %s charts, expected 10 (one rule)" % attrs.get("charts"))
        n_sets = b.evaluate("Object.values(Chart.instances).map(function(c){return c.data.datasets.length;})")
        if n_sets != [2] * 10:
            fail("comparison.html: datasets per chart %r, expected 2 (articulated, rigid)" % n_sets)
        dashed = b.evaluate("Object.values(Chart.instances)[0].data.datasets.map(function(d){return d.borderDash.length;})")
        if dashed != [0, 2]:
            fail("comparison.html: articulated solid, rigid dashed expected, got %r" % dashed)
        b.screenshot(os.path.join(out_dir, "comparison.png"))
    # The printed table has one row per cell.
    rows = [l for l in p.stdout.splitlines() if l.startswith("fixed ")]
    if len(rows) != 6:
        fail("expected 6 table rows, got %d" % len(rows))
    print("ok: 6 cells, table, plots")


def load(out_dir):
    return json.load(open(os.path.join(out_dir, "comparison.json")))


def consistency(out_dir):
    data = load(out_dir)
    if len(data["cells"]) != 6:
        fail("expected 6 cells (run the setup first)")
    seen = set()
    for c in data["cells"]:
        name = "%s %s %g %s" % (c["rule"], c["gait"], c["distance_m"], c["mode"])
        seen.add((c["distance_m"], c["mode"]))
        rep = json.load(open(os.path.join(c["dir"], "report.json")))
        if c["status"] != rep["status"]:
            fail(name + ": status %s vs report %s" % (c["status"], rep["status"]))
        if c["dense_passed"] != rep["dense"]["passed"]:
            fail(name + ": dense_passed")
        if c["success"] != (rep["status"] == "success" and rep["dense"]["passed"]):
            fail(name + ": success")
        if c["timed_out"] != (rep["status"] == "time_limit"):
            fail(name + ": timed_out")
        if c["outer_iterations"] != rep["iterations"]["outer"] or c["inner_iterations"] != rep["iterations"]["inner"]:
            fail(name + ": iterations")
        close(c["solve_time_s"], rep["solve_time_s"], name + ": solve_time_s", 0.0)
        fams = {k: v["max"] for k, v in rep["violations"].items() if isinstance(v, dict) and "max" in v}
        if fams:
            close(c["max_violation"], max(fams.values()), name + ": max_violation", 0.0)
            if fams[c["worst_family"]] != c["max_violation"]:
                fail(name + ": worst_family %s" % c["worst_family"])
        plan = json.load(open(os.path.join(c["dir"], "plan.json")))
        if plan["robot"]["rigid"] != (c["mode"] == "rigid"):
            fail(name + ": plan.json robot.rigid does not match the mode")
        if plan["problem"]["gait_cycle"]["rule"] != c["rule"]:
            fail(name + ": plan.json problem gait_cycle.rule %r" % plan["problem"]["gait_cycle"]["rule"])
        s = json.load(open(os.path.join(c["dir"], "joints.summary.json")))
        l = c["joint_limits"]
        if l["position_violations"] != s["position_limits"]["violations"]:
            fail(name + ": position violations")
        if l["velocity_violations"] != s["velocity_limits"]["violations"]:
            fail(name + ": velocity violations")
        if l["torque_violations"] != s["torque"]["violations"]:
            fail(name + ": torque violations")
        if l["within_limits"] != (l["position_violations"] == 0 and l["velocity_violations"] == 0 and
                                  l["torque_violations"] == 0):
            fail(name + ": within_limits")
        close(l["peak_torque_ratio"], s["torque"]["worst_ratio"], name + ": peak torque ratio", 0.0)
        m = c["measures"]
        if m["torso_positive_work_J"] is None or not m["torso_positive_work_J"] >= 0.0:
            fail(name + ": torso work %r: expected a number >= 0" % m["torso_positive_work_J"])
        if c["mode"] == "rigid" and m["torso_positive_work_J"] != 0.0:
            fail(name + ": rigid plan has torso work %g" % m["torso_positive_work_J"])
        if c["mode"] == "rigid" and m["torso_max_range_rad"] != 0.0:
            fail(name + ": rigid plan uses torso range %g" % m["torso_max_range_rad"])
        print("ok: %s: %s dense=%s inner=%d" % (name, c["status"], c["dense_passed"], c["inner_iterations"]))
    if seen != {(d, m) for d in (4.0, 5.0, 6.0) for m in ("articulated", "rigid")}:
        fail("cells are not bound 4, 5, 6 m x both modes: %r" % sorted(seen))


def read_csv(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = [h.strip() for h in next(r)]
        cols = {h: [] for h in head}
        for row in r:
            if not row:
                continue
            for h, v in zip(head, row):
                cols[h].append(float(v))
    return cols


def measures(out_dir):
    data = load(out_dir)
    # One plan: the articulated bound at 4 m (any cell with files would do).
    c = next(c for c in data["cells"] if c["mode"] == "articulated" and c["distance_m"] == 4.0)
    tr = read_csv(os.path.join(c["dir"], "trajectory.csv"))
    jn = read_csv(os.path.join(c["dir"], "joints.csv"))
    m = c["measures"]
    n = len(tr["t"])
    peak_all = 0.0
    for F in FEET:
        mags = [math.sqrt(x * x + y * y + z * z) for x, y, z in zip(tr[F + "_fx"], tr[F + "_fy"], tr[F + "_fz"])]
        close(max(mags), m["feet"][F]["peak_force_N"], F + " peak force")
        close(math.sqrt(sum(a * a for a in mags) / n), m["feet"][F]["rms_force_N"], F + " rms force")
        peak_all = max(peak_all, max(mags))
    close(peak_all, m["peak_force_N"], "peak force")
    close(max(abs(v) for v in tr["dpitch"]), m["peak_pitch_rate_rad_s"], "peak pitch rate")
    duty = sum(sum(1 for v in tr[F + "_contact"] if v > 0.5) / n for F in FEET) / 4
    close(duty, m["duty_factor"], "duty factor")
    strides = []
    for F in FEET:
        c_ = tr[F + "_contact"]
        tds = [(tr[F + "_x"][k], tr[F + "_y"][k]) for k in range(1, n) if c_[k] > 0.5 and c_[k - 1] <= 0.5]
        strides += [math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(tds, tds[1:])]
    close(sum(strides) / len(strides) if strides else None, m["stride_length_m"], "stride length")
    # Positive leg work: every leg joint's tau_ column (torso joints have one too), trapezoid of max(0, tau * qd).
    torso = set(json.load(open(os.path.join(c["dir"], "joints.summary.json")))["torso_joints"])
    t = jn["t"]
    work = 0.0
    for h in jn:
        if not h.startswith("tau_") or h[4:] in torso:
            continue
        j = h[4:]
        p = [max(0.0, a * b) for a, b in zip(jn[h], jn["d_" + j])]
        work += sum(0.5 * (p[k] + p[k + 1]) * (t[k + 1] - t[k]) for k in range(len(t) - 1))
    if not work > 0.0:
        fail("leg work is %g: expected positive" % work)
    close(work, m["leg_positive_work_J"], "leg positive work")
    # Positive torso work: the same integral over the torso joints only.
    torso_work = 0.0
    for j in torso:
        p = [max(0.0, a * b) for a, b in zip(jn["tau_" + j], jn["d_" + j])]
        torso_work += sum(0.5 * (p[k] + p[k + 1]) * (t[k + 1] - t[k]) for k in range(len(t) - 1))
    if not torso:
        fail("articulated plan without torso joints in joints.summary.json")
    if not torso_work > 0.0:
        fail("torso work is %g: expected positive for an articulated plan" % torso_work)
    close(torso_work, m["torso_positive_work_J"], "torso positive work")
    if abs(jn["t"][-1] - tr["t"][-1]) > 0 or len(t) != n:
        fail("joints.csv and trajectory.csv rows differ")
    print("ok: measures of %s agree to 1e-9 (peak force %.3f N, leg work %.6f J, torso work %.6f J)" %
          (c["dir"], peak_all, work, torso_work))


if __name__ == "__main__":
    mode = sys.argv[1]
    if mode == "run":
        run(sys.argv[2], sys.argv[3])
    elif mode == "consistency":
        consistency(sys.argv[2])
    elif mode == "measures":
        measures(sys.argv[2])
    else:
        fail("unknown mode " + mode)
