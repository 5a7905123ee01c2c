#!/usr/bin/env bash
# vertebra-bench --sweep --servers N: the Figure 5-2 grid fanned out over DDS.
#  - bad values of --servers / --domain / --server-timeout / --in-flight exit 2
#    naming the flag (any build); without the service layer --servers exits 2
#    saying so, and the remaining checks are skipped;
#  - two vertebra-server processes (1 worker, queue 1 each) on a domain derived
#    from this shell's PID: every cell gets a status, both servers answer, each
#    cell is answered exactly once (cross-checked against the servers' request
#    logs), and the statuses and iterations equal an in-process sweep of the
#    same cells with the same thread count (1: the servers' threads_per_job);
#  - more requests in flight than the servers can queue: "busy" replies happen
#    and are retried, and still every cell is answered exactly once;
#  - fewer servers than asked for: exit 7 with the "no server" message within
#    the timeout.
# Usage (ctest): sweep_servers.sh <dir of the vertebra binaries> <source dir>
set -u

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <bin dir> <source dir>" >&2
  exit 2
fi
BIN=$1
SRC=$2
BENCH=$BIN/vertebra-bench
SERVER=$BIN/vertebra-server
if [[ ! -x "$BENCH" ]]; then
  echo "FATAL: $BENCH is not an executable (VERTEBRA_BUILD_BENCH=OFF?)" >&2
  exit 1
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sweep_servers.XXXXXX")
SERVER_PIDS=()
cleanup() {
  local pid
  for pid in "${SERVER_PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${SERVER_PIDS[@]}"; do
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  rm -rf "$TMP"
}
trap cleanup EXIT

fails=0
fail() {
  echo "FAIL: $*"
  fails=$((fails + 1))
}
ok() { echo "ok: $*"; }
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }  # seconds since $1

# expect_bad PATTERN -- ARGS: exit status 2 and stderr containing PATTERN (fixed string).
expect_bad() {
  local pattern=$1
  shift
  [[ "$1" == "--" ]] && shift
  timeout 60 "$BENCH" --sweep "$@" >"$TMP/bad.out" 2>"$TMP/bad.err"
  local rc=$?
  if [[ $rc -ne 2 ]] || ! grep -qF -- "$pattern" "$TMP/bad.err"; then
    fail "vertebra-bench --sweep $* -> exit $rc (want 2), stderr: $(cat "$TMP/bad.err") (want '$pattern')"
  else
    ok "bad input '$*': $(head -n 1 "$TMP/bad.err")"
  fi
}

SMALL=(--gaits trot --distances 1 --headline-runs 0 --out "$TMP/bad.json")
expect_bad "--servers: must be an integer" -- --servers 0 "${SMALL[@]}"
expect_bad "--servers: must be an integer" -- --servers -1 "${SMALL[@]}"
expect_bad "--servers: must be an integer" -- --servers abc "${SMALL[@]}"
expect_bad "--servers: must be an integer" -- --servers 1.5 "${SMALL[@]}"
expect_bad "--domain: must be an integer in 0..232" -- --servers 1 --domain 233 "${SMALL[@]}"
expect_bad "--domain: must be an integer in 0..232" -- --servers 1 --domain x "${SMALL[@]}"
expect_bad "--server-timeout: must be" -- --servers 1 --server-timeout 0 "${SMALL[@]}"
expect_bad "--server-timeout: must be" -- --servers 1 --server-timeout nan "${SMALL[@]}"
expect_bad "--in-flight: must be an integer" -- --servers 1 --in-flight 0 "${SMALL[@]}"
expect_bad "--domain: only with --servers" -- --domain 3 "${SMALL[@]}"
expect_bad "--servers: nothing to send with --no-grid" -- --servers 1 --no-grid "${SMALL[@]}"

if [[ ! -x "$SERVER" ]]; then
  # A build without the service layer: --servers must say so.
  expect_bad "built without the DDS service layer" -- --servers 2 "${SMALL[@]}"
  echo "service layer not built: the checks with servers are skipped"
  [[ $fails -eq 0 ]] && echo "PASS" || echo "$fails check(s) failed"
  exit $((fails > 0))
fi
if ! command -v python3 >/dev/null; then
  echo "FATAL: python3 is needed to read the results JSON" >&2
  exit 1
fi

# A domain of this test alone, and a second, empty one for the no-server checks
# (claimed like the service tests' domains: test/support/test_domain.sh).
# shellcheck source=../support/test_domain.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_domain.sh"
claim_test_domain 7 || exit 1
DOMAIN=$CLAIMED_DOMAIN
claim_test_domain 117 || exit 1
EMPTY_DOMAIN=$CLAIMED_DOMAIN
A=sweep-a-$$
B=sweep-b-$$
for name in "$A" "$B"; do
  # --lifetime-s bounds a server that outlives this script (e.g. the script got SIGKILL).
  "$SERVER" --config "$SRC/config/server.yaml" --domain "$DOMAIN" --name "$name" --workers 1 --queue 1 \
    --lifetime-s 800 >"$TMP/$name.out" 2>"$TMP/$name.log" &
  SERVER_PIDS+=($!)
done
for name in "$A" "$B"; do
  for _ in $(seq 600); do grep -q '^READY ' "$TMP/$name.out" 2>/dev/null && break; sleep 0.1; done
  if ! grep -q '^READY ' "$TMP/$name.out"; then
    echo "FATAL: server $name did not get ready within 60 s; its log:" >&2
    cat "$TMP/$name.log" >&2
    exit 1
  fi
done
ok "servers $A and $B ready on DDS domain $DOMAIN"

# check_run JSON EXPECTED_CELLS: every cell once with a status, both servers
# answered, each request answered exactly once (the servers' logs agree), and
# busy replies add up. Prints the number of busy replies.
check_run() {
  python3 - "$1" "$2" "$A" "$B" "$TMP/$A.log" "$TMP/$B.log" <<'PY'
import json, re, sys
path, expected, a, b, log_a, log_b = sys.argv[1:7]
res = json.load(open(path))
grid, remote = res["grid"], res["remote"]
want = set()
for cell in expected.split(";"):
    gait, dist, mode = cell.split(",")
    want.add((gait, float(dist), mode))
got = [(r["gait"], float(r["distance_m"]), r["mode"]) for r in grid]
assert len(got) == len(set(got)), "a cell appears twice: %s" % got
assert set(got) == want, "cells %s, want %s" % (sorted(got), sorted(want))
for r in grid:
    assert isinstance(r["status"], str) and r["status"], "no status: %s" % r
    assert r["status"] not in ("busy", "no_server", "no_reply"), "unanswered: %s" % r
    assert r["server"] in (a, b), "answered by %r" % r["server"]
    assert r["attempts"] >= 1
    assert r["solve_time_s"] > 0 and r["wall_time_s"] >= r["solve_time_s"], r
per = remote["requests_per_server"]
assert per.get(a, 0) >= 1 and per.get(b, 0) >= 1, "requests per server %s" % per
assert sum(per.values()) == len(grid), per
assert remote["answered"] == len(grid) == remote["cells"]
ids = [r["request_id"] for r in grid]
assert len(set(ids)) == len(ids), "request ids repeat: %s" % ids
client = ids[0].split("-", 1)[1]
# Server log: "... request <client id> <request id> kind=plan status=<code> (...) ..."
line = re.compile(r" request (\S+) (\S+) kind=plan status=(\d+) ")
final = {}   # request id -> [servers that answered it with a result]
busy = 0
for server, log in ((a, log_a), (b, log_b)):
    for m in line.finditer(open(log).read()):
        _, rid, code = m.groups()
        if not rid.endswith("-" + client):
            continue  # another run's client
        if code == "5":
            busy += 1
        else:
            final.setdefault(rid, []).append(server)
for r in grid:
    assert final.get(r["request_id"]) == [r["server"]], \
        "request %s: answered by %s per the logs, row says %s" % (r["request_id"], final.get(r["request_id"]), r["server"])
assert len(final) == len(grid), "the servers answered %d requests of this run, %d rows" % (len(final), len(grid))
assert busy == remote["busy_replies"], "logs: %d busy replies, JSON %d" % (busy, remote["busy_replies"])
assert sum(r["attempts"] for r in grid) == len(grid) + busy == remote["requests_sent"]
print(busy)
PY
}

# --- the brief's run: trot 1 and 2 m, default in-flight (2 x 2) ------------
CELLS="trot,1,rigid;trot,1,articulated;trot,2,rigid;trot,2,articulated"
start=$(date +%s.%N)
timeout 600 "$BENCH" --sweep --servers 2 --domain "$DOMAIN" --server-timeout 30 --gaits trot --distances 1,2 \
  --max-time 60 --threads 1 --headline-runs 0 --out "$TMP/remote.json" >"$TMP/remote.out" 2>"$TMP/remote.err"
rc=$?
echo "remote sweep (exit $rc, $(elapsed "$start") s):"
sed 's/^/    /' "$TMP/remote.out"
if [[ $rc -ne 0 ]]; then
  fail "remote sweep exit $rc; stderr: $(cat "$TMP/remote.err")"
else
  if busy=$(check_run "$TMP/remote.json" "$CELLS"); then
    ok "remote sweep: 4 cells, each answered once, both servers used (busy replies: $busy)"
  else
    fail "remote sweep JSON checks"
  fi
  grep -q "  server$" "$TMP/remote.out" && ok "table has a server column" || fail "no server column in the table"
  grep -q "^requests per server: .*$A [0-9]" "$TMP/remote.out" && grep -q "^requests per server: .*$B [0-9]" \
    "$TMP/remote.out" && grep -q "wall [0-9.]* s$" "$TMP/remote.out" && ok "summary line" ||
    fail "summary line missing or incomplete"
fi

# --- the same cells in this process: same status and iterations ------------
timeout 600 "$BENCH" --sweep --gaits trot --distances 1,2 --max-time 60 --threads 1 --headline-runs 0 \
  --out "$TMP/local.json" >"$TMP/local.out" 2>"$TMP/local.err"
rc=$?
if [[ $rc -ne 0 ]]; then
  fail "local sweep exit $rc; stderr: $(cat "$TMP/local.err")"
elif python3 - "$TMP/local.json" "$TMP/remote.json" <<'PY'
import json, math, sys
local = {(r["gait"], r["distance_m"], r["mode"]): r for r in json.load(open(sys.argv[1]))["grid"]}
remote = json.load(open(sys.argv[2]))["grid"]
assert len(local) == len(remote) == 4
for r in remote:
    l = local[(r["gait"], r["distance_m"], r["mode"])]
    for k in ("status", "exit_code", "success", "outer_iterations", "inner_iterations", "variables", "residuals",
              "worst_family"):
        assert l.get(k) == r.get(k), "%s %s %s: %s local %r, remote %r" % (r["gait"], r["distance_m"], r["mode"], k,
                                                                         l.get(k), r.get(k))
    assert math.isclose(l["max_violation"], r["max_violation"], rel_tol=1e-9, abs_tol=1e-12), (l, r)
    print("ok:   %s %.0f m %-11s %-10s local outer %d / remote outer %d (%s)" % (
        r["gait"], r["distance_m"], r["mode"], r["status"], l["outer_iterations"], r["outer_iterations"], r["server"]))
PY
then
  ok "in-process and remote sweeps agree cell by cell"
else
  fail "in-process and remote sweeps differ"
fi

# --- more in flight than the servers queue: busy replies are retried --------
# 8 cells, all 8 sent at once: each single-worker server holds one solving and
# one queued request; the other two it gets are answered "busy".
CELLS8="trot,0.5,rigid;trot,0.5,articulated;trot,1,rigid;trot,1,articulated;trot,1.5,rigid;trot,1.5,articulated"
CELLS8="$CELLS8;trot,2,rigid;trot,2,articulated"
timeout 600 "$BENCH" --sweep --servers 2 --domain "$DOMAIN" --server-timeout 30 --in-flight 8 --gaits trot \
  --distances 0.5,1,1.5,2 --max-time 60 --threads 1 --headline-runs 0 --out "$TMP/busy.json" \
  >"$TMP/busy.out" 2>"$TMP/busy.err"
rc=$?
if [[ $rc -ne 0 ]]; then
  fail "busy sweep exit $rc; stderr: $(cat "$TMP/busy.err")"
elif busy=$(check_run "$TMP/busy.json" "$CELLS8"); then
  if [[ $busy -ge 1 ]]; then
    ok "8 in flight on 2 x (1 worker + queue 1): $busy busy replies retried, 8 cells answered once each"
  else
    fail "8 in flight on 2 x (1 worker + queue 1) gave no busy reply: the retry path was not exercised"
  fi
  grep "^requests per server:" "$TMP/busy.out" | sed "s/^/    /"
else
  fail "busy sweep JSON checks"
fi

# --- one server log line per IK request --------------------------------------
CLIENT=$BIN/vertebra-client
"$CLIENT" --domain "$DOMAIN" ik --target "$A" >"$TMP/ik.json" 2>"$TMP/ik.err"
rc_good=$?
"$CLIENT" --domain "$DOMAIN" ik --target "$A" --torso 0.1 >/dev/null 2>"$TMP/ik_bad.err"
rc_bad=$?
sleep 0.5
if [[ $rc_good -ne 0 || $rc_bad -ne 2 ]]; then
  fail "vertebra-client ik exits $rc_good / $rc_bad (want 0 / 2): $(cat "$TMP/ik.err" "$TMP/ik_bad.err")"
elif grep -qE " request \S+ ik#[0-9]+ kind=ik status=0 time=" "$TMP/$A.log" &&
     grep -qE " request \S+ ik#[0-9]+ kind=ik status=2 \(.*torso_joints" "$TMP/$A.log"; then
  ok "server $A logged both IK requests: $(grep -c 'kind=ik' "$TMP/$A.log") line(s)"
else
  fail "server $A log has no kind=ik lines for the two requests: $(grep 'kind=ik' "$TMP/$A.log")"
fi

# --- fewer servers than asked for ------------------------------------------
no_server() {  # no_server EXPECTED_TEXT TIMEOUT_S ARGS...
  local text=$1 wait=$2
  shift 2
  local start rc took
  start=$(date +%s.%N)
  timeout 120 "$BENCH" --sweep --server-timeout "$wait" "$@" --gaits trot --distances 1 --headline-runs 0 \
    --out "$TMP/none.json" >"$TMP/none.out" 2>"$TMP/none.err"
  rc=$?
  took=$(elapsed "$start")
  if [[ $rc -ne 7 ]] || ! grep -qF -- "$text" "$TMP/none.err"; then
    fail "$* -> exit $rc (want 7), stderr: $(cat "$TMP/none.err") (want '$text')"
  elif awk -v t="$took" -v w="$wait" 'BEGIN { exit !(t > w + 15) }'; then
    fail "$* took $took s with --server-timeout $wait"
  else
    ok "$* -> exit 7 after $took s: $(head -n 1 "$TMP/none.err")"
  fi
}
no_server "no server: 0 of 2 plan servers discovered on DDS domain $EMPTY_DOMAIN within 2.0 s" 2 \
  --servers 2 --domain "$EMPTY_DOMAIN"
no_server "no server: 2 of 3 plan servers discovered on DDS domain $DOMAIN" 3 --servers 3 --domain "$DOMAIN"

if [[ $fails -eq 0 ]]; then
  echo "PASS"
  exit 0
fi
echo "$fails check(s) failed"
exit 1
