#pragma once
// Error statistics as evo reports them (evo/core/metrics.py PE.get_all_statistics): rmse, mean,
// median, population std, min, max, sse. Sums use numpy's pairwise summation so the values agree
// with evo's to the last bit on the same inputs, not merely to the printed digits.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

namespace vti::eval {

struct ErrorStats {
  size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0, sse = 0;
  nlohmann::json to_json() const;
};

/// numpy's float64 reduction order (pairwise, blocks of 8 below 128 elements).
double pairwise_sum(const double* x, size_t n);

/// Statistics of a non-empty error vector; throws vti::Error when it is empty.
ErrorStats compute_stats(const std::vector<double>& errors);

}  // namespace vti::eval
