#!/usr/bin/env bash
# Command-line checks of vertebra-view: a missing, incomplete or corrupt
# results folder exits with status 2, a message naming the file, and no HTML;
# a missing JavaScript library or viewer asset exits with status 1 naming it;
# a good folder (with or without joints.csv) gives one HTML file with every
# script inlined; vertebra-solve --view writes OUT/view.html.
#
# Usage (ctest): view_cli.sh <dir of the vertebra binaries> <source dir>
set -u
set -o pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <bin dir> <source dir>" >&2
  exit 2
fi
BIN_DIR=$1
SRC_DIR=$2
VIEW="$BIN_DIR/vertebra-view"
SOLVE="$BIN_DIR/vertebra-solve"
IK="$BIN_DIR/vertebra-ik"
for exe in "$VIEW" "$SOLVE" "$IK"; do
  if [[ ! -x "$exe" ]]; then
    echo "FATAL: $exe is not an executable" >&2
    exit 1
  fi
done

TMP=$(mktemp -d "${TMPDIR:-/tmp}/view_cli.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0
checks=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# A short plan to break in different ways (trot 0.4 m in 1 s, 100 Hz files).
GOOD="$TMP/good"
if ! "$SOLVE" --gait trot --distance 0.4 --duration 1.0 --max-time 60 --out "$GOOD" 2>"$TMP/solve.err"; then
  rc=$?
  if [[ ! -f "$GOOD/plan.json" ]]; then
    cat "$TMP/solve.err" >&2
    echo "FATAL: vertebra-solve wrote no plan (exit $rc)" >&2
    exit 1
  fi
fi

# fresh <name>: a copy of the good folder at $TMP/<name>, printed.
fresh() {
  rm -rf "${TMP:?}/$1"
  cp -r "$GOOD" "$TMP/$1"
  echo "$TMP/$1"
}

# expect <name> <exit code> <text in stderr> <folder> [flags...]: runs vertebra-view,
# checks the status and message, and that no view.html (nor its temporary) appeared.
expect() {
  local name=$1 want=$2 text=$3 dir=$4
  shift 4
  checks=$((checks + 1))
  local err="$TMP/$name.err"
  "$VIEW" "$dir" "$@" >/dev/null 2>"$err"
  local rc=$?
  if [[ $rc -ne $want ]]; then
    fail "$name: exit $rc, expected $want; stderr: $(cat "$err")"
  elif ! grep -qF -- "$text" "$err"; then
    fail "$name: stderr does not mention '$text': $(cat "$err")"
  fi
  if [[ -e "$dir/view.html" || -e "$dir/view.html.tmp" ]]; then
    fail "$name: an HTML file was written despite the error"
  fi
}

expect no_folder 2 "$TMP/nope" "$TMP/nope"
mkdir -p "$TMP/empty"
expect empty_folder 2 "plan.json: missing" "$TMP/empty"

d=$(fresh no_report); rm "$d/report.json"
expect no_report 2 "report.json: missing" "$d"
d=$(fresh no_trajectory); rm "$d/trajectory.csv"
expect no_trajectory 2 "trajectory.csv: missing" "$d"
d=$(fresh bad_plan); head -c 300 "$GOOD/plan.json" >"$d/plan.json"
expect truncated_plan 2 "plan.json" "$d"
d=$(fresh bad_plan_field); sed -i 's/"duration"/"durationX"/' "$d/plan.json"
expect plan_missing_field 2 "layout.duration" "$d"
d=$(fresh bad_report); echo '{"status": ' >"$d/report.json"
expect corrupt_report 2 "report.json: not valid JSON" "$d"
d=$(fresh report_no_status); echo '{"success": true}' >"$d/report.json"
expect report_without_status 2 "report.json: missing field 'status'" "$d"
d=$(fresh bad_csv); sed -i '3s/^[^,]*,[^,]*/0.01,abc/' "$d/trajectory.csv"
expect corrupt_trajectory 2 "trajectory.csv" "$d"
d=$(fresh short_csv); head -n 5 "$GOOD/trajectory.csv" >"$d/trajectory.csv"
expect trajectory_of_another_plan 2 "trajectory.csv" "$d"
d=$(fresh bad_dense); printf 't,dynamics\n0,0.1\n0.5,oops\n' >"$d/dense.csv"
expect corrupt_dense 2 "dense.csv" "$d"
d=$(fresh bad_joints); printf 't,foo\n0,1\n1,2\n' >"$d/joints.csv"
expect joints_missing_column 2 "joints.csv" "$d"
d=$(fresh short_joints)
"$IK" --plan "$d/plan.json" --rate 200 --out "$d/joints.csv" --quiet --no-model-accuracy || [[ $? -eq 3 ]] || fail "vertebra-ik failed"
head -n 50 "$d/joints.csv" >"$d/j.tmp" && mv "$d/j.tmp" "$d/joints.csv"
expect joints_of_another_plan 2 "joints.csv" "$d"
d=$(fresh bad_summary)
"$IK" --plan "$d/plan.json" --rate 200 --out "$d/joints.csv" --quiet --no-model-accuracy || [[ $? -eq 3 ]] || fail "vertebra-ik failed"
echo '[1,' >"$d/joints.summary.json"
expect corrupt_joints_summary 2 "joints.summary.json" "$d"
expect missing_joints_flag 2 "joints.csv" "$GOOD" --joints "$TMP/none.csv"
expect bad_flag 2 "--pose-rate" "$GOOD" --pose-rate 0

# Environment: libraries and assets are named when absent (exit 1).
checks=$((checks + 1))
VERTEBRA_JS_DIR="$TMP/nojs" "$VIEW" "$GOOD" >/dev/null 2>"$TMP/nojs.err"
rc=$?
if [[ $rc -ne 1 ]] || ! grep -qF "three.min.js" "$TMP/nojs.err" || ! grep -qF "libjs-three" "$TMP/nojs.err"; then
  fail "missing three.js: exit $rc, stderr: $(cat "$TMP/nojs.err")"
fi
[[ -e "$GOOD/view.html" ]] && fail "missing three.js: view.html written"
checks=$((checks + 1))
VERTEBRA_VIEW_DIR="$TMP/noassets" "$VIEW" "$GOOD" >/dev/null 2>"$TMP/noassets.err"
rc=$?
if [[ $rc -ne 1 ]] || ! grep -qF "viewer-core.js" "$TMP/noassets.err"; then
  fail "missing assets: exit $rc, stderr: $(cat "$TMP/noassets.err")"
fi

# Good folders: no joints.csv (IK in process), then with joints.csv and --out.
# The page must reference nothing outside itself (no src= or href= to files).
check_html() {
  local name=$1 html=$2
  checks=$((checks + 1))
  if [[ ! -s "$html" ]]; then
    fail "$name: $html not written"
    return
  fi
  if grep -qE '<script[^>]* src=|<link[^>]* href=' "$html"; then
    fail "$name: $html loads external files"
  fi
  for marker in 'REVISION' 'OrbitControls' 'Chart.js v' 'vertebra-data' 'window.vertebraView'; do
    grep -qF "$marker" "$html" || fail "$name: $html lacks '$marker' (not inlined)"
  done
}
if ! "$VIEW" "$GOOD" >"$TMP/ok.out" 2>"$TMP/ok.err"; then
  fail "good folder without joints.csv: exit $?: $(cat "$TMP/ok.err")"
fi
check_html no_joints "$GOOD/view.html"
grep -qF "in-process IK" "$GOOD/view.html" || fail "no_joints: the page does not say the IK ran in process"
"$IK" --plan "$GOOD/plan.json" --rate 1000 --out "$GOOD/joints.csv" --quiet --no-model-accuracy || [[ $? -eq 3 ]] || fail "vertebra-ik failed"
if ! "$VIEW" "$GOOD" --out "$TMP/elsewhere.html" >"$TMP/ok2.out" 2>"$TMP/ok2.err"; then
  fail "good folder with joints.csv: exit $?: $(cat "$TMP/ok2.err")"
fi
check_html with_joints "$TMP/elsewhere.html"
grep -qF "$GOOD/joints.csv" "$TMP/elsewhere.html" || fail "with_joints: the page does not name joints.csv"

# vertebra-solve --view.
checks=$((checks + 1))
"$SOLVE" --gait trot --distance 0.3 --duration 0.8 --max-time 60 --out "$TMP/solved" --view 2>"$TMP/sv.err"
rc=$?
if [[ $rc -ne 0 && $rc -ne 3 && $rc -ne 4 ]]; then
  fail "vertebra-solve --view: exit $rc: $(cat "$TMP/sv.err")"
fi
check_html solve_view "$TMP/solved/view.html"
grep -qF "view: $TMP/solved/view.html" "$TMP/sv.err" || fail "vertebra-solve --view does not print the path"

# vertebra-client plan --view, against a real vertebra-server on a private DDS
# domain (loopback; skipped when the service layer is not built).
if [[ -x "$BIN_DIR/vertebra-server" && -x "$BIN_DIR/vertebra-client" ]]; then
  checks=$((checks + 1))
  # shellcheck source=../support/test_domain.sh
  source "$(dirname "${BASH_SOURCE[0]}")/../support/test_domain.sh"
  claim_test_domain 29 || exit 1
  domain=$CLAIMED_DOMAIN
  "$BIN_DIR/vertebra-server" --config "$SRC_DIR/config/server.yaml" --domain "$domain" --workers 1 \
    >"$TMP/server.log" 2>&1 &
  server_pid=$!
  timeout 120 "$BIN_DIR/vertebra-client" --domain "$domain" plan --gait trot --distance 0.3 --duration 0.8 \
    --out "$TMP/client" --view >"$TMP/client.out" 2>&1
  rc=$?
  kill "$server_pid" 2>/dev/null
  wait "$server_pid" 2>/dev/null
  if [[ $rc -ne 0 && $rc -ne 3 && $rc -ne 4 ]]; then
    fail "vertebra-client plan --view: exit $rc: $(cat "$TMP/client.out")"
  fi
  check_html client_view "$TMP/client/view.html"
  grep -qF "view: $TMP/client/view.html" "$TMP/client.out" || fail "vertebra-client --view does not print the path"
fi

# Installed: cmake --install puts the viewer's files in share/vertebra/view, and
# the installed vertebra-view finds them next to its bin/ (source tree hidden by
# pointing VERTEBRA_VIEW_DIR at the installed folder, as a relocated install would).
checks=$((checks + 1))
if cmake --install "$BIN_DIR" --prefix "$TMP/prefix" >"$TMP/install.log" 2>&1; then
  for f in viewer-core.js viewer-meshes.js viewer-scene.js viewer-plots.js viewer-report.js viewer-playback.js \
    viewer.css template.html vertebra-view-browser.py; do
    [[ -s "$TMP/prefix/share/vertebra/view/$f" ]] || fail "install: share/vertebra/view/$f missing"
  done
  VERTEBRA_VIEW_DIR="$TMP/prefix/share/vertebra/view" LD_LIBRARY_PATH="$TMP/prefix/lib" \
    "$TMP/prefix/bin/vertebra-view" "$GOOD" --out "$TMP/installed.html" >"$TMP/inst.out" 2>&1 \
    || fail "installed vertebra-view: $(cat "$TMP/inst.out")"
  grep -qF "$TMP/prefix/share/vertebra/view/viewer-core.js" "$TMP/inst.out" \
    || fail "installed vertebra-view did not use the installed assets: $(cat "$TMP/inst.out")"
  check_html installed "$TMP/installed.html"
else
  fail "cmake --install failed: $(tail -5 "$TMP/install.log")"
fi

echo "$checks checks, $failures failures"
[[ $failures -eq 0 ]]
