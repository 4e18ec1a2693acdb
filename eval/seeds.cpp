#include "eval/seeds.hpp"

#include <cctype>

namespace vti::eval {

namespace {
constexpr const char* kSuffix = ".seed";
}

std::string seeded_sequence_name(const std::string& sequence, uint64_t seed) {
  return seed == kDefaultSeed ? sequence : sequence + kSuffix + std::to_string(seed);
}

SeededName split_seeded_name(const std::string& folder) {
  const auto pos = folder.rfind(kSuffix);
  if (pos == std::string::npos || pos == 0) return {folder, kDefaultSeed};
  const std::string digits = folder.substr(pos + std::char_traits<char>::length(kSuffix));
  if (digits.empty() || digits.size() > 18) return {folder, kDefaultSeed};
  for (const char c : digits)
    if (!std::isdigit(static_cast<unsigned char>(c))) return {folder, kDefaultSeed};
  return {folder.substr(0, pos), std::stoull(digits)};
}

}  // namespace vti::eval
