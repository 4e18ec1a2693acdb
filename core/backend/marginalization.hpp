#pragma once
// Marginalisation for a Ceres sliding window (Ceres has none built in; the pattern follows
// VINS-Mono's marginalization_factor, rewritten for ceres::Manifold).
//
// Usage:
//   MarginalizationInfo info;
//   info.add_residual_block(cost, loss, {pose_k, sb_k, ...});   // every factor touching a dropped state
//   info.set_manifold(pose_k, &pose_manifold);                  // blocks without one are Euclidean
//   info.marginalize({pose_k, sb_k});                           // the blocks to drop
//   auto* prior = info.make_factor();                           // ceres::CostFunction on the kept blocks
//   problem.AddResidualBlock(prior, nullptr, info.kept_blocks());
// or collect everything from a Problem with add_from_problem().
//
// marginalize() evaluates each residual at the current parameter values (these become the
// first-estimate linearisation point x_lin), applies the loss the way Ceres does (sqrt of rho'
// scaling, the Triggs correction left out), converts Jacobians to tangent space with each block's
// PlusJacobian, forms H = J^T J and b = J^T r, Schur-complements the dropped blocks:
//   H* = H_kk - H_kd H_dd^+ H_dk,   b* = b_k - H_kd H_dd^+ b_d
// and factorises H* = V S V^T, keeping eigenvalues above `eigen_threshold` (rank-deficient
// directions, e.g. the gauge, are dropped rather than inverted). The factor is
//   r(x) = S^(1/2) V^T dx + S^(-1/2) V^T b*,   dx = Minus(x, x_lin) per block,
// whose 1/2|r|^2 has gradient b* and Hessian H* at x_lin.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include "core/backend/schur_lm.hpp"
#include "core/backend/tangent_cost.hpp"

#include <Eigen/Core>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

namespace vti::backend {

struct MarginalizationOptions {
  /// Eigenvalues of H* below this (absolute) count as zero. VINS-Mono uses 1e-8.
  double eigen_threshold = 1e-8;
  template <class V>
  void visit(V& v) {
    v.field("eigen_threshold", eigen_threshold, "eigenvalues of the Schur complement below this are dropped", 0.0, 1.0);
  }
};

class MarginalizationFactor;

class MarginalizationInfo {
 public:
  explicit MarginalizationInfo(MarginalizationOptions opt = {}) : opt_(opt) {}
  ~MarginalizationInfo();
  MarginalizationInfo(const MarginalizationInfo&) = delete;
  MarginalizationInfo& operator=(const MarginalizationInfo&) = delete;

  /// The residual block is not owned: the cost function and loss must outlive marginalize()
  /// (the Problem keeps them alive when it owns them).
  void add_residual_block(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                          const std::vector<double*>& blocks);
  /// Manifold of a parameter block (not owned); nullptr or absent = Euclidean.
  void set_manifold(double* block, const ceres::Manifold* manifold);

  /// Adds every residual block of `problem` that touches one of `drop`, with the manifolds the
  /// problem knows. The caller then removes the dropped blocks from the problem itself.
  void add_from_problem(const ceres::Problem& problem, const std::vector<double*>& drop);
  /// The same for the window's own problem, in its residual order.
  void add_from_problem(const SchurLmProblem& problem, const std::vector<double*>& drop);

  /// Linearises and Schur-complements. Returns false when nothing is kept or H is empty.
  bool marginalize(const std::vector<double*>& drop);

  /// A new cost function on kept_blocks() (the caller owns it, or hands it to a Problem).
  MarginalizationFactor* make_factor() const;

  /// Kept blocks in the order of the factor's parameters.
  const std::vector<double*>& kept_blocks() const { return kept_; }
  /// Dense H* and b* in the tangent space of the kept blocks (for tests and diagnostics).
  const Eigen::MatrixXd& schur_hessian() const { return H_star_; }
  const Eigen::VectorXd& schur_gradient() const { return b_star_; }
  int rank() const { return static_cast<int>(J_lin_.rows()); }
  /// Sum of squared residuals of the added blocks at x_lin (unrobustified), before marginalising.
  double cost_at_linearization() const { return cost_lin_; }
  /// H of a dropped 1-d block eliminated on its own (a point's inverse depth) at x_lin, with every
  /// other block held: its information given the keyframe states. 0 when marginalize() had none.
  double point_information(const double* block) const;

 private:
  friend class MarginalizationFactor;
  struct Residual {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    std::vector<double*> blocks;
    const TangentJacobianCost* tangent;  ///< the cost's tangent face, if it has one
  };
  int ambient_size(double* block) const;

  MarginalizationOptions opt_;
  std::vector<Residual> residuals_;
  std::unordered_map<double*, const ceres::Manifold*> manifolds_;
  std::unordered_map<double*, int> sizes_;  ///< ambient sizes seen in cost functions

  std::vector<double*> kept_;
  std::vector<int> kept_tangent_offset_;
  std::vector<std::vector<double>> x_lin_;  ///< per kept block, ambient values at linearisation
  std::vector<const ceres::Manifold*> kept_manifolds_;
  Eigen::MatrixXd H_star_;
  Eigen::VectorXd b_star_;
  Eigen::MatrixXd J_lin_;  ///< rank x tangent_dim
  Eigen::VectorXd r_lin_;
  double cost_lin_ = 0;
  std::unordered_map<const double*, double> point_information_;
};

/// The linear prior produced by MarginalizationInfo. Its parameters are the kept blocks (ambient
/// sizes); Jacobians are J_lin (tangent) times each manifold's MinusJacobian at x, so that Ceres'
/// product with PlusJacobian recovers J_lin. A PoseManifold is copied into the factor; any other
/// manifold pointer must outlive the factor (e.g. Problem::Options::manifold_ownership =
/// DO_NOT_TAKE_OWNERSHIP, or a manifold that stays registered in the Problem).
class MarginalizationFactor : public ceres::CostFunction {
 public:
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  friend class MarginalizationInfo;
  MarginalizationFactor() = default;
  std::vector<std::vector<double>> x_lin_;
  std::vector<const ceres::Manifold*> manifolds_;
  std::vector<int> tangent_offset_;
  std::vector<int> tangent_size_;
  std::vector<int> ambient_size_;
  std::vector<std::shared_ptr<const ceres::Manifold>> owned_;
  Eigen::MatrixXd J_lin_;
  Eigen::VectorXd r_lin_;
};

}  // namespace vti::backend
