// vertebra-bench --replan: replan times of the receding-horizon loop (issue 14),
// warm versus cold, in this process and over DDS.
//
//   vertebra-bench --replan [--distance 3] [--speed 0.8] [--period 0.05] [--horizon 1]
//                  [--replan-time 2] [--robot spot_articulated] [--joint-families]
//                  [--no-dds] [--server NAME] [--domain D] [--server-timeout 15] [--out replan.json]
//
// The loop is vertebra-mpc's (tools/mpc/mpc_loop.h): trot toward a goal --distance
// ahead at --speed, a replan every --period with a --horizon, one solver thread, the
// joint-space families off unless --joint-families (with them a replan takes two to
// three times as long; cli.mpc_cli runs one loop with them). Measured, per replan:
//  1. in process, warm: the loop with warm starts (curves, multipliers and penalties
//     carried over, the default); its first replan is cold and not counted as warm;
//  1b. in process, warm from the curves only (multipliers from zero, penalties from 1):
//     its own loop, for comparison (vertebra-mpc --curves-only);
//  2. in process, cold: each problem of run 1 solved again from the cold guess;
//  3. over DDS, warm: the same loop, every replan a Plan request with warm_start_id to
//     a plan server: by default a PlanServer in this process on its own participant
//     (1 worker, 1 thread per job, the shipped profile vertebra_loopback: shared memory
//     and UDP loopback; client and server on separate participants; DDS domain --domain, default
//     derived from the process id), or the running vertebra-server --server NAME;
//     the round trip (request to rebuilt plan) and the server's solve time;
//  4. over DDS, cold: each problem of run 1 sent without a warm start. With DDS, runs
//     2 and 4 go in turns, problem by problem (which one goes first alternates), and the
//     median of the paired differences (DDS minus in process, pairs with the same inner
//     iterations) is printed: what DDS adds to the same solve, free of the machine's
//     drift between two runs made minutes apart.
// The server carries the multipliers of its cached plan as run 1 does. The solver is
// deterministic, so runs 1 and 3 solve the same problems (the count of
// replans whose iterations differ is printed: only replans that hit --replan-time can).
// Prints medians / p99 / max [ms], success and dense success, writes --out (JSON: the
// statistics, every replan's times, the CPU model from lscpu).
// Exit: 0, 2 bad flags, 7 no server (--server), 1 internal error.
#pragma once

namespace vertebra::bench {
int RunReplanBench(int argc, char** argv);
}
