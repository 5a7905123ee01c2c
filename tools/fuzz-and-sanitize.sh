#!/usr/bin/env bash
# Sanitizer and fuzzing stage of CI (.ci/run runs it after setup-and-test.sh):
#  1. a clang build with AddressSanitizer + UndefinedBehaviorSanitizer at -O1,
#     benchmarks and service tests off (the service library is built for the
#     DDS request harness), every library source also instrumented for
#     libFuzzer coverage (-fsanitize=fuzzer-no-link);
#  2. the non-service tests under the sanitizers (ctest; any report fails);
#  3. each libFuzzer harness of test/fuzz for FUZZ_SECONDS (default 36; five
#     harnesses, three minutes in all) seeded from the shipped files
#     (config/robots, config/problems), from a short plan made with
#     config/problems/trot.yaml, and (fuzz_dds_request) from serialized valid
#     plan, IK, whole-plan IK and cancel requests the harness writes itself;
#     any crash, leak, sanitizer report, timeout (> 10 s per input) or RSS
#     above 2 GB fails the run.
#
#   bash tools/fuzz-and-sanitize.sh [BUILD_DIR (default build-asan)]
# Environment: FUZZ_SECONDS, SANITIZE_TESTS=0 to skip step 2, FUZZ=0 to skip 3.
# Prints executions, executions per second and the time of each step;
# crashing inputs are kept in BUILD_DIR/fuzz/<harness>/artifacts (the
# allocation tests count operator new there: ASan owns malloc). Not run under
# the sanitizers: cli.sweep_servers and cli.install_downstream (see below).
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$(pwd)
BUILD_DIR="${1:-build-asan}"
FUZZ_SECONDS="${FUZZ_SECONDS:-36}"
JOBS="$(nproc)"

if ! command -v clang++ >/dev/null; then
  echo "fuzz-and-sanitize: clang++ not found (tools/install-deps.sh installs clang)" >&2
  exit 1
fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

stamp() { date +%s; }
t0=$(stamp)
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="$SAN -fsanitize=fuzzer-no-link" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" \
  -DVERTEBRA_BUILD_SERVICE=ON -DVERTEBRA_BUILD_SERVICE_TESTS=OFF -DVERTEBRA_BUILD_BENCH=OFF \
  -DVERTEBRA_BUILD_FUZZERS=ON \
  "${launcher[@]}" >"$BUILD_DIR.configure.log" 2>&1 || { cat "$BUILD_DIR.configure.log"; exit 1; }
mv "$BUILD_DIR.configure.log" "$BUILD_DIR/configure.log"
cmake --build "$BUILD_DIR" -j "$JOBS"
t1=$(stamp)
echo "fuzz-and-sanitize: sanitizer build $((t1 - t0)) s"

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$SRC/tools/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

if [[ "${SANITIZE_TESTS:-1}" != 0 ]]; then
  # Not run here: cli.sweep_servers (DDS servers, service layer off),
  # cli.install_downstream (an install + downstream CMake build; no library
  # code runs that the other tests do not cover), and the tests that assert
  # solve times or need full-speed solves within their budgets:
  # solver.SolveIntegration.* (60 s budgets; 1-2 min each at -O1 with ASan)
  # and cli.solve_cli (checks --max-time 1 is kept within 1.5 s); the dense-
  # consistency solves (solver.Plans/DenseConsistency.*, solver.DenseSuccess.*:
  # five full plans with mesh refinement; solver.ThreadCount.*: four), the
  # solve-loop CLI tests (cli.mpc_cli: about 60 replans; cli.mpc_server_cli: the
  # loop against vertebra-server processes; cli.shipped_problems:
  # nine examples; cli.joint_limits_cli: the headline at 60 inner iterations)
  # and the browser tests (view.*, cli.view_cli: headless chromium on solved plans). Their code
  # paths still run under the sanitizers in the IK tests' plan fixture, the
  # constraint-Jacobian tests and cli.ik_cli / cli.hardening_cli.
  (cd "$BUILD_DIR" &&
    VERTEBRA_HARDEN_TIMEOUT=30 VERTEBRA_HARDEN_NO_ULIMIT=1 \
      ctest --output-on-failure -j "$JOBS" \
        -E '^(cli\.(sweep_servers|install_downstream|solve_cli|view_cli|mpc_cli|mpc_server_cli|shipped_problems|joint_limits_cli)|solver\.(SolveIntegration|Plans/DenseConsistency|DenseSuccess|ThreadCount)\..*|view\..*)$')
fi
t2=$(stamp)
echo "fuzz-and-sanitize: sanitizer tests $((t2 - t1)) s"

if [[ "${FUZZ:-1}" != 0 ]]; then
  F="$BUILD_DIR/fuzz"
  rm -rf "$F"
  mkdir -p "$F"/{robot,problem,plan_json,trajectory_csv,dds_request}/{seeds,corpus,artifacts}
  for role in config/robots/*.yaml; do
    urdf=$(sed -n 's/^urdf: *//p' "$role")
    [[ -f "config/robots/$urdf" ]] || continue
    { cat "config/robots/$urdf"; printf '\n%%%%ROLE%%%%\n'; cat "$role"; } >"$F/robot/seeds/$(basename "$role" .yaml)"
  done
  cp test/data/bad/*.urdf "$F/robot/seeds/"
  cp config/problems/*.yaml config/terrains/*.yaml "$F/problem/seeds/"
  # Seeds for the plan readers: a short plan, made by the optimized build when
  # there is one (SEED_SOLVER), else by the sanitizer build.
  solver="${SEED_SOLVER:-build/vertebra-solve}"
  [[ -x "$solver" ]] || solver="$BUILD_DIR/vertebra-solve"
  ( ulimit -t 300
    "$solver" --config config/problems/trot.yaml --distance 0.3 --duration 1 \
      --rate 20 --max-time 60 --out "$F/seed_plan" >"$F/seed_plan.log" 2>&1 ) || true
  if [[ ! -f "$F/seed_plan/plan.json" ]]; then
    echo "fuzz-and-sanitize: no seed plan: $(tail -3 "$F/seed_plan.log")" >&2
    exit 1
  fi
  cp "$F/seed_plan/plan.json" "$F/plan_json/seeds/"
  cp "$F/seed_plan/trajectory.csv" "$F/trajectory_csv/seeds/"
  export VERTEBRA_FUZZ_SCRATCH="$F"
  harnesses=(robot problem plan_json trajectory_csv)
  if [[ -x "$BUILD_DIR/test/fuzz/fuzz_dds_request" ]]; then
    # Seeds: one serialized valid request per service, written by the harness.
    VERTEBRA_FUZZ_WRITE_SEEDS="$F/dds_request/seeds" VERTEBRA_FUZZ_SEED_PLAN="$F/seed_plan/plan.json" \
      "$BUILD_DIR/test/fuzz/fuzz_dds_request" -runs=0 >"$F/dds_request/seed.log" 2>&1 ||
      { echo "fuzz-and-sanitize: fuzz_dds_request could not write its seeds:" >&2; tail -20 "$F/dds_request/seed.log" >&2; exit 1; }
    harnesses+=(dds_request)
  else
    echo "fuzz-and-sanitize: fuzz_dds_request not built (no service layer in $BUILD_DIR)" >&2
    exit 1
  fi
  status=0
  for h in "${harnesses[@]}"; do
    d="$F/$h"
    set +e
    "$BUILD_DIR/test/fuzz/fuzz_$h" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$d/artifacts/" "$d/corpus" "$d/seeds" >"$d/log" 2>&1
    rc=$?
    set -e
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$d/log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$d/log" | tail -1)
    printf 'fuzz-and-sanitize: fuzz_%-15s %4d s  executions %10s  per second %6s  corpus %4d  exit %d\n' \
      "$h" "$FUZZ_SECONDS" "${execs:-?}" "${rate:-?}" "$(ls "$d/corpus" | wc -l)" "$rc"
    if [[ $rc -ne 0 ]]; then
      status=1
      echo "fuzz-and-sanitize: fuzz_$h FAILED; the end of its log ($d/log):" >&2
      tail -n 40 "$d/log" >&2
    fi
  done
  rm -rf "$F"/vertebra-fuzz-*
  t3=$(stamp)
  echo "fuzz-and-sanitize: fuzzing $((t3 - t2)) s"
  [[ $status -eq 0 ]] || exit 1
fi
echo "fuzz-and-sanitize: total $(($(stamp) - t0)) s"
