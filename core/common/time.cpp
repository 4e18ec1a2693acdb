#include "core/common/time.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vti {

std::string format_seconds(int64_t t_ns) {
  const bool negative = t_ns < 0;
  const uint64_t mag = negative ? static_cast<uint64_t>(-(t_ns + 1)) + 1 : static_cast<uint64_t>(t_ns);
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(mag / kNsPerSec),
                static_cast<unsigned long long>(mag % kNsPerSec));
  return buf;
}

bool parse_seconds(const std::string& text, int64_t* t_ns) {
  size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  bool negative = false;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) negative = text[i++] == '-';
  int64_t whole = 0;
  int n_whole = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
    if (whole > (INT64_MAX / 10) / kNsPerSec) return false;  // would overflow as ns
    whole = whole * 10 + (text[i++] - '0');
    ++n_whole;
  }
  int64_t frac = 0;
  int n_frac = 0;
  bool round_up = false;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      if (n_frac < 9) {
        frac = frac * 10 + (text[i] - '0');
      } else if (n_frac == 9) {
        round_up = text[i] >= '5';
      }
      ++n_frac;
      ++i;
    }
  }
  // Scientific notation (e.g. 1.3e9) shows up in some exported files; accept it via strtold
  // only when nothing else is left, as a last resort.
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    char* end = nullptr;
    long double v = std::strtold(text.c_str(), &end);
    while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
    if (!end || *end != '\0') return false;
    // Past int64 ns (about 292 years) the cast would be undefined: such a stamp is malformed.
    if (!(std::fabs(v) < 9.2e9L)) return false;
    *t_ns = static_cast<int64_t>(v * 1e9L + (v >= 0 ? 0.5L : -0.5L));
    return true;
  }
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i != text.size() || (n_whole == 0 && n_frac == 0)) return false;
  for (int k = std::min(n_frac, 9); k < 9; ++k) frac *= 10;
  int64_t ns = whole * kNsPerSec + frac + (round_up ? 1 : 0);
  *t_ns = negative ? -ns : ns;
  return true;
}

}  // namespace vti
