#pragma once
// The residual landscape of every benchmarked sequence and seed, `vti landscape` into
// <results>/<profile>/landscapes/<SEQ>[.seed<N>]/, cached like the jobs: a folder holding a
// landscape.json is not recomputed unless forced.
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "eval/bench/job_plan.hpp"

namespace vti::bench {

struct LandscapeRunSummary {
  int computed = 0, cached = 0, failed = 0;
  double wall_s = 0;  ///< of the landscapes computed now
};

/// The landscapes folder of a results tree: <results_root>/<profile>/landscapes.
std::string landscapes_dir(const BenchOptions& options);

/// Runs the missing landscapes (at most options.jobs at a time). A failure is logged and counted,
/// not thrown: the tables then show the landscape as missing.
LandscapeRunSummary run_landscapes(const std::string& vti_binary, const BenchOptions& options,
                                   const std::vector<SequenceRequest>& sequences, Logger& log);

}  // namespace vti::bench
