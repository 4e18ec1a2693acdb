#pragma once
// Numeric-vs-analytic Jacobian checks for Ceres cost functions, perturbing pose blocks through
// the PoseManifold (tangent delta = (v, omega)) and Euclidean blocks directly.
#include <ceres/cost_function.h>

#include <vector>

#include "core/backend/parameter_blocks.hpp"
#include "tests/support/test_support.hpp"

namespace vti::backend::test {

/// Checks every parameter block's Jacobian of `cost` at `params`. `is_pose[k]` selects the
/// manifold for block k. Returns an AssertionResult naming the failing block.
inline ::testing::AssertionResult check_cost_jacobians(const ceres::CostFunction& cost,
                                                       std::vector<std::vector<double>> params,
                                                       const std::vector<bool>& is_pose, double abs_tol = 1e-6,
                                                       double rel_tol = 1e-5) {
  const int nr = cost.num_residuals();
  const auto& sizes = cost.parameter_block_sizes();
  std::vector<const double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(params.size());
  std::vector<double*> jp;
  for (size_t k = 0; k < params.size(); ++k) {
    J[k].resize(nr, sizes[k]);
    jp.push_back(J[k].data());
  }
  Eigen::VectorXd r0(nr);
  if (!cost.Evaluate(ptrs.data(), r0.data(), jp.data())) return ::testing::AssertionFailure() << "Evaluate failed";
  for (size_t k = 0; k < params.size(); ++k) {
    auto f = [&](const Eigen::VectorXd& xk) {
      std::vector<std::vector<double>> p2 = params;
      p2[k].assign(xk.data(), xk.data() + xk.size());
      std::vector<const double*> q;
      for (auto& p : p2) q.push_back(p.data());
      Eigen::VectorXd r(nr);
      cost.Evaluate(q.data(), r.data(), nullptr);
      return r;
    };
    const Eigen::VectorXd xk = Eigen::Map<const Eigen::VectorXd>(params[k].data(), sizes[k]);
    Eigen::MatrixXd analytic, numeric;
    if (is_pose[k]) {
      auto plus = [](const Eigen::VectorXd& x, const Eigen::VectorXd& d) {
        return Eigen::VectorXd(pose_plus(PoseBlock(x), Vec6(d)));
      };
      numeric = vti::test::numeric_jacobian(f, xk, 1e-6, plus, 6);
      analytic = tangent_pose_jacobian(J[k], params[k].data());
    } else {
      numeric = vti::test::numeric_jacobian(f, xk, 1e-6);
      analytic = J[k];
    }
    auto res = vti::test::jacobians_match(analytic, numeric, abs_tol, rel_tol);
    if (!res) return res << " (parameter block " << k << ")";
  }
  return ::testing::AssertionSuccess();
}

inline std::vector<double> to_vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace vti::backend::test
