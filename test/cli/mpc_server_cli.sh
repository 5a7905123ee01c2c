#!/usr/bin/env bash
# vertebra-mpc --server (issue 14): the receding-horizon loop with every replan sent to
# a real vertebra-server process over DDS (UDP loopback), warm-started by id from the
# server's cache. The server is killed (SIGKILL) mid-loop and a new one of the same
# name started: the replan in flight gets no reply (the robot goes on along the plan
# in force), the next one names a plan the new server never saw and is solved from a
# cold start that says so, and the replans after it are warm again. Whether the goal
# is reached is printed, not asserted: the missed replan perturbs the loop (the robot
# follows an older plan for a period), and the warm-started loop does not always
# recover from that yet (issue 14 notes; the unperturbed loop is mpc_cli.sh's).
# Also: bad flags exit 2 naming the flag, no server exits 7.
# The loop is the straight trot of mpc_cli.sh, shorter (0.6 m at 0.5 m/s, families
# off). No timing assertions. Not run under the sanitizers (a solve loop; service layer off there).
#
# Usage (ctest): mpc_server_cli.sh <dir of the vertebra binaries> <source dir>
set -u
set -o pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <bin dir> <source dir>" >&2
  exit 2
fi
BIN=$1
SRC=$2
MPC="$BIN/vertebra-mpc"
SERVER="$BIN/vertebra-server"
if [[ ! -x "$MPC" ]]; then
  echo "FATAL: $MPC is not an executable" >&2
  exit 1
fi
CLI_NAME=mpc_server_cli
# shellcheck source=../support/cli_expect.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_expect.sh"
SERVER_PIDS=()
MPC_PID=""
cleanup() {
  local pid
  [[ -n "$MPC_PID" ]] && kill -TERM "$MPC_PID" 2>/dev/null
  for pid in "${SERVER_PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${SERVER_PIDS[@]}"; do
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  [[ -n "${KEEP_TMP:-}" ]] || rm -rf "$TMP"
}
trap cleanup EXIT

expect() { expect_run 120 "$MPC" "$@"; }

if [[ ! -x "$SERVER" ]]; then
  expect no_service 2 "built without the DDS service layer" -- --server x --out "$TMP/o"
  echo "service layer not built: the checks with a server are skipped"
  exit $((failures > 0))
fi

# A domain of this test alone, and a second, empty one for the no-server checks
# (claimed like the service tests' domains: test/support/test_domain.sh).
# shellcheck source=../support/test_domain.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_domain.sh"
claim_test_domain 11 || exit 1
DOMAIN=$CLAIMED_DOMAIN
claim_test_domain 121 || exit 1
EMPTY_DOMAIN=$CLAIMED_DOMAIN
PROFILE=(--profiles "$SRC/config/fastdds_profiles.xml" --profile-name vertebra_udp_loopback)
NAME=mpc-$$

expect curves_only 2 "--curves-only" -- --server "$NAME" --curves-only --out "$TMP/o"
expect discovery_zero 2 "--discovery-timeout" -- --server "$NAME" --discovery-timeout 0 --out "$TMP/o"
expect domain_range 2 "--domain" -- --server "$NAME" --domain 300 --out "$TMP/o"
expect no_server 7 "no plan server" -- --server "$NAME" --domain "$EMPTY_DOMAIN" "${PROFILE[@]}" \
  --discovery-timeout 1 --out "$TMP/o"

# vertebra-bench --replan's flags (the benchmark itself is not a test).
if [[ -x "$BIN/vertebra-bench" ]]; then
  expect_run 60 "$BIN/vertebra-bench" bench_period 2 "--period" -- --replan --period 0
  expect_run 60 "$BIN/vertebra-bench" bench_speed 2 "--speed" -- --replan --speed nan
  expect_run 60 "$BIN/vertebra-bench" bench_domain 2 "--domain" -- --replan --domain 999
  expect_run 60 "$BIN/vertebra-bench" bench_no_server 7 "no plan server 'nobody'" -- --replan --distance 0.2 \
    --server nobody --domain "$EMPTY_DOMAIN" --server-timeout 1 --out "$TMP/bench.json"
fi

start_server() {
  # --lifetime-s bounds a server that outlives this script.
  "$SERVER" --config "$SRC/config/server.yaml" --domain "$DOMAIN" --name "$NAME" --workers 1 \
    --profiles "$SRC/config/fastdds_profiles.xml" --profile-name vertebra_udp_loopback \
    --lifetime-s 600 >"$TMP/server$1.out" 2>"$TMP/server$1.log" &
  SERVER_PIDS+=($!)
  for _ in $(seq 600); do grep -q '^READY ' "$TMP/server$1.out" 2>/dev/null && break; sleep 0.1; done
  if ! grep -q '^READY ' "$TMP/server$1.out"; then
    echo "FATAL: server $1 did not get ready within 60 s; its log:" >&2
    cat "$TMP/server$1.log" >&2
    exit 1
  fi
}
start_server 1

printf 'gait: trot\njoint_limits: {leg_position: false, leg_velocity: false, leg_torque: false, torso_torque: false}\n' \
  >"$TMP/no_joint_families.yaml"
timeout 600 "$MPC" --config "$TMP/no_joint_families.yaml" --goal-x 0.6 --speed 0.5 --max-sim-time 4 --period 0.05 --horizon 1 \
  --replan-time 30 --server "$NAME" --domain "$DOMAIN" "${PROFILE[@]}" --out "$TMP/loop" \
  >"$TMP/loop.stdout" 2>"$TMP/loop.stderr" &
MPC_PID=$!
# After 6 replans: kill the server and start another of the same name.
for _ in $(seq 1200); do
  [[ $(grep -c '^vertebra-mpc: t ' "$TMP/loop.stderr") -ge 6 ]] && break
  kill -0 "$MPC_PID" 2>/dev/null || break
  sleep 0.1
done
kill -KILL "${SERVER_PIDS[0]}"
wait "${SERVER_PIDS[0]}" 2>/dev/null
echo "ok: server 1 killed after $(grep -c '^vertebra-mpc: t ' "$TMP/loop.stderr") replans"
start_server 2
wait "$MPC_PID"
rc=$?
MPC_PID=""
if [[ $rc -ne 0 && $rc -ne 3 ]]; then
  fail "loop: exit $rc, expected 0 (goal reached) or 3 (not reached); stderr:"
  tail -n 15 "$TMP/loop.stderr" | sed 's/^/    /' >&2
else
  python3 - "$TMP/loop" <<'PY' || fail "loop: outputs"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
assert s["replanner"].startswith("server '"), s["replanner"]
rows = list(csv.DictReader(open(d + "/replans.csv")))
assert len(rows) == s["replans"] and len(rows) >= 12, len(rows)
notes = [r["warm_note"] for r in rows]
assert notes[0] == "cold start", notes[0]
fallback = [i for i, n in enumerate(notes) if n.startswith("cold start: no cached plan '")]
assert len(fallback) == 1, [n for n in notes if n.startswith("cold")]
k = fallback[0]
assert k >= 6 and rows[k]["warm"] == "0" and rows[k]["inner_iterations"] != "0", rows[k]
# Before the restart every replan with a reply was warm from the server's cache; after
# the fallback, warm again (from the new server's plans).
for r in rows[1:k]:
    assert r["warm_note"].startswith("warm start from '") or r["status"].startswith("no reply"), r
after = rows[k + 1:]
assert after and all(r["warm_note"].startswith("warm start from '") for r in after), [r["warm_note"] for r in after]
lost = [r for r in rows if r["status"].startswith("no reply")]
print("ok: loop: %d replans, %d without a reply (server killed), cold fallback at replan %d (%s): %s; goal reached: %s" %
      (len(rows), len(lost), k, rows[k]["status"], notes[k][:90], s["goal_reached"]))
PY
fi

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "all vertebra-mpc --server checks passed"
