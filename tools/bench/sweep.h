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
//
// The first line printed is the CPU model (lscpu "Model name").
#pragma once

// Parses argv (which may contain --sweep; argv[0] is the program name), runs
// the sweep and returns the process exit status: 0 when every run completed
// (whatever the solve statuses), 2 on bad command-line input or output-file
// errors.
// Global namespace, so that main() can call it as declared in the brief.
int RunSweep(int argc, char** argv);
