#include "eval/stats.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace vti::eval {

nlohmann::json ErrorStats::to_json() const {
  return {{"count", count}, {"rmse", rmse}, {"mean", mean}, {"median", median}, {"std", std},
          {"min", min},     {"max", max},   {"sse", sse}};
}

double pairwise_sum(const double* x, size_t n) {
  // numpy: below 8 a plain loop; up to 128 eight partial sums combined as a tree; above that the
  // range is split at a multiple of 8 and each half summed the same way.
  if (n < 8) {
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) s += x[i];
    return s;
  }
  if (n <= 128) {
    double r[8];
    for (int k = 0; k < 8; ++k) r[k] = x[k];
    size_t i = 8;
    for (; i + 8 <= n; i += 8)
      for (int k = 0; k < 8; ++k) r[k] += x[i + k];
    double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += x[i];
    return s;
  }
  size_t n2 = n / 2;
  n2 -= n2 % 8;
  return pairwise_sum(x, n2) + pairwise_sum(x + n2, n - n2);
}

ErrorStats compute_stats(const std::vector<double>& e) {
  require(!e.empty(), "no errors to summarise (empty error vector)");
  ErrorStats s;
  const size_t n = e.size();
  const double dn = static_cast<double>(n);
  s.count = n;
  std::vector<double> sq(n);
  for (size_t i = 0; i < n; ++i) sq[i] = e[i] * e[i];
  s.sse = pairwise_sum(sq.data(), n);
  s.rmse = std::sqrt(s.sse / dn);
  s.mean = pairwise_sum(e.data(), n) / dn;
  std::vector<double> dev(n);
  for (size_t i = 0; i < n; ++i) {
    const double d = e[i] - s.mean;
    dev[i] = d * d;
  }
  s.std = std::sqrt(pairwise_sum(dev.data(), n) / dn);  // population std, as np.std
  std::vector<double> sorted = e;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  // np.median: mean of the two middle values for an even count.
  s.median = (n % 2 == 1) ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  return s;
}

}  // namespace vti::eval
