#include "core/bag/bag_summary.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace vti::bag {

double StreamSummary::rate_hz() const {
  if (messages < 2 || last_ns <= first_ns) return 0.0;
  return static_cast<double>(messages - 1) * 1e9 / static_cast<double>(last_ns - first_ns);
}

void StreamSummary::add(int64_t t_ns) {
  if (messages == 0) first_ns = t_ns;
  last_ns = t_ns;
  ++messages;
}

std::string format_summary(const std::vector<StreamSummary>& streams) {
  size_t topic_w = 1, type_w = 1;
  for (const auto& s : streams) {
    topic_w = std::max(topic_w, s.topic.size());
    type_w = std::max(type_w, s.type.size());
  }
  std::string out;
  for (const auto& s : streams)
    out += fmt::format("  {:<12} {:<{}} {:<{}} {:>7} msgs {:>9.3f} Hz  {:.3f} .. {:.3f} s\n", s.stream,
                       s.topic.empty() ? "-" : s.topic, topic_w, s.type, type_w, s.messages, s.rate_hz(),
                       s.first_ns * 1e-9, s.last_ns * 1e-9);
  return out;
}

}  // namespace vti::bag
