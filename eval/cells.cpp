#include "eval/cells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace vti::eval {

CellStats summarise_values(std::vector<double> values) {
  CellStats c;
  c.values = std::move(values);
  c.n_runs = static_cast<int>(c.values.size());
  if (c.values.empty()) return c;
  double sum = 0;
  for (const double v : c.values) sum += v;
  c.mean = sum / static_cast<double>(c.values.size());
  if (c.values.size() > 1) {
    double ss = 0;
    for (const double v : c.values) ss += (v - c.mean) * (v - c.mean);
    c.sd = std::sqrt(ss / static_cast<double>(c.values.size() - 1));
  }
  return c;
}

CellStats cell_stats(const ResultsSet& results, const std::string& config, const std::string& sequence,
                     double RunRecord::*field) {
  std::vector<double> values;
  std::vector<RunStatus> failures;
  const auto runs = results.find_all(config, sequence);
  for (const RunRecord* r : runs) {
    const double v = r->has_metrics ? r->*field : NAN;
    if (r->has_metrics && std::isfinite(v))
      values.push_back(v);
    else
      failures.push_back(r->status == RunStatus::kOk ? RunStatus::kNotAvailable : r->status);
  }
  CellStats c = summarise_values(std::move(values));
  c.n_runs = static_cast<int>(runs.size());
  c.failures = std::move(failures);
  return c;
}

std::string failure_text(RunStatus status) {
  switch (status) {
    case RunStatus::kTrackingFailure: return "TF";
    case RunStatus::kInitFailure: return "IF";
    case RunStatus::kCrashed: return "crash";
    case RunStatus::kTimeout: return "timeout";
    case RunStatus::kOk:
    case RunStatus::kNotAvailable: break;
  }
  return "n/a";
}

namespace {
std::string failures_text(const std::vector<RunStatus>& failures) {
  std::vector<std::string> words;
  for (const RunStatus s : failures) {
    const std::string w = failure_text(s);
    if (std::find(words.begin(), words.end(), w) == words.end()) words.push_back(w);
  }
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : "/") + w;
  return out;
}
}  // namespace

std::string cell_text(const CellStats& c, int precision, CellMarkup markup) {
  if (c.not_run()) return "not run";
  if (c.values.empty()) return failures_text(c.failures);
  const char* pm = markup == CellMarkup::kLatex ? " $\\pm$ " : (markup == CellMarkup::kMarkdown ? " ± " : " +- ");
  std::string out = fmt::format("{:.{}f}", c.mean, precision);
  if (c.several()) out += pm + fmt::format("{:.{}f}", c.sd, precision);
  if (!c.complete())
    out += fmt::format(" ({}/{}; {})", c.values.size(), c.n_runs, failures_text(c.failures));
  return out;
}

}  // namespace vti::eval
