#pragma once
// DSO's 8-pixel residual pattern (FACTS.md A).
#include <array>

namespace vti::photometric {

constexpr int kPatternSize = 8;
constexpr std::array<std::array<int, 2>, kPatternSize> kPattern{{{0, -2}, {-1, -1}, {1, -1}, {-2, 0},
                                                                 {0, 0}, {2, 0}, {-1, 1}, {0, 2}}};
/// Pixels the pattern reaches from its centre; lookups need this much border plus one for bilinear.
constexpr int kPatternRadius = 2;

}  // namespace vti::photometric
