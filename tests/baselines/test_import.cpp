// Importers: a fixture in each system's documented output format -> poses in our convention
// (body/IMU frame, ns). Plus the hand-computed camera->body frame change and the JPL quaternion.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "baselines_adapters/common/native_rows.hpp"
#include "baselines_adapters/registry.hpp"
#include "core/common/error.hpp"
#include "tests/support/test_support.hpp"

namespace vti::baselines {
namespace bl = ::vti::baselines;  // gtest fixtures have a member named Setup()
namespace {

std::string fixture(const std::string& name, const std::string& text) {
  const std::string dir = test::process_temp_dir("baselines_import_" + name);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

Trajectory import(const std::string& system, const std::string& format, const std::string& path,
                  bl::Setup setup = bl::Setup::kStereoRgb) {
  return find_adapter(system).import_trajectory(path, format, Calibration{}, setup);
}

const double kS = std::sqrt(0.5);

TEST(BaselineImport, VinsFusionCsvIsNsPositionThenWxyz) {
  // visualization.cpp: stamp*1e9 (0 decimals), p, q.w q.x q.y q.z, v, trailing comma.
  const auto t = import("vins-fusion", "vio_csv",
                        fixture("vio.csv", "1403636579763555584,1.00000,2.00000,3.00000,0.70711,0.70711,0.00000,0.00000,"
                                           "0.1,0.2,0.3,\n1403636579813555584,1.5,2,3,1,0,0,0,0,0,0,\n"));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].t_ns, 1403636579763555584LL);
  EXPECT_NEAR(t[0].T_w_b.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(t[0].T_w_b.translation().z(), 3.0, 1e-12);
  // w first in the file: this is a +90 deg rotation about x.
  EXPECT_NEAR(t[0].T_w_b.so3().w(), kS, 1e-5);
  EXPECT_NEAR(t[0].T_w_b.so3().x(), kS, 1e-5);
  EXPECT_NEAR((t[0].T_w_b.rotation() * Vec3::UnitY()).z(), 1.0, 1e-5);
}

TEST(BaselineImport, OrbSlam3EurocIsFloatNanosecondsBodyPose) {
  const auto t = import("orbslam3", "euroc",
                        fixture("f.txt", "1403636579763555584.000000 1.000000000 2.0 3.0 0.0 0.0 0.707106781 0.707106781\n"
                                         "1403636579813555712.700000 1.1 2.0 3.0 0.0 0.0 0.0 1.0\n"));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].t_ns, 1403636579763555584LL);
  EXPECT_EQ(t[1].t_ns, 1403636579813555713LL);  // rounded, not truncated
  EXPECT_NEAR(t[0].T_w_b.so3().z(), kS, 1e-9);
}

TEST(BaselineImport, CameraFramePosesBecomeBodyPosesHandComputed) {
  // T_b_c: camera rotated +90 deg about z, 0.1 m along x of the body.
  // A camera at (1,2,3) with identity attitude has its body at p_c_b = R_c_b (-t_b_c):
  // R_c_b = Rz(-90), -t = (-0.1, 0, 0) -> (0, 0.1, 0): body at (1, 2.1, 3), attitude Rz(-90).
  const SE3 T_b_c(so3::exp(Vec3(0, 0, M_PI / 2)), Vec3(0.1, 0, 0));
  const Trajectory cam = {{5, SE3(Quat::Identity(), Vec3(1, 2, 3))}};
  const Trajectory body = camera_to_body(cam, T_b_c);
  ASSERT_EQ(body.size(), 1u);
  EXPECT_NEAR(body[0].T_w_b.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(body[0].T_w_b.translation().y(), 2.1, 1e-12);
  EXPECT_NEAR(body[0].T_w_b.translation().z(), 3.0, 1e-12);
  EXPECT_NEAR(body[0].T_w_b.so3().w(), kS, 1e-12);
  EXPECT_NEAR(body[0].T_w_b.so3().z(), -kS, 1e-12);

  // The same through the ORB-SLAM3 "tum" importer (SaveTrajectoryTUM writes Twc, seconds).
  Calibration calib;
  CameraCalibration c0;
  c0.label = "cam0";
  c0.T_b_c = T_b_c;
  calib.cameras.push_back(c0);
  const auto t = find_adapter("orbslam3").import_trajectory(
      fixture("tum.txt", "1403636579.763555584 1 2 3 0 0 0 1\n"), "tum", calib, bl::Setup::kStereoRgb);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].t_ns, 1403636579763555584LL);
  EXPECT_NEAR(t[0].T_w_b.translation().y(), 2.1, 1e-12);
}

TEST(BaselineImport, OpenVinsJplQuaternionIsBodyAttitude) {
  // JPL: C(q) = (2 q4^2 - 1) I - 2 q4 [q x] + 2 q q^T is R_GtoI. Check by hand that the file's
  // components give R_GtoI = Rz(-90), i.e. the body (IMU) is yawed +90 in the world.
  const Vec3 qv(0, 0, kS);
  const double q4 = kS;
  const Mat3 C = (2 * q4 * q4 - 1) * Mat3::Identity() - 2 * q4 * hat(qv) + 2 * qv * qv.transpose();
  EXPECT_NEAR((C * Vec3::UnitX()).y(), -1.0, 1e-12);  // Rz(-90) maps x to -y
  const auto t = import("openvins", "total_state",
                        fixture("ov.txt", "# timestamp(s) q p v bg ba\n1403636579.76356 0.000000 0.000000 0.707107 "
                                          "0.707107 1.0 2.0 3.0 0 0 0 0 0 0 0 0 0\n"));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].t_ns, 1403636579763560000LL);
  EXPECT_TRUE(t[0].T_w_b.rotation().isApprox(C.transpose(), 1e-6));
  EXPECT_NEAR((t[0].T_w_b.rotation() * Vec3::UnitX()).y(), 1.0, 1e-6);
  EXPECT_NEAR(t[0].T_w_b.translation().y(), 2.0, 1e-12);
  // ov_eval's pose_to_file: TUM order, Hamilton.
  const auto e = import("openvins", "ov_eval", fixture("ove.txt", "1.5 1 2 3 0 0 0.707107 0.707107\n"));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].t_ns, 1'500'000'000LL);
  EXPECT_NEAR((e[0].T_w_b.rotation() * Vec3::UnitX()).y(), 1.0, 1e-6);
}

TEST(BaselineImport, Okvis2CsvSkipsHeaderAndReadsXyzw) {
  const auto t = import("okvis2", "okvis_csv",
                        fixture("okvis.csv", "timestamp, p_WS_W_x, p_WS_W_y, p_WS_W_z, q_WS_x, q_WS_y, q_WS_z, q_WS_w, "
                                             "v_WS_W_x\n1403636579763555584, 1, 2, 3, 0.707106781, 0, 0, 0.707106781, 0\n"));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].t_ns, 1403636579763555584LL);
  EXPECT_NEAR(t[0].T_w_b.so3().x(), kS, 1e-9);
}

TEST(BaselineImport, DmvioAndRovtioTumSeconds) {
  for (const std::string sys : {"dmvio", "rovtio"}) {
    const std::string fmt = sys == "dmvio" ? "scaled" : "tum";
    const auto t = import(sys, fmt, fixture(sys + ".txt", "1403636579.763555584 1 2 3 0 0 0 1\n2.0 4 5 6 0 0 1 0\n"),
                          sys == "dmvio" ? bl::Setup::kMonoRgb : bl::Setup::kRgbTir);
    ASSERT_EQ(t.size(), 2u) << sys;
    EXPECT_EQ(t[0].t_ns, 1403636579763555584LL) << sys;
    EXPECT_NEAR(t[1].T_w_b.translation().z(), 6.0, 1e-12) << sys;
    EXPECT_NEAR(std::abs(t[1].T_w_b.so3().z()), 1.0, 1e-12) << sys;
  }
}

TEST(BaselineImport, CutLastLineIsDroppedButMalformedMiddleLineIsAnError) {
  const auto t = import("rovtio", "tum", fixture("cut.txt", "1.0 1 2 3 0 0 0 1\n1.04 1 2 3 0 0 0 1\n1.08 1 2"));
  EXPECT_EQ(t.size(), 2u);
  const std::string bad = fixture("bad.txt", "1.0 1 2 3 0 0 0 1\n1.04 1 2 x 0 0 0 1\n1.08 1 2 3 0 0 0 1\n");
  try {
    import("rovtio", "tum", bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().line, 2);
    EXPECT_EQ(e.context().file, bad);
  }
  EXPECT_THROW(import("rovtio", "tum", fixture("zeroq.txt", "1.0 1 2 3 0 0 0 0\n1.1 1 2 3 0 0 0 1\n")), Error);
  EXPECT_THROW(import("rovtio", "tum", "/nonexistent/file.txt"), Error);
  EXPECT_THROW(import("rovtio", "nonsense", bad), Error);
}

}  // namespace
}  // namespace vti::baselines
