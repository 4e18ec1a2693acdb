#pragma once
// Writes one synthetic sequence in the extended ASL layout (ARCHITECTURE.md "Sequence format").
// This is the entry point the `vti generate` command and the benchmark harness call.
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/log.hpp"
#include "sequences/spec.hpp"

namespace vti::sequences {

constexpr const char* kGeneratorVersion = "vti-sequences 1.2";

struct GenerateResult {
  std::string path;        ///< <out_root>/<NAME>
  int frames = 0;          ///< camera frame sets (cam0 rows)
  int tir_frames = 0;      ///< cam2 rows (frames lost to NUCs excluded)
  double duration_s = 0;
  double length_m = 0;
  double wall_s = 0;       ///< generation time (not written to sequence.json: it would break determinism)
  nlohmann::json figures;  ///< the challenge figures, as in sequence.json
};

/// Generates `name` with a named profile ("smoke", "quick", "full").
GenerateResult generate(const std::string& name, const std::string& profile, const std::string& out_root,
                        uint64_t seed, Logger& log, bool quiet = false);

/// Generates with an explicit (e.g. tiny test) profile. `spec` is the unscaled Table I spec.
GenerateResult generate(const SequenceSpec& spec, const Profile& profile, const std::string& out_root,
                        uint64_t seed, Logger& log, bool quiet = false);

}  // namespace vti::sequences
