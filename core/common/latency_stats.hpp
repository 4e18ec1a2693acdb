#pragma once
// Per-module latency statistics (mean, median, P95, max) fed by ScopedTimer, written as JSON.
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vti {

struct LatencySummary {
  size_t count = 0;
  double mean_ms = 0, median_ms = 0, p95_ms = 0, max_ms = 0, min_ms = 0;
  nlohmann::json to_json() const;
};

/// Summary of a list of samples; percentiles by linear interpolation (numpy's default).
LatencySummary summarize_latency(std::vector<double> samples_ms);

/// Thread-safe named sample store: "preprocess", "frontend_tracking", ...
class LatencyRegistry {
 public:
  void add(const std::string& module, double ms);
  std::vector<double> samples(const std::string& module) const;
  std::map<std::string, LatencySummary> summaries() const;
  /// {"module": {"count":..,"mean_ms":..,"median_ms":..,"p95_ms":..,"max_ms":..}, ...}
  nlohmann::json to_json() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::vector<double>> samples_;
};

/// Records wall time from construction to destruction into a registry.
class ScopedTimer {
 public:
  ScopedTimer(LatencyRegistry& registry, std::string module)
      : registry_(&registry), module_(std::move(module)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { stop(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;
  /// Stops early and returns the elapsed milliseconds; later calls return the same value.
  double stop();

 private:
  LatencyRegistry* registry_;
  std::string module_;
  std::chrono::steady_clock::time_point start_;
  bool stopped_ = false;
  double elapsed_ms_ = 0;
};

/// Like ScopedTimer, but records the calling thread's CPU time: what a stage costs without the
/// time other processes held the core (wall-clock latencies on a shared machine mostly measure
/// the load).
class ScopedThreadCpuTimer {
 public:
  ScopedThreadCpuTimer(LatencyRegistry& registry, std::string module);
  ~ScopedThreadCpuTimer();
  ScopedThreadCpuTimer(const ScopedThreadCpuTimer&) = delete;
  ScopedThreadCpuTimer& operator=(const ScopedThreadCpuTimer&) = delete;

 private:
  LatencyRegistry* registry_;
  std::string module_;
  double start_ms_;
};

/// Monotonic wall clock in milliseconds, for ad-hoc measurements.
double now_ms();
/// CPU time of the calling thread in milliseconds.
double thread_cpu_ms();

}  // namespace vti
