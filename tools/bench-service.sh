#!/usr/bin/env bash
# Service benchmarks on this machine, real vertebra-server processes on a
# private DDS domain over loopback:
#  1. IK round-trip latency: median and p99 over N sequential requests
#     (vertebra-client bench-ik);
#  2. plan throughput with one server of 1 worker, one server of 2 workers,
#     and two servers of 1 worker each (vertebra-client bench-plan, the same
#     problem and the same number of requests in flight each time).
#
#   bash tools/bench-service.sh [BUILD_DIR] [--ik-requests 10000] [--plans 24]
#                               [--concurrency 4] [--domain D]
#
# Prints the CPU model, the core count and the load average first: quote the
# numbers with them, and compare the three throughputs as ratios of one run.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=build
IK_REQUESTS=10000
PLANS=24
CONCURRENCY=4
DOMAIN=$((150 + $$ % 80))
if [[ $# -gt 0 && "$1" != --* ]]; then BUILD_DIR="$1"; shift; fi
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ik-requests) IK_REQUESTS="$2"; shift 2 ;;
    --plans) PLANS="$2"; shift 2 ;;
    --concurrency) CONCURRENCY="$2"; shift 2 ;;
    --domain) DOMAIN="$2"; shift 2 ;;
    *) echo "bench-service.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
SERVER="$BUILD_DIR/vertebra-server"
CLIENT="$BUILD_DIR/vertebra-client"
for b in "$SERVER" "$CLIENT"; do
  [[ -x "$b" ]] || { echo "bench-service.sh: $b not built (cmake --build $BUILD_DIR)" >&2; exit 2; }
done

PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
LOG_DIR=$(mktemp -d)

start_server() {  # name workers
  "$SERVER" --config config/server.yaml --domain "$DOMAIN" --name "$1" --workers "$2" \
    >"$LOG_DIR/$1.log" 2>&1 &
  PIDS+=($!)
}
stop_servers() { cleanup; PIDS=(); sleep 1; }

# The default plan of vertebra-solve shortened so one solve takes ~0.3 s.
PLAN_FLAGS=(--gait trot --distance 1.0 --duration 2.0)

echo "cpu: $(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "domain $DOMAIN, logs in $LOG_DIR"

echo "== IK round trip, $IK_REQUESTS sequential requests"
start_server ik-1 1
"$CLIENT" --domain "$DOMAIN" bench-ik --requests "$IK_REQUESTS"
stop_servers

run_plans() {  # label servers
  echo "== plan throughput: $1 ($PLANS requests, $CONCURRENCY in flight, ${PLAN_FLAGS[*]})"
  "$CLIENT" --domain "$DOMAIN" bench-plan --servers "$2" --requests "$PLANS" --concurrency "$CONCURRENCY" \
    "${PLAN_FLAGS[@]}"
}
start_server w1 1
run_plans "1 server, 1 worker" 1
stop_servers
start_server w2 2
run_plans "1 server, 2 workers" 1
stop_servers
start_server sA 1
start_server sB 1
run_plans "2 servers, 1 worker each" 2
stop_servers
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
