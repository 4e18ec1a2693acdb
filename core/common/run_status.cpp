#include "core/common/run_status.hpp"

#include "core/common/error.hpp"

namespace vti {

namespace {
struct Word {
  RunStatus status;
  const char* word;
};
constexpr Word kWords[] = {
    {RunStatus::kOk, "ok"},           {RunStatus::kTrackingFailure, "TF"}, {RunStatus::kInitFailure, "IF"},
    {RunStatus::kCrashed, "crashed"}, {RunStatus::kTimeout, "timeout"},    {RunStatus::kNotAvailable, "n/a"},
};
}  // namespace

const char* to_string(RunStatus status) {
  for (const auto& w : kWords)
    if (w.status == status) return w.word;
  return "n/a";
}

std::optional<RunStatus> run_status_from_string(std::string_view word) {
  for (const auto& w : kWords)
    if (word == w.word) return w.status;
  return std::nullopt;
}

RunStatus parse_run_status_word(std::string_view word, const std::string& file, const std::string& field) {
  const auto s = run_status_from_string(word);
  if (!s) throw Error("unknown status '" + std::string(word) + "' (expected " + run_status_choices() + ")", {file, 0, field});
  return *s;
}

const std::vector<RunStatus>& all_run_statuses() {
  static const std::vector<RunStatus> all = [] {
    std::vector<RunStatus> v;
    for (const auto& w : kWords) v.push_back(w.status);
    return v;
  }();
  return all;
}

std::string run_status_choices() {
  std::string out;
  const size_t n = sizeof(kWords) / sizeof(kWords[0]);
  for (size_t i = 0; i < n; ++i) out += std::string(i == 0 ? "" : (i + 1 == n ? " or " : ", ")) + kWords[i].word;
  return out;
}

}  // namespace vti
