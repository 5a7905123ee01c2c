// vertebra-bench --sweep: the feasibility sweep of thesis Figure 5-2.
//
// A grid of gaits x final distances with a fixed horizon (T = 3 s) on flat
// ground, solved for the rigid torso (--rigid: no torso-joint variables) and
// the articulated torso of the same robot (spot_articulated), with identical
// initial conditions. For every run it prints a table row (gait, distance,
// mode, status, outer and inner iterations, solve time, max violation) and
// writes everything to a JSON file. It also times the thesis's headline case
// (articulated bound, 4 m in 3 s) alone as the median of several runs, and
// with --horizon-scaling reports trot at 0.8 m/s average speed for
// T = 1.5, 3, 6 and 12 s (distance 0.8 T).
//
//   vertebra-bench --sweep [--out results.json] [--gaits walk,trot,pace,bound,gallop]
//                  [--distances 1,2,3,4,5,6,7] [--duration 3] [--max-time 30]
//                  [--headline-runs 5] [--horizon-scaling] [--robot spot_articulated]
//                  [--threads 0] [--no-grid]
//                  [--servers N [--domain 0] [--server-timeout 10] [--in-flight 2N]]
//
// The first line printed is the CPU model (lscpu "Model name").
//
// --servers N: the grid is solved by vertebra-server processes instead of in
// this process (sweep_remote.h has the protocol). A VertebraClient on DDS
// domain --domain (default 0: vertebra-client's default and the shipped
// config/server.yaml's `domain`; vertebra-server itself takes its domain from
// its --config or --domain) waits up to --server-timeout seconds until at
// least N plan servers are live; fewer: the message starts "no server:", says
// how many were found and the exit status is 7. Then every cell, built by the
// same SweepProblem as in process (robot, gait, distance, duration, rigid,
// flat terrain, max_time, threads), is one Plan request to server "any": the
// client deals them round-robin over the live servers, with at most
// --in-flight outstanding (default 2 N); a "busy" reply (code 5) is retried
// after a back-off and is not a result. Rows are printed and written in grid
// order as they complete, in the same table and JSON as in process, plus the
// server that answered (table column `server`; JSON `server`,
// `server_instance`, `request_id`, `attempts`, `queue_time_s`,
// `round_trip_s`), then one line "requests per server: ...; busy replies
// retried: ...; wall ..." (also the JSON object `remote`). Times in a remote
// row come from the reply, never from the client's clock: `solve_time_s` is
// the solve alone (report.json's, as in process), `wall_time_s` the server's
// job time (reply solve_time_s: build + solve + dense check + writing the
// files, without queueing and transport; in process it is RunPlanJob).
// A server runs the same RunPlanJob, so a cell gives the same status (and,
// with the same thread count, the same iterations) either way; the server
// caps the threads at its threads_per_job (1 in config/server.yaml), so
// compare with an in-process sweep run with --threads 1.
// The headline runs and the horizon scaling stay in this process even with
// --servers: they are timings, and fanning them out would measure the
// servers' machine, load and the transport instead.
// Without the service layer (VERTEBRA_BUILD_SERVICE=OFF or Fast DDS not
// found) --servers exits 2 saying so; --servers 0, negative or non-integer
// values, --domain outside 0..232, --server-timeout not in (0, 3600] and
// --in-flight < 1 exit 2 naming the flag; --domain, --server-timeout and
// --in-flight without --servers, and --servers with --no-grid, exit 2.
#pragma once

// Parses argv (which may contain --sweep; argv[0] is the program name), runs
// the sweep and returns the process exit status: 0 when every run completed
// (whatever the solve statuses), 2 on bad command-line input or output-file
// errors; with --servers also 7 (fewer than N servers discovered in time) and
// 8 (some grid cell got no answer: status busy, no_server, no_reply or
// client_error).
// Global namespace, so that main() can call it as declared in the brief.
int RunSweep(int argc, char** argv);
