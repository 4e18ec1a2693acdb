#pragma once
// A Levenberg-Marquardt solver specialised to the sliding window's structure: a few dense
// "frame" blocks (pose, speed-bias, affine brightness per keyframe) and many 1-d "point" blocks
// (inverse depths), each residual touching at most one point. The points are eliminated in closed
// form (Schur complement, as DSO does), the reduced frame system (at most a few hundred unknowns)
// is solved by dense Cholesky.
//
// Why not Ceres' DENSE_SCHUR: on the window's ~10k small residual blocks Ceres spends most of a
// solve in per-block machinery (program rebuild, evaluation preparers, block-sparse Jacobian
// writes, a generic Schur eliminator); the same Gauss-Newton step costs a fraction here. The
// numerics follow Ceres' LM so both give the same solution: damping with the Jacobi-scaled
// diag(J^T J) clamped to [1e-6, 1e32], trust radius 1e4 at start, step accepted when the gain ratio exceeds
// 1e-3, radius update radius / max(1/3, 1 - (2 rho - 1)^3) on success and halving with a doubling
// factor on failure, Ceres' loss Corrector (Triggs), bounds by projection with Ceres' projected
// Armijo line search, and the step solved in Jacobi-scaled variables (scaling fixed at the first
// iteration). Same input, same output: the parallel parts are fixed by the thread count.
//
// Residuals are ordinary ceres::CostFunction objects (each with its own Jacobian test); blocks
// with a ceres::Manifold are updated through it and their Jacobians taken in its tangent space.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <functional>
#include <unordered_map>
#include <vector>

#include "core/backend/tangent_cost.hpp"

namespace vti::backend {

struct SchurLmOptions {
  int max_iterations = 6;             ///< LM steps (accepted or not)
  double function_tolerance = 1e-3;   ///< converged when |cost change| / cost falls below this
  double parameter_tolerance = 1e-8;  ///< converged when |dx| <= tol * (|x| + tol)
  /// Time cap of one solve: an iteration starts only if, at the length of the longest one so far,
  /// it ends before this (the first always starts unless the initial evaluation overran).
  double max_time_s = 1e6;
  /// The clock max_time_s is kept by [s, any origin]; empty: the steady clock. Tests script it.
  std::function<double()> clock_s;
  /// Evaluation threads. The residuals are split by point into this many fixed parts whose sums
  /// are added in a fixed order, so a given value gives the same result bit for bit on any
  /// machine; different values differ by rounding.
  int threads = 1;
  double initial_trust_radius = 1e4;
  double min_relative_decrease = 1e-3;
  /// Projected Armijo line search along each step whose full length does not decrease the cost
  /// enough, as Ceres does on problems with bounds (the window's inverse depths have one).
  bool line_search = true;
  /// Evaluate a candidate step for its cost alone when its Jacobians will probably go unused (the
  /// last iteration, or a predicted change below the function tolerance), and linearise only if
  /// it is accepted after all. The same result bit for bit for costs whose residuals do not
  /// depend on whether Jacobians are asked for (the window's analytic ones; autodiff may differ
  /// in the last bit). Off only to check that.
  bool defer_candidate_jacobians = true;
};

struct SchurLmSummary {
  enum class Termination { kConvergence, kNoConvergence, kFailure };
  Termination termination = Termination::kFailure;
  bool usable = false;   ///< the parameters hold a finite, evaluated state (initial or improved)
  int iterations = 0;    ///< as Ceres' summary.iterations.size(): 1 + the steps completed (not a converging one)
  int successful_steps = 0, unsuccessful_steps = 0;
  int line_search_evaluations = 0;  ///< cost evaluations spent shortening steps
  int cost_only_candidates = 0;     ///< candidates evaluated without Jacobians (defer_candidate_jacobians)
  int deferred_linearisations = 0;  ///< of those, accepted ones linearised afterwards
  bool stopped_by_time = false;     ///< iterations were left out to keep max_time_s
  double initial_cost = 0, final_cost = 0;
  double jacobian_time_s = 0, residual_time_s = 0, linear_time_s = 0, total_time_s = 0;
};

/// One residual block as the window hands it to a solver or to the marginalisation.
struct FactorBlock {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;
  std::vector<double*> blocks;
};

class SchurLmProblem {
 public:
  /// A frame-level block (part of the reduced system). `manifold` may be null (Euclidean).
  void add_frame_block(double* x, int size, const ceres::Manifold* manifold = nullptr);
  /// A 1-d block eliminated per point, kept at or above `lower_bound`.
  void add_point_block(double* x, double lower_bound);
  /// Keeps a frame block fixed (the visual-only gauge).
  void set_constant(double* x);
  /// Every block must have been added before; at most one of them a point block.
  void add_residual(const ceres::CostFunction* cost, const ceres::LossFunction* loss, const std::vector<double*>& blocks);
  /// Off: every residual's blocks are summed one by one, as for costs without a relative pose
  /// map (for tests of the pair path; affects residuals added afterwards).
  void set_relative_pose_pairs(bool on) { relative_pose_enabled_ = on; }

  bool has_block(const double* x) const;
  const ceres::Manifold* manifold(const double* x) const;
  const std::vector<FactorBlock>& residuals() const { return residuals_; }
  int num_residual_blocks() const { return static_cast<int>(residuals_.size()); }

  /// The same blocks, bounds and residuals in a Ceres problem (non-owning), for the reference solver.
  void export_to(ceres::Problem* problem) const;

  /// Minimises 1/2 sum loss(|r|^2) in place.
  SchurLmSummary solve(const SchurLmOptions& options);
  /// After a usable solve: |r_i|^2 (before the loss) of every residual at the final state, in the
  /// order they were added.
  const std::vector<double>& squared_norms() const { return squared_norms_; }
  /// Re-evaluates squared_norms() at the blocks' current values (after another solver, or a
  /// solve that was not usable).
  void update_squared_norms();

 private:
  struct Block {
    double* x;
    int size, tangent;
    const ceres::Manifold* manifold;
    bool point, constant;
    double lower_bound;
    int offset = -1;  // frame blocks: offset in the reduced system; points: index
  };
  struct Linearisation;
  int block_index(const double* x) const;
  /// Cost (and with `lin` the normal equations, into its part-th frame system) of parts_[part].
  /// With `lin` also the normal equations and |r_i|^2 (into lin); without, |r_i|^2 into `norms`
  /// when given. The cost is the same bit for bit either way.
  bool evaluate_part(size_t part, double* cost, Linearisation* lin, std::vector<double>* norms) const;
  bool evaluate(double* cost, Linearisation* lin, std::vector<double>* norms = nullptr) const;

  std::vector<Block> blocks_;
  std::vector<FactorBlock> residuals_;
  std::vector<std::vector<int>> residual_block_ids_;
  // Looked up by address, never iterated: no effect on determinism.
  std::unordered_map<const double*, int> index_;
  std::vector<const TangentJacobianCost*> tangent_costs_;  // per residual, null when not provided
  std::vector<char> relative_pose_;  // per residual: summed per pose pair (TangentJacobianCost::HasRelativePoseMap)
  bool relative_pose_enabled_ = true;
  struct Footprint {
    const char* start = nullptr;  // the most-derived cost object
    int bytes = 0;                // TangentJacobianCost::FootprintBytes
  };
  std::vector<Footprint> footprints_;  // per residual
  // Set by solve(): the evaluation parts and the per-part frame systems.
  std::vector<std::vector<int>> parts_;
  std::vector<int> pair_slot_;        // per residual: its pose pair's accumulator in its part, -1 none
  std::vector<int> part_pair_count_;  // per part: accumulators
  int frame_dim_ = 0, n_points_ = 0;
  std::vector<double> squared_norms_;
};

}  // namespace vti::backend
