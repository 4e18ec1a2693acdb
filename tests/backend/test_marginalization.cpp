// Marginalisation: the prior reproduces the dense Schur complement of a small problem, and
// optimising with it gives the same kept variables as the full problem (linear-Gaussian case).
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <unordered_map>

#include "core/backend/imu_factor.hpp"
#include "core/backend/marginalization.hpp"
#include "core/backend/state_prior_factor.hpp"
#include "tests/backend/factor_test_util.hpp"
#include "tests/imu/synthetic_motion.hpp"

namespace vti::backend {
namespace {

/// r = A [x_0; x_1; ...] - b over arbitrary Euclidean blocks.
class LinearCost : public ceres::CostFunction {
 public:
  LinearCost(Eigen::MatrixXd A, Eigen::VectorXd b, std::vector<int> sizes) : A_(std::move(A)), b_(std::move(b)) {
    set_num_residuals(static_cast<int>(b_.size()));
    for (int s : sizes) mutable_parameter_block_sizes()->push_back(s);
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const auto& sizes = parameter_block_sizes();
    Eigen::VectorXd x(A_.cols());
    int o = 0;
    for (size_t k = 0; k < sizes.size(); ++k)
      for (int i = 0; i < sizes[k]; ++i) x[o++] = p[k][i];
    Eigen::Map<Eigen::VectorXd>(r, b_.size()) = A_ * x - b_;
    if (J) {
      o = 0;
      for (size_t k = 0; k < sizes.size(); ++k) {
        if (J[k])
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(J[k], b_.size(), sizes[k]) =
              A_.middleCols(o, sizes[k]);
        o += sizes[k];
      }
    }
    return true;
  }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
};

struct LinearProblem {
  std::vector<double> x1 = {0.3, -0.2}, x2 = {1.0, 0.5, -0.4}, x3 = {0.2, 0.1};
  // Residual blocks: (x1), (x1, x2), (x1, x3), (x2, x3), (x3)
  std::vector<std::unique_ptr<LinearCost>> costs;
  std::vector<std::vector<double*>> blocks;
  LinearProblem() {
    std::srand(42);
    auto add = [&](std::vector<double*> b, std::vector<int> sizes, int rows) {
      int cols = 0;
      for (int s : sizes) cols += s;
      costs.push_back(std::make_unique<LinearCost>(Eigen::MatrixXd::Random(rows, cols), Eigen::VectorXd::Random(rows), sizes));
      blocks.push_back(b);
    };
    add({x1.data()}, {2}, 2);
    add({x1.data(), x2.data()}, {2, 3}, 4);
    add({x1.data(), x3.data()}, {2, 2}, 3);
    add({x2.data(), x3.data()}, {3, 2}, 4);
    add({x3.data()}, {2}, 2);
  }
  /// Dense H, g = J^T r over [x1, x2, x3] at the current values.
  void dense(Eigen::MatrixXd* H, Eigen::VectorXd* g) const;
};

/// Dense normal equations H = J^T J, g = J^T r of the residual blocks, with the parameter blocks
/// stacked in `order` (every block the residuals touch).
void dense_normal_equations(const std::vector<std::unique_ptr<LinearCost>>& costs,
                            const std::vector<std::vector<double*>>& blocks, const std::vector<const double*>& order,
                            Eigen::MatrixXd* H, Eigen::VectorXd* g) {
  std::unordered_map<const double*, int> off, size;
  for (size_t c = 0; c < costs.size(); ++c)
    for (size_t k = 0; k < blocks[c].size(); ++k) size[blocks[c][k]] = costs[c]->parameter_block_sizes()[k];
  int N = 0;
  for (const double* b : order) {
    off[b] = N;
    N += size.at(b);
  }
  *H = Eigen::MatrixXd::Zero(N, N);
  *g = Eigen::VectorXd::Zero(N);
  for (size_t c = 0; c < costs.size(); ++c) {
    const int nr = costs[c]->num_residuals();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nr, N);
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jb(blocks[c].size());
    std::vector<double*> jp;
    std::vector<const double*> pp;
    for (size_t k = 0; k < blocks[c].size(); ++k) {
      Jb[k].resize(nr, size.at(blocks[c][k]));
      jp.push_back(Jb[k].data());
      pp.push_back(blocks[c][k]);
    }
    Eigen::VectorXd r(nr);
    costs[c]->Evaluate(pp.data(), r.data(), jp.data());
    for (size_t k = 0; k < blocks[c].size(); ++k) J.middleCols(off.at(blocks[c][k]), Jb[k].cols()) = Jb[k];
    *H += J.transpose() * J;
    *g += J.transpose() * r;
  }
}

void LinearProblem::dense(Eigen::MatrixXd* H, Eigen::VectorXd* g) const {
  dense_normal_equations(costs, blocks, {x1.data(), x2.data(), x3.data()}, H, g);
}

TEST(Marginalization, ReproducesDenseSchurComplement) {
  LinearProblem lp;
  MarginalizationInfo info;
  for (size_t c = 0; c < lp.costs.size(); ++c)
    if (std::find(lp.blocks[c].begin(), lp.blocks[c].end(), lp.x1.data()) != lp.blocks[c].end())
      info.add_residual_block(lp.costs[c].get(), nullptr, lp.blocks[c]);
  ASSERT_TRUE(info.marginalize({lp.x1.data()}));
  ASSERT_EQ(info.kept_blocks().size(), 2u);
  EXPECT_EQ(info.kept_blocks()[0], lp.x2.data());
  EXPECT_EQ(info.kept_blocks()[1], lp.x3.data());

  // Dense reference over only the factors touching x1 (the others stay in the problem).
  LinearProblem ref;  // same random draws
  ref.costs.erase(ref.costs.begin() + 3, ref.costs.end());
  ref.blocks.erase(ref.blocks.begin() + 3, ref.blocks.end());
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  ref.dense(&H, &g);
  const Eigen::MatrixXd Hdd = H.topLeftCorner(2, 2), Hkd = H.bottomLeftCorner(5, 2);
  const Eigen::MatrixXd H_star = H.bottomRightCorner(5, 5) - Hkd * Hdd.inverse() * Hkd.transpose();
  const Eigen::VectorXd b_star = g.tail(5) - Hkd * Hdd.inverse() * g.head(2);
  EXPECT_LT((info.schur_hessian() - H_star).norm(), 1e-10 * H_star.norm());
  EXPECT_LT((info.schur_gradient() - b_star).norm(), 1e-10 * std::max(1.0, b_star.norm()));

  // The factor's J^T J and J^T r at x_lin are H* and b*.
  std::unique_ptr<MarginalizationFactor> f(info.make_factor());
  const int nr = f->num_residuals();
  EXPECT_EQ(nr, info.rank());
  Eigen::VectorXd r(nr);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J2(nr, 3), J3(nr, 2);
  double* jac[] = {J2.data(), J3.data()};
  const double* params[] = {lp.x2.data(), lp.x3.data()};
  f->Evaluate(params, r.data(), jac);
  Eigen::MatrixXd J(nr, 5);
  J << J2, J3;
  EXPECT_LT((J.transpose() * J - H_star).norm(), 1e-9 * H_star.norm());
  EXPECT_LT((J.transpose() * r - b_star).norm(), 1e-9 * std::max(1.0, b_star.norm()));
  // Jacobian of the factor (numeric, Euclidean blocks).
  EXPECT_TRUE(test::check_cost_jacobians(*f, {lp.x2, lp.x3}, {false, false}, 1e-8, 1e-8));
}

TEST(Marginalization, ManyPointBlocksEqualTheJointSchurComplement) {
  // A window in miniature: a dropped frame block f, 40 dropped one-dimensional "points" seen from
  // f and from kept frames k1, k2 (some residuals touch f, the point and a kept frame at once),
  // a kept point q, and a residual between f and k1. The points are eliminated one by one and f
  // densely; the result must equal the joint Schur complement over every dropped block.
  std::srand(7);
  std::vector<double> f = {0.1, 0.2, -0.3}, k1 = {1.0, -0.5, 0.25}, k2 = {0.4, 0.6}, q = {0.9};
  std::vector<std::vector<double>> pts(40, std::vector<double>(1));
  for (auto& p : pts) p[0] = 0.5 + 0.01 * (std::rand() % 100);
  std::vector<std::unique_ptr<LinearCost>> costs;
  std::vector<std::vector<double*>> blocks;
  auto add = [&](std::vector<double*> b, std::vector<int> sizes, int rows) {
    int cols = 0;
    for (int s : sizes) cols += s;
    costs.push_back(std::make_unique<LinearCost>(Eigen::MatrixXd::Random(rows, cols), Eigen::VectorXd::Random(rows), sizes));
    blocks.push_back(std::move(b));
  };
  add({f.data()}, {3}, 3);
  add({f.data(), k1.data()}, {3, 3}, 4);
  add({q.data(), f.data(), k2.data()}, {1, 3, 2}, 3);
  for (size_t i = 0; i < pts.size(); ++i) {
    add({pts[i].data(), f.data()}, {1, 3}, 2);
    if (i % 3 == 0) add({pts[i].data(), k1.data()}, {1, 3}, 2);
    if (i % 3 == 1) add({pts[i].data(), k2.data()}, {1, 2}, 2);
    if (i % 3 == 2) add({pts[i].data(), f.data(), k1.data()}, {1, 3, 3}, 2);
  }
  std::vector<double*> drop = {f.data()};
  for (auto& p : pts) drop.push_back(p.data());
  MarginalizationInfo info;
  for (size_t c = 0; c < costs.size(); ++c) info.add_residual_block(costs[c].get(), nullptr, blocks[c]);
  ASSERT_TRUE(info.marginalize(drop));

  // Dense reference in the order [dropped..., kept...] with the kept order of the factor.
  std::vector<const double*> order(drop.begin(), drop.end());
  order.insert(order.end(), info.kept_blocks().begin(), info.kept_blocks().end());
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  dense_normal_equations(costs, blocks, order, &H, &g);
  const int N = static_cast<int>(H.rows());
  ASSERT_EQ(N, 3 + 40 + 3 + 2 + 1);
  const int m = 3 + 40, n = N - m;
  const Eigen::MatrixXd Hdd = H.topLeftCorner(m, m), Hkd = H.bottomLeftCorner(n, m);
  const Eigen::MatrixXd H_star = H.bottomRightCorner(n, n) - Hkd * Hdd.ldlt().solve(Hkd.transpose());
  const Eigen::VectorXd b_star = g.tail(n) - Hkd * Hdd.ldlt().solve(g.head(m));
  EXPECT_LT((info.schur_hessian() - H_star).norm(), 1e-9 * H_star.norm());
  EXPECT_LT((info.schur_gradient() - b_star).norm(), 1e-9 * std::max(1.0, b_star.norm()));
  // Not vacuous: the points' elimination changes the kept blocks' Hessian.
  EXPECT_GT((H.bottomRightCorner(n, n) - H_star).norm(), 1e-3 * H_star.norm());
}

TEST(Marginalization, PriorGivesTheSameSolutionAsTheFullProblem) {
  // Full problem.
  LinearProblem full;
  {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem p(po);
    for (size_t c = 0; c < full.costs.size(); ++c) p.AddResidualBlock(full.costs[c].get(), nullptr, full.blocks[c]);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.function_tolerance = so.gradient_tolerance = so.parameter_tolerance = 1e-14;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &p, &sum);
  }
  // Marginalise x1 from a problem at an arbitrary linearisation point, then solve the rest.
  LinearProblem marg;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem p(po);
  for (size_t c = 0; c < marg.costs.size(); ++c) p.AddResidualBlock(marg.costs[c].get(), nullptr, marg.blocks[c]);
  MarginalizationInfo info;
  info.add_from_problem(p, {marg.x1.data()});
  ASSERT_TRUE(info.marginalize({marg.x1.data()}));
  std::unique_ptr<MarginalizationFactor> prior(info.make_factor());
  p.RemoveParameterBlock(marg.x1.data());
  p.AddResidualBlock(prior.get(), nullptr, info.kept_blocks());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = so.gradient_tolerance = so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &p, &sum);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(marg.x2[i], full.x2[i], 1e-8);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(marg.x3[i], full.x3[i], 1e-8);
  // Sanity: the solution moved away from the start, so the check is not vacuous.
  EXPECT_GT(std::abs(marg.x2[0] - 1.0) + std::abs(marg.x3[0] - 0.2), 1e-3);
}

TEST(Marginalization, RankDeficientDirectionsAreDropped) {
  // Only relative measurements x2 - x3 (after dropping x1, which only sees x2 - x1): a gauge.
  std::vector<double> x1 = {0.0, 0.0}, x2 = {1.0, 2.0}, x3 = {0.5, 0.5};
  Eigen::MatrixXd A(2, 4);
  A << Eigen::Matrix2d::Identity(), -Eigen::Matrix2d::Identity();
  LinearCost c12(A, Eigen::Vector2d(0.1, 0.2), {2, 2}), c23(A, Eigen::Vector2d(0.3, -0.1), {2, 2});
  MarginalizationInfo info;
  info.add_residual_block(&c12, nullptr, {x1.data(), x2.data()});
  info.add_residual_block(&c23, nullptr, {x2.data(), x3.data()});
  ASSERT_TRUE(info.marginalize({x1.data()}));
  EXPECT_EQ(info.rank(), 2);  // 4 kept dimensions, 2 absolute directions unobservable
  std::unique_ptr<MarginalizationFactor> f(info.make_factor());
  EXPECT_EQ(f->num_residuals(), 2);
  const double* params[] = {x2.data(), x3.data()};
  Eigen::VectorXd r(2);
  EXPECT_TRUE(f->Evaluate(params, r.data(), nullptr));
  EXPECT_TRUE(r.allFinite());
}

TEST(Marginalization, RobustLossScalesByRhoPrime) {
  // One scalar residual r = x1 - x2 - 3 with a Cauchy loss: H and b are scaled by rho'(r^2).
  std::vector<double> x1 = {0.0}, x2 = {0.0};
  Eigen::MatrixXd A(1, 2);
  A << 1, -1;
  LinearCost c12(A, Eigen::VectorXd::Constant(1, 3.0), {1, 1});
  LinearCost c1(Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Zero(1), {1});
  ceres::CauchyLoss loss(1.0);
  auto run = [&](const ceres::LossFunction* l) {
    MarginalizationInfo info;
    info.add_residual_block(&c12, l, {x1.data(), x2.data()});
    info.add_residual_block(&c1, nullptr, {x1.data()});
    info.marginalize({x1.data()});
    return info.schur_hessian()(0, 0);
  };
  const double plain = run(nullptr);
  const double robust = run(&loss);
  // s = 9: Cauchy rho'(s) = 1 / (1 + s) = 0.1. Dense: H = [[1 + w, -w], [-w, w]] -> H* = w / (1 + w).
  EXPECT_NEAR(plain, 0.5, 1e-12);
  EXPECT_NEAR(robust, 0.1 / 1.1, 1e-12);
}

TEST(Marginalization, WorksThroughThePoseManifold) {
  // IMU factor between i and j plus a prior on i; marginalise i. The dense reference uses the
  // analytic tangent Jacobians.
  const vti::test::SyntheticMotion m;
  const auto stream = m.samples(0.0, 1.5, 200.0);
  auto preint = std::make_shared<imu::Preintegration>(
      imu::preintegrate(stream, 200'000'000, 1'200'000'000, Vec3::Zero(), Vec3::Zero(), imu::ImuNoise{}));
  ImuFactor imu_f(preint);
  const SE3 Ti = m.pose(0.2), Tj = m.pose(1.2) * SE3::exp((Vec6() << 0.01, 0.02, -0.01, 0.005, 0, 0.01).finished());
  std::vector<double> pi = test::to_vec(se3_to_block(Ti)), pj = test::to_vec(se3_to_block(Tj));
  std::vector<double> si(9, 0.0), sj(9, 0.0);
  speed_bias_to_block(m.velocity(0.2), Vec3::Zero(), Vec3::Zero(), si.data());
  speed_bias_to_block(m.velocity(1.2) + Vec3(0.01, 0, 0), Vec3::Zero(), Vec3::Zero(), sj.data());
  StatePriorFactor prior_f(Ti, m.velocity(0.2), Vec3::Zero(), Vec3::Zero(),
                           state_prior_sqrt_information(StatePriorSigmas{}, Ti));
  PoseManifold man;
  MarginalizationInfo info;
  info.add_residual_block(&prior_f, nullptr, {pi.data(), si.data()});
  info.add_residual_block(&imu_f, nullptr, {pi.data(), si.data(), pj.data(), sj.data()});
  info.set_manifold(pi.data(), &man);
  info.set_manifold(pj.data(), &man);
  ASSERT_TRUE(info.marginalize({pi.data(), si.data()}));
  EXPECT_EQ(info.rank(), 15);

  // Dense: tangent Jacobians over [pose_i(6), sb_i(9), pose_j(6), sb_j(9)].
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(30, 30);
  Eigen::VectorXd r(30);
  {
    Eigen::Matrix<double, 15, 7, Eigen::RowMajor> Jp;
    Eigen::Matrix<double, 15, 9, Eigen::RowMajor> Js;
    double* jac[] = {Jp.data(), Js.data()};
    const double* params[] = {pi.data(), si.data()};
    prior_f.Evaluate(params, r.data(), jac);
    J.block(0, 0, 15, 6) = tangent_pose_jacobian(Jp, pi.data());
    J.block(0, 6, 15, 9) = Js;
  }
  {
    Eigen::Matrix<double, 15, 7, Eigen::RowMajor> Jpi, Jpj;
    Eigen::Matrix<double, 15, 9, Eigen::RowMajor> Jsi, Jsj;
    double* jac[] = {Jpi.data(), Jsi.data(), Jpj.data(), Jsj.data()};
    const double* params[] = {pi.data(), si.data(), pj.data(), sj.data()};
    imu_f.Evaluate(params, r.data() + 15, jac);
    J.block(15, 0, 15, 6) = tangent_pose_jacobian(Jpi, pi.data());
    J.block(15, 6, 15, 9) = Jsi;
    J.block(15, 15, 15, 6) = tangent_pose_jacobian(Jpj, pj.data());
    J.block(15, 21, 15, 9) = Jsj;
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::VectorXd g = J.transpose() * r;
  const Eigen::MatrixXd Hdd = H.topLeftCorner(15, 15), Hkd = H.bottomLeftCorner(15, 15);
  const Eigen::MatrixXd H_star = H.bottomRightCorner(15, 15) - Hkd * Hdd.ldlt().solve(Hkd.transpose());
  const Eigen::VectorXd b_star = g.tail(15) - Hkd * Hdd.ldlt().solve(g.head(15));
  EXPECT_LT((info.schur_hessian() - H_star).norm(), 1e-6 * H_star.norm());
  EXPECT_LT((info.schur_gradient() - b_star).norm(), 1e-6 * std::max(1.0, b_star.norm()));

  // The factor's tangent Jacobian at x_lin (through the manifold) is consistent with numeric
  // perturbation of its residual near x_lin.
  std::unique_ptr<MarginalizationFactor> f(info.make_factor());
  EXPECT_TRUE(test::check_cost_jacobians(*f, {pj, sj}, {true, false}, 1e-4, 1e-5));
}

}  // namespace
}  // namespace vti::backend
