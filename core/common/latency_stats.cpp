#include "core/common/latency_stats.hpp"

#include <algorithm>
#include <ctime>
#include <numeric>

namespace vti {

nlohmann::json LatencySummary::to_json() const {
  return {{"count", count}, {"mean_ms", mean_ms}, {"median_ms", median_ms},
          {"p95_ms", p95_ms}, {"max_ms", max_ms}, {"min_ms", min_ms}};
}

static double percentile_sorted(const std::vector<double>& s, double q) {
  if (s.empty()) return 0.0;
  const double pos = q * static_cast<double>(s.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, s.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return s[lo] + (s[hi] - s[lo]) * frac;
}

LatencySummary summarize_latency(std::vector<double> samples) {
  LatencySummary out;
  out.count = samples.size();
  if (samples.empty()) return out;
  std::sort(samples.begin(), samples.end());
  out.mean_ms = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(samples.size());
  out.median_ms = percentile_sorted(samples, 0.5);
  out.p95_ms = percentile_sorted(samples, 0.95);
  out.max_ms = samples.back();
  out.min_ms = samples.front();
  return out;
}

void LatencyRegistry::add(const std::string& module, double ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  samples_[module].push_back(ms);
}

std::vector<double> LatencyRegistry::samples(const std::string& module) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = samples_.find(module);
  return it == samples_.end() ? std::vector<double>{} : it->second;
}

std::map<std::string, LatencySummary> LatencyRegistry::summaries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, LatencySummary> out;
  for (const auto& [name, s] : samples_) out[name] = summarize_latency(s);
  return out;
}

nlohmann::json LatencyRegistry::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, s] : summaries()) j[name] = s.to_json();
  return j;
}

double ScopedTimer::stop() {
  if (!stopped_) {
    stopped_ = true;
    elapsed_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    registry_->add(module_, elapsed_ms_);
  }
  return elapsed_ms_;
}

ScopedThreadCpuTimer::ScopedThreadCpuTimer(LatencyRegistry& registry, std::string module)
    : registry_(&registry), module_(std::move(module)), start_ms_(thread_cpu_ms()) {}

ScopedThreadCpuTimer::~ScopedThreadCpuTimer() { registry_->add(module_, thread_cpu_ms() - start_ms_); }

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace vti
