// Timing figures for the IMU/backend pieces (printed, never asserted):
//   preintegration of 1 s at 200 Hz, ImuFactor evaluation with Jacobians, and marginalising one
//   keyframe with a given number of points out of a window.
// Usage: bench_backend [points=300] [kept_dims=105]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "core/common/allocator.hpp"
#include "core/backend/imu_factor.hpp"
#include "core/backend/marginalization.hpp"
#include "core/backend/parameter_blocks.hpp"
#include "tests/imu/synthetic_motion.hpp"

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// A dense random residual over a subset of blocks.
class RandomCost : public ceres::CostFunction {
 public:
  RandomCost(int rows, std::vector<int> sizes) {
    set_num_residuals(rows);
    int cols = 0;
    for (int s : sizes) {
      mutable_parameter_block_sizes()->push_back(s);
      cols += s;
    }
    A_ = Eigen::MatrixXd::Random(rows, cols);
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const auto& sizes = parameter_block_sizes();
    Eigen::Map<Eigen::VectorXd> res(r, num_residuals());
    res.setZero();
    int o = 0;
    for (size_t k = 0; k < sizes.size(); ++k) {
      res += A_.middleCols(o, sizes[k]) * Eigen::Map<const Eigen::VectorXd>(p[k], sizes[k]);
      if (J && J[k]) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jk(J[k], num_residuals(),
                                                                                               sizes[k]);
        Jk = A_.middleCols(o, sizes[k]);
      }
      o += sizes[k];
    }
    return true;
  }

 private:
  Eigen::MatrixXd A_;
};
}  // namespace

int main(int argc, char** argv) {
  vti::keep_freed_memory_in_process();  // as in vti: the figures are the program's
  using namespace vti;
  const int points = argc > 1 ? std::atoi(argv[1]) : 300;
  const int kept_kf = argc > 2 ? std::atoi(argv[2]) / 15 : 7;
  const vti::test::SyntheticMotion m;
  const auto stream = m.samples(0, 3, 200);

  auto t0 = std::chrono::steady_clock::now();
  const int reps = 200;
  std::shared_ptr<imu::Preintegration> p;
  for (int i = 0; i < reps; ++i)
    p = std::make_shared<imu::Preintegration>(imu::preintegrate(stream, 0, 1'000'000'000, Vec3::Zero(), Vec3::Zero(), {}));
  std::printf("preintegrate 1 s @ 200 Hz: %.3f ms\n", ms_since(t0) / reps);

  backend::ImuFactor f(p);
  std::vector<double> pi(7), pj(7), si(9, 0.0), sj(9, 0.0);
  backend::se3_to_block(m.pose(0), pi.data());
  backend::se3_to_block(m.pose(1), pj.data());
  const double* params[] = {pi.data(), si.data(), pj.data(), sj.data()};
  double r[15], J0[105], J1[135], J2[105], J3[135];
  double* jac[] = {J0, J1, J2, J3};
  t0 = std::chrono::steady_clock::now();
  const int evals = 20000;
  for (int i = 0; i < evals; ++i) f.Evaluate(params, r, jac);
  std::printf("ImuFactor::Evaluate with Jacobians: %.2f us\n", ms_since(t0) * 1e3 / evals);

  // Window: kept_kf keyframes of 15 dims (pose 6 + speed-bias 9) and one dropped keyframe with
  // `points` inverse depths, each seen by the dropped keyframe and two kept ones.
  std::srand(3);
  std::vector<std::vector<double>> kf(kept_kf + 1, std::vector<double>(15, 0.0));
  std::vector<double> rho(points, 0.5);
  std::vector<std::unique_ptr<RandomCost>> costs;
  backend::MarginalizationInfo info;
  std::vector<double*> drop = {kf[0].data()};
  for (int k = 1; k <= kept_kf; ++k) {
    costs.push_back(std::make_unique<RandomCost>(15, std::vector<int>{15, 15}));
    info.add_residual_block(costs.back().get(), nullptr, {kf[k - 1].data(), kf[k].data()});
  }
  for (int i = 0; i < points; ++i) {
    drop.push_back(&rho[i]);
    for (int c = 1; c <= 2; ++c) {
      costs.push_back(std::make_unique<RandomCost>(8, std::vector<int>{15, 15, 1}));
      info.add_residual_block(costs.back().get(), nullptr, {kf[0].data(), kf[1 + (i + c) % kept_kf].data(), &rho[i]});
    }
  }
  t0 = std::chrono::steady_clock::now();
  info.marginalize(drop);
  std::printf("marginalise 1 keyframe + %d points onto %d kept dims: %.1f ms (rank %d)\n", points, kept_kf * 15,
              ms_since(t0), info.rank());
  return 0;
}
