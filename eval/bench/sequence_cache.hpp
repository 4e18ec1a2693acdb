#pragma once
// The generated-sequence cache, sequences/<profile>/<NAME>: generates what is missing, in
// parallel child processes, into a temporary folder that is renamed into place only when complete
// (so an interrupted generation never leaves a half sequence that looks finished).
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "eval/bench/job_plan.hpp"

namespace vti::bench {

/// A cached sequence is complete when its sequence.json and imu0/data.csv exist.
bool sequence_complete(const std::string& dir);
/// Complete and written by this build's generator (sequence.json's generator_version): a sequence
/// from another generator version is stale and generated again.
bool sequence_current(const std::string& dir);
/// `output` (a run's eval.json, a landscape.json) exists and is not older than the sequence it was
/// made from: a regenerated sequence makes earlier results stale.
bool output_current(const std::string& output, const std::string& sequence_dir);

/// Generates every missing or stale sequence of `requests` with `vti generate --seed`, each into
/// <cache_root>/<profile>/<request.folder()>. Errors name the sequence and its generation log
/// when one fails.
void ensure_sequences(const std::string& vti_binary, const std::string& cache_root, const std::string& profile,
                      const std::vector<SequenceRequest>& requests, int jobs, Logger& log);

}  // namespace vti::bench
