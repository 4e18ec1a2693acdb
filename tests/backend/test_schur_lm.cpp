// The window's own Schur-complement LM (backend/schur_lm.hpp) against Ceres' DENSE_SCHUR LM on
// a small bundle-adjustment problem of the window's shape: poses on the SE(3) manifold,
// Euclidean frame blocks, 1-d inverse depths with a lower bound, a robust loss, priors.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <random>

#include "core/backend/parameter_blocks.hpp"
#include "core/backend/schur_lm.hpp"

namespace vti::backend {
namespace {

/// Host bearing f_h (unit z) at inverse depth rho, seen in the target: r = pi(T_t^-1 T_h X) - uv.
/// Poses are [t, q] blocks; offset (2-d, Euclidean) is added to the prediction like a brightness
/// parameter would be, so every residual also touches a Euclidean frame block.
struct Reprojection {
  Reprojection(Eigen::Vector2d f_h, Eigen::Vector2d uv) : f(std::move(f_h)), z(std::move(uv)) {}
  template <class T>
  bool operator()(const T* host, const T* target, const T* rho, const T* offset, T* r) const {
    using V3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Quaternion<T> qh(host[6], host[3], host[4], host[5]), qt(target[6], target[3], target[4], target[5]);
    const V3 th(host[0], host[1], host[2]), tt(target[0], target[1], target[2]);
    const V3 X_h = V3(T(f.x()), T(f.y()), T(1)) / rho[0];
    const V3 X_w = qh * X_h + th;
    const V3 X_t = qt.conjugate() * (X_w - tt);
    r[0] = X_t.x() / X_t.z() + offset[0] - T(z.x());
    r[1] = X_t.y() / X_t.z() + offset[1] - T(z.y());
    return true;
  }
  Eigen::Vector2d f, z;
};

/// Weak prior on a Euclidean block or on the translation of a pose.
struct Prior {
  explicit Prior(Eigen::Vector3d m, int n, double w) : mean(std::move(m)), dim(n), weight(w) {}
  template <class T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = i < dim ? T(weight) * (x[i] - T(mean[i])) : T(0);
    return true;
  }
  Eigen::Vector3d mean;
  int dim;
  double weight;
};

struct Scene {
  std::vector<PoseBlock> poses;
  std::vector<Eigen::Vector2d> offsets;
  std::vector<double> rho;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<FactorBlock> factors;
  std::unique_ptr<ceres::LossFunction> loss = std::make_unique<ceres::HuberLoss>(0.02);
  PoseManifold manifold;

  explicit Scene(int n_frames = 4, int n_points = 60, unsigned seed = 3) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0, 1);
    std::vector<SE3> truth;
    for (int i = 0; i < n_frames; ++i)
      truth.push_back(SE3(Quat(Eigen::AngleAxisd(0.05 * i, Vec3::UnitY())), Vec3(0.3 * i, 0.02 * i, 0)));
    for (int i = 0; i < n_frames; ++i) {
      const SE3 perturbed = truth[i] * SE3::exp((Vec6() << 0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng),
                                                 0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng)).finished());
      poses.push_back(se3_to_block(i == 0 ? truth[i] : perturbed));
      offsets.emplace_back(0.001 * n(rng), 0.001 * n(rng));
    }
    for (int j = 0; j < n_points; ++j) {
      const int host = j % n_frames;
      const Eigen::Vector2d f(0.4 * n(rng), 0.3 * n(rng));
      const double rho_true = 1.0 / (3.0 + 2.0 * std::abs(n(rng)));
      rho.push_back(rho_true * (1.0 + 0.1 * n(rng)));
      for (int t = 0; t < n_frames; ++t) {
        if (t == host) continue;
        const Vec3 X_t = truth[t].inverse() * (truth[host] * (Vec3(f.x(), f.y(), 1.0) / rho_true));
        Eigen::Vector2d uv(X_t.x() / X_t.z(), X_t.y() / X_t.z());
        uv += Eigen::Vector2d(0.002 * n(rng), 0.002 * n(rng));
        if (j % 17 == 5) uv += Eigen::Vector2d(0.1, -0.08);  // outliers for the Huber loss
        auto* c = new ceres::AutoDiffCostFunction<Reprojection, 2, 7, 7, 1, 2>(new Reprojection(f, uv));
        costs.emplace_back(c);
        factors.push_back({c, loss.get(), {poses[host].data(), poses[t].data(), &rho.back(), offsets[t].data()}});
      }
    }
    // rho pointers: the vector is final only now.
    size_t k = 0;
    for (int j = 0; j < n_points; ++j)
      for (int t = 0; t < n_frames - 1; ++t) factors[k++].blocks[2] = &rho[j];
    for (int i = 0; i < n_frames; ++i) {
      auto* c = new ceres::AutoDiffCostFunction<Prior, 3, 2>(new Prior(Eigen::Vector3d::Zero(), 2, 100.0));
      costs.emplace_back(c);
      factors.push_back({c, nullptr, {offsets[i].data()}});
    }
    // Scale: a prior on the second pose's translation.
    auto* c = new ceres::AutoDiffCostFunction<Prior, 3, 7>(new Prior(truth[1].translation(), 3, 10.0));
    costs.emplace_back(c);
    factors.push_back({c, nullptr, {poses[1].data()}});
  }

  void fill(SchurLmProblem* p) {
    for (auto& x : poses) p->add_frame_block(x.data(), 7, &manifold);
    for (auto& o : offsets) p->add_frame_block(o.data(), 2);
    for (auto& r : rho) p->add_point_block(&r, 0.02);
    p->set_constant(poses[0].data());
    for (const auto& f : factors) p->add_residual(f.cost, f.loss, f.blocks);
  }
  std::vector<double> state() const {
    std::vector<double> s;
    for (const auto& x : poses) s.insert(s.end(), x.data(), x.data() + 7);
    for (const auto& o : offsets) s.insert(s.end(), o.data(), o.data() + 2);
    s.insert(s.end(), rho.begin(), rho.end());
    return s;
  }
};

ceres::Solver::Summary solve_ceres(Scene& sc, int iterations, double ftol) {
  SchurLmProblem p;
  sc.fill(&p);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  p.export_to(&problem);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = iterations;
  so.function_tolerance = ftol;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  return sum;
}

SchurLmSummary solve_own(Scene& sc, int iterations, double ftol, int threads = 1, bool defer = true) {
  SchurLmProblem p;
  sc.fill(&p);
  SchurLmOptions o;
  o.max_iterations = iterations;
  o.function_tolerance = ftol;
  o.threads = threads;
  o.defer_candidate_jacobians = defer;
  const auto sum = p.solve(o);
  // The squared norms left behind are those of the final state.
  EXPECT_EQ(p.squared_norms().size(), sc.factors.size());
  for (size_t i = 0; i < sc.factors.size(); i += 7) {
    const auto& f = sc.factors[i];
    std::vector<const double*> params(f.blocks.begin(), f.blocks.end());
    Eigen::VectorXd r(f.cost->num_residuals());
    f.cost->Evaluate(params.data(), r.data(), nullptr);
    EXPECT_NEAR(p.squared_norms()[i], r.squaredNorm(), 1e-12 * (1 + r.squaredNorm())) << "residual " << i;
  }
  return sum;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(SchurLm, FirstStepEqualsCeresDenseSchur) {
  // One LM step from the same start: the same damping, Schur elimination and loss correction
  // give the same state up to rounding.
  Scene a, b;
  const auto own = solve_own(a, 1, 1e-12);
  const auto ref = solve_ceres(b, 1, 1e-12);
  ASSERT_TRUE(own.usable);
  EXPECT_NEAR(own.initial_cost, ref.initial_cost, 1e-12 * ref.initial_cost);
  EXPECT_EQ(own.successful_steps, 1);
  EXPECT_LT(max_abs_diff(a.state(), b.state()), 1e-9);
  EXPECT_NEAR(own.final_cost, ref.final_cost, 1e-9 * ref.initial_cost);
}

TEST(SchurLm, ConvergesToCeresSolution) {
  Scene a, b;
  const auto own = solve_own(a, 50, 1e-14);
  const auto ref = solve_ceres(b, 50, 1e-14);
  EXPECT_LT(own.final_cost, 0.5 * own.initial_cost);
  EXPECT_NEAR(own.final_cost, ref.final_cost, 1e-8 * ref.initial_cost);
  EXPECT_LT(max_abs_diff(a.state(), b.state()), 1e-6);
  // The same stopping rule on a loose tolerance stops at the same iteration.
  Scene c, d;
  const auto own6 = solve_own(c, 6, 1e-3);
  const auto ref6 = solve_ceres(d, 6, 1e-3);
  EXPECT_EQ(own6.iterations, static_cast<int>(ref6.iterations.size()));
  EXPECT_LT(max_abs_diff(c.state(), d.state()), 1e-8);
}

/// r = x - target on a 1-d block.
struct Pull {
  explicit Pull(double t) : target(t) {}
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] - T(target);
    return true;
  }
  double target;
};

TEST(SchurLm, KeepsConstantBlocksAndBounds) {
  Scene a;
  const PoseBlock first = a.poses[0];
  solve_own(a, 20, 1e-12);
  EXPECT_EQ(a.poses[0], first);
  for (double r : a.rho) EXPECT_GE(r, 0.02);
  // A point pulled below its bound ends on it.
  double rho = 0.5;
  SchurLmProblem p;
  p.add_point_block(&rho, 0.02);
  ceres::AutoDiffCostFunction<Pull, 1, 1> pull(new Pull(-1.0));
  p.add_residual(&pull, nullptr, {&rho});
  SchurLmOptions o;
  o.max_iterations = 20;
  o.function_tolerance = 1e-12;
  p.solve(o);
  EXPECT_DOUBLE_EQ(rho, 0.02);
}

TEST(SchurLm, IsDeterministic) {
  Scene a, b;
  solve_own(a, 6, 1e-3);
  solve_own(b, 6, 1e-3);
  EXPECT_EQ(a.state(), b.state());
  // A fixed thread count gives bit-identical results; other counts only differ by rounding.
  Scene c, d, e;
  solve_own(c, 6, 1e-3, 2);
  solve_own(d, 6, 1e-3, 2);
  solve_own(e, 6, 1e-3, 3);
  EXPECT_EQ(c.state(), d.state());
  EXPECT_LT(max_abs_diff(a.state(), c.state()), 1e-10);
  EXPECT_LT(max_abs_diff(a.state(), e.state()), 1e-10);
}

TEST(SchurLm, TimeCapLeavesOutTheIterationThatWouldOverrunIt) {
  // A scripted clock: every reading is 10 ms after the previous one, so each iteration lasts
  // 10 ms. With a 35 ms cap the iterations start at 10 and 20 ms; a third, starting at 30 ms,
  // would end past the cap and is left out, so the second is the last one: the same state bit
  // for bit as a solve of two iterations (whose last candidate also goes without Jacobians).
  Scene capped, two;
  SchurLmProblem p;
  capped.fill(&p);
  SchurLmOptions o;
  o.max_iterations = 50;
  o.function_tolerance = 1e-15;
  o.max_time_s = 0.035;
  double now = 0;
  o.clock_s = [&] { return now += 0.01; };
  const SchurLmSummary sum = p.solve(o);
  EXPECT_TRUE(sum.stopped_by_time);
  EXPECT_EQ(sum.successful_steps + sum.unsuccessful_steps, 2);
  const SchurLmSummary ref = solve_own(two, 2, 1e-15);
  EXPECT_FALSE(ref.stopped_by_time);
  EXPECT_EQ(capped.state(), two.state());
  // Without the cap the solve goes on (the check above is not vacuous).
  Scene free_run;
  EXPECT_GT(solve_own(free_run, 50, 1e-15).successful_steps + 0, 2);
}

TEST(SchurLm, DeferredCandidateJacobiansChangeNothing) {
  // Three ways a candidate is evaluated for its cost alone: in the last iteration; when the model
  // predicts convergence and it comes; when it predicts convergence, but the step is accepted
  // and linearised afterwards. The scene's costs are autodiff, whose value may differ in the
  // last bit with and without Jacobians, so equality is to rounding here (the window's analytic
  // costs give the same bits: its blocking trajectories are unchanged).
  struct Case {
    int iterations;
    double ftol;
    bool expect_deferred;
  };
  for (const Case& c : {Case{3, 1e-12, false}, Case{6, 1e-2, false}, Case{50, 0.8, true}}) {
    Scene a, b;
    const auto eager = solve_own(a, c.iterations, c.ftol, 1, false);
    const auto lazy = solve_own(b, c.iterations, c.ftol, 1, true);  // also checks the final squared norms
    EXPECT_LT(max_abs_diff(a.state(), b.state()), 1e-12) << c.iterations << " " << c.ftol;
    EXPECT_NEAR(eager.final_cost, lazy.final_cost, 1e-12 * eager.initial_cost);
    EXPECT_EQ(eager.iterations, lazy.iterations);
    EXPECT_EQ(eager.successful_steps, lazy.successful_steps);
    EXPECT_EQ(eager.termination, lazy.termination);
    EXPECT_EQ(eager.cost_only_candidates, 0);
    EXPECT_GT(lazy.cost_only_candidates, 0) << c.iterations << " " << c.ftol;
    EXPECT_EQ(lazy.deferred_linearisations > 0, c.expect_deferred) << c.iterations << " " << c.ftol;
  }
}

struct TwoPoints {
  template <class T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = a[0] - b[0];
    return true;
  }
};

TEST(SchurLm, RejectsMalformedResiduals) {
  double r1 = 1, r2 = 1, x[2] = {0, 0};
  SchurLmProblem p;
  p.add_point_block(&r1, 0);
  p.add_point_block(&r2, 0);
  auto* two_points = new ceres::AutoDiffCostFunction<TwoPoints, 1, 1, 1>(new TwoPoints);
  std::unique_ptr<ceres::CostFunction> own(two_points);
  EXPECT_THROW(p.add_residual(two_points, nullptr, {&r1, &r2}), std::invalid_argument);
  EXPECT_THROW(p.add_residual(two_points, nullptr, {&r1, x}), std::invalid_argument);  // x not added
  EXPECT_THROW(p.set_constant(&r1), std::invalid_argument);
}

}  // namespace
}  // namespace vti::backend
