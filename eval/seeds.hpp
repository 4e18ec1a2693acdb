#pragma once
// Sequences generated with several seeds: each seed's copy lives in its own folder, named
// "<SEQ>" for the generator's default seed (so single-seed trees stay as they are) and
// "<SEQ>.seed<N>" for the others. Run folders under results/<profile>/<config>/ use the same names.
#include <cstdint>
#include <string>

namespace vti::eval {

/// The generator's default seed (vti generate --seed).
constexpr uint64_t kDefaultSeed = 1;

/// "DAY-OUT" for the default seed, "DAY-OUT.seed2" otherwise.
std::string seeded_sequence_name(const std::string& sequence, uint64_t seed);

struct SeededName {
  std::string sequence;  ///< "DAY-OUT"
  uint64_t seed = kDefaultSeed;
};
/// The inverse of seeded_sequence_name; a name without a valid ".seed<N>" suffix is itself.
SeededName split_seeded_name(const std::string& folder);

}  // namespace vti::eval
