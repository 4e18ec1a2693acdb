// Preintegration against real data: EuRoC V1_02 (ADIS16448 at 200 Hz) and its ground truth, whose
// body frame is the IMU frame (gt0/sensor.yaml: T_BS = identity) and which lists the biases.
#include <gtest/gtest.h>

#include "core/imu/preintegration.hpp"
#include "core/io/asl.hpp"
#include "tests/support/test_support.hpp"

namespace vti::imu {
namespace {

struct EurocData {
  std::vector<ImuSample> imu;
  std::vector<GroundTruthState> gt;
};

EurocData load(const std::string& mav0) {
  return {io::read_imu_csv(mav0 + "/imu0/data.csv"), io::read_asl_groundtruth(mav0 + "/gt0/data.csv")};
}

TEST(EurocPreintegration, RelativeRotationOver1sWithinBoundAfterBiasCorrection) {
  VTI_REQUIRE_SHARED_DATA(mav0, "euroc/V1_02_imu_gt/mav0");
  const EurocData d = load(mav0);
  ASSERT_GT(d.imu.size(), 1000u);
  ASSERT_GT(d.gt.size(), 100u);
  ImuNoise noise;  // EuRoC's ADIS16448 values are the defaults
  double worst = 0, worst_uncorrected = 1e9, sum = 0, worst_v = 0;
  int windows = 0;
  for (size_t i = 0; i < d.gt.size(); i += 40) {  // one window per second
    const int64_t ti = d.gt[i].t_ns;
    size_t j = i;
    while (j < d.gt.size() && d.gt[j].t_ns < ti + 1'000'000'000) ++j;
    if (j >= d.gt.size()) break;
    const int64_t tj = d.gt[j].t_ns;
    if (ti < d.imu.front().t_ns || tj > d.imu.back().t_ns) continue;
    const Vec3 bg = d.gt[i].gyro_bias, ba = d.gt[i].accel_bias;
    const auto p = preintegrate(d.imu, ti, tj, bg, ba, noise);
    const auto p0 = preintegrate(d.imu, ti, tj, Vec3::Zero(), Vec3::Zero(), noise);
    const Mat3 Ri = d.gt[i].T_w_b.rotation(), Rj = d.gt[j].T_w_b.rotation();
    const Mat3 dR_gt = Ri.transpose() * Rj;
    const double err = so3::angle(Mat3(p.dR().transpose() * dR_gt));
    const double err0 = so3::angle(Mat3(p0.dR().transpose() * dR_gt));
    // Velocity: dv = R_i^T (v_j - v_i - g dt).
    const double dt = p.dt();
    const Vec3 vi = d.gt[i].v_w, vj = d.gt[j].v_w;
    const Vec3 dv_gt = Ri.transpose() * (vj - vi - noise.gravity_w() * dt);
    worst_v = std::max(worst_v, (p.dv() - dv_gt).norm());
    worst = std::max(worst, err);
    worst_uncorrected = std::min(worst_uncorrected, err0);
    sum += err;
    ++windows;
  }
  std::printf("EuRoC V1_02: %d windows of 1 s: rotation error mean %.3f deg, max %.3f deg (no bias: min %.3f deg);"
              " velocity error max %.3f m/s\n",
              windows, sum / windows * 180 / M_PI, worst * 180 / M_PI, worst_uncorrected * 180 / M_PI, worst_v);
  EXPECT_GE(windows, 20);
  EXPECT_LT(worst, 0.5 * M_PI / 180);  // 0.5 deg over 1 s after bias correction
  // The z gyro bias (~0.076 rad/s) alone is ~4 deg/s: without correction the check must fail.
  EXPECT_GT(worst_uncorrected, 2.0 * M_PI / 180);
  EXPECT_LT(worst_v, 0.15);
}

}  // namespace
}  // namespace vti::imu
