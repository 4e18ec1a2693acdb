// bench_generate: times sequence generation (the same library call as `vti generate`) and prints
// wall and process CPU seconds per sequence and per frame set. CPU time is the figure to compare
// on a shared machine: wall time depends on what else runs.
// Usage: bench_generate <profile> <out_dir> [NAME|all] [seed] [max_seconds]
//   max_seconds > 0 cuts each sequence after that many seconds (a short sample for profiling).
#include <sys/resource.h>

#include <cstdio>
#include <string>
#include <vector>

#include "core/common/allocator.hpp"
#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "sequences/generate.hpp"
#include "sequences/spec.hpp"

namespace {
// User + system CPU seconds of this process and its threads so far.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
  vti::keep_freed_memory_in_process();  // as in vti: the figures are the program's
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s <smoke|quick|full> <out_dir> [NAME|all] [seed] [max_seconds]\n", argv[0]);
    return 2;
  }
  return vti::report_errors("bench_generate", [&] {
    const std::string profile = argv[1], out = argv[2], which = argc > 3 ? argv[3] : "all";
    const uint64_t seed = argc > 4 ? std::stoull(argv[4]) : 1;
    const double max_s = argc > 5 ? std::stod(argv[5]) : 0.0;
    std::vector<std::string> names = which == "all" ? vti::sequences::sequence_names() : std::vector<std::string>{which};
    vti::Logger log(vti::LogLevel::kInfo);
    double total = 0, total_cpu = 0;
    int frames = 0;
    for (const auto& n : names) {
      vti::sequences::Profile p = vti::sequences::profile_by_name(profile, n);
      if (max_s > 0) p.max_duration_s = max_s;
      const double cpu0 = cpu_seconds();
      const auto r = vti::sequences::generate(vti::sequences::sequence_spec(n), p, out, seed, log, true);
      const double cpu = cpu_seconds() - cpu0;
      total += r.wall_s;
      total_cpu += cpu;
      frames += r.frames;
      std::printf("%-13s %-6s %5d frame sets %6.1f m %6.1f s  wall %7.1f s  cpu %7.1f s  %6.1f ms cpu/frame set\n"
                  "  figures %s\n",
                  n.c_str(), profile.c_str(), r.frames, r.length_m, r.duration_s, r.wall_s, cpu,
                  1000 * cpu / r.frames, r.figures.dump().c_str());
    }
    std::printf("total %zu sequence(s), %d frame sets, %.1f s wall, %.1f s cpu\n", names.size(), frames, total,
                total_cpu);
    return 0;
  });
}
