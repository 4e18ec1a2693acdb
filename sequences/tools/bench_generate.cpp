// bench_generate: times sequence generation (the same library call as `vti generate`) and prints
// seconds per sequence and per frame set. Usage: bench_generate <profile> <out_dir> [NAME|all] [seed]
#include <cstdio>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "sequences/generate.hpp"
#include "sequences/spec.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s <smoke|quick|full> <out_dir> [NAME|all] [seed]\n", argv[0]);
    return 2;
  }
  const std::string profile = argv[1], out = argv[2], which = argc > 3 ? argv[3] : "all";
  const uint64_t seed = argc > 4 ? std::stoull(argv[4]) : 1;
  std::vector<std::string> names = which == "all" ? vti::sequences::sequence_names() : std::vector<std::string>{which};
  vti::Logger log(vti::LogLevel::kInfo);
  double total = 0;
  int frames = 0;
  try {
    for (const auto& n : names) {
      const auto r = vti::sequences::generate(n, profile, out, seed, log, true);
      total += r.wall_s;
      frames += r.frames;
      std::printf("%-13s %-6s %5d frame sets %6.1f m %6.1f s  wall %7.1f s  %6.1f ms/frame set\n  figures %s\n",
                  n.c_str(), profile.c_str(), r.frames, r.length_m, r.duration_s, r.wall_s, 1000 * r.wall_s / r.frames,
                  r.figures.dump().c_str());
    }
  } catch (const vti::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("total %zu sequence(s), %d frame sets, %.1f s wall\n", names.size(), frames, total);
  return 0;
}
