#pragma once
// Time is integer nanoseconds everywhere inside the system; seconds appear only in writers.
#include <cstdint>
#include <string>

namespace vti {

using Timestamp = int64_t;  ///< nanoseconds since the sequence's epoch

constexpr int64_t kNsPerSec = 1'000'000'000LL;
constexpr int64_t kNsPerMs = 1'000'000LL;

/// Only for writers and for arithmetic that needs a duration in seconds (IMU integration).
inline double ns_to_sec(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }

/// Exact decimal seconds "S.NNNNNNNNN" from integer nanoseconds, without float round-off.
std::string format_seconds(int64_t t_ns);

/// Parses decimal seconds ("1305031102.175304") into nanoseconds exactly (no double round trip).
/// Returns false on malformed text. At most 9 fractional digits are kept; further digits are rounded.
bool parse_seconds(const std::string& text, int64_t* t_ns);

}  // namespace vti
