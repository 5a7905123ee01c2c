// vertebra-bench: Google Benchmark micro-benchmarks (model, IK) and, with
// --sweep, the solver sweep of thesis Figure 5-2. Benchmarks register
// themselves from tools/bench/*.cpp.
//
//   vertebra-bench [--benchmark_filter=REGEX] [--benchmark_repetitions=10
//                  --benchmark_report_aggregates_only=true] ...
//
// All --benchmark_* flags are Google Benchmark's own. main() first gives them
// to benchmark::Initialize, which removes the flags it knows from argv; what
// is left is ours. Vertebra's own modes (e.g. a solver sweep) plug in at the
// marked point below, before the micro-benchmarks run.
//
//   vertebra-bench --sweep ... [--servers N [--domain D] [--server-timeout S]]
//       the Figure 5-2 sweep (tools/bench/sweep.h), in process or over DDS.
//   vertebra-bench --torso-comparison ... articulated versus rigid torso on the
//       Figure 5-2 grid under both gait cycle rules (tools/bench/torso_comparison.h).
//   vertebra-bench --replan ... replan times of the receding-horizon loop, warm versus
//       cold, in process and over DDS (tools/bench/replan.h).
#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/sweep.h"  // tools/ is on the include path
#include "bench/replan.h"
#include "bench/torso_comparison.h"
#include "vertebra/common/allocator.h"

int main(int argc, char** argv) {
  vertebra::TuneAllocatorForPlanning();  // common/allocator.h
  // The solver sweep (thesis Figure 5-2) has its own flags; see --sweep --help.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--sweep") return RunSweep(argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--torso-comparison") return RunTorsoComparison(argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--replan") return vertebra::bench::RunReplanBench(argc, argv);
  // Google Benchmark prints its own flags for --help (and exits); ours come first.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::printf(
          "vertebra-bench: Google Benchmark micro-benchmarks of the model and IK (flags below), and\n"
          "  vertebra-bench --sweep [--gaits ...] [--distances ...] [--out results.json] ...\n"
          "      the thesis Figure 5-2 feasibility sweep, headline case and horizon scaling, in this process;\n"
          "  vertebra-bench --sweep --servers N [--domain D] [--server-timeout S] [--in-flight K] ...\n"
          "      the sweep's grid solved by N or more vertebra-server processes on DDS domain D (default 0),\n"
          "      requests round-robin to \"any\" server, busy replies retried; the headline and horizon-scaling\n"
          "      timings stay in this process. Exit 7 when fewer than N servers are found within S s (default 10).\n"
          "  vertebra-bench --sweep --help lists every sweep flag;\n"
          "  vertebra-bench --torso-comparison [--gaits ...] [--distances ...] [--rules fixed,speed_adaptive]\n"
          "                 [--modes articulated,rigid] [--out-dir DIR] ...\n"
          "      articulated versus rigid torso: dense success, joint-limit checks and physical measures per plan,\n"
          "      comparison.json, a printed table and comparison.html (--torso-comparison --help for every flag).\n"
          "  vertebra-bench --replan [--distance 3] [--speed 0.8] [--period 0.05] [--horizon 1] [--no-dds]\n"
          "                 [--server NAME --domain D] [--out replan.json]\n"
          "      replan times of vertebra-mpc's loop (trot, spot_articulated), warm versus cold, in this process and\n"
          "      over DDS (a plan server in this process, or NAME), with the CPU model (--replan --help).\n\n");
      break;
    }
  benchmark::Initialize(&argc, argv);
  std::vector<std::string> rest(argv + 1, argv + argc);
  // Vertebra-specific flags (none yet) are handled here; anything unknown is an error.
  if (!rest.empty()) {
    for (const std::string& a : rest) std::fprintf(stderr, "vertebra-bench: unknown argument '%s'\n", a.c_str());
    std::fprintf(stderr, "usage: vertebra-bench [--benchmark_* flags]  (see --help)\n");
    return 2;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
