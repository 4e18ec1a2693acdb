// EuRoC/ASL CSV readers and writers: real files, round trips, and every bad-input case.
#include <gtest/gtest.h>

#include <cmath>

#include "core/io/asl.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace vti::io {
namespace {

using test::expect_error;
using test::write_text_file;

const char* kImuHeader = "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

TEST(Asl, ReadsRealEurocImu) {
  VTI_REQUIRE_SHARED_DATA(path, "euroc/V1_01_micro/mav0/imu0/data.csv");
  const auto imu = read_imu_csv(path);
  ASSERT_EQ(imu.size(), 29120u);
  // First row of the file, verbatim.
  EXPECT_EQ(imu[0].t_ns, 1403715273262142976LL);
  EXPECT_DOUBLE_EQ(imu[0].gyro.x(), -0.0020943951023931952);
  EXPECT_DOUBLE_EQ(imu[0].gyro.z(), 0.07749261878854824);
  EXPECT_DOUBLE_EQ(imu[0].accel.x(), 9.0874956666666655);
  EXPECT_DOUBLE_EQ(imu[0].accel.z(), -3.6938381666666662);
  EXPECT_EQ(imu.back().t_ns, 1403715418857143040LL);
  // 200 Hz: the median step is 5 ms.
  std::vector<int64_t> dt;
  for (size_t i = 1; i < imu.size(); ++i) dt.push_back(imu[i].t_ns - imu[i - 1].t_ns);
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  EXPECT_NEAR(static_cast<double>(dt[dt.size() / 2]), 5e6, 1e4);
}

TEST(Asl, ReadsRealEurocCameraCsv) {
  VTI_REQUIRE_SHARED_DATA(path, "euroc/V1_01_micro/mav0/cam0/data.csv");
  const auto frames = read_camera_csv(path);
  ASSERT_EQ(frames.size(), 95u);
  EXPECT_EQ(frames[0].t_ns, 1403715273262142976LL);
  EXPECT_EQ(frames[0].path, test::shared_data("euroc/V1_01_micro/mav0/cam0") + "/data/1403715273262142976.png");
}

TEST(Asl, ReadsRealGroundTruthWithAndWithoutSpaces) {
  VTI_REQUIRE_SHARED_DATA(csv, "euroc/V1_01_gt_kalibr/V1_01_easy.csv");
  const auto gt = read_asl_groundtruth(csv);
  ASSERT_GT(gt.size(), 1000u);
  // 1403715273262142976,0.878895,2.1834,0.948427,0.069433,-0.824237,-0.106942,-0.551702,0.00157587,...
  EXPECT_EQ(gt[0].t_ns, 1403715273262142976LL);
  EXPECT_DOUBLE_EQ(gt[0].T_w_b.translation().y(), 2.1834);
  const Quat q = gt[0].T_w_b.so3();
  const double n = std::sqrt(0.069433 * 0.069433 + 0.824237 * 0.824237 + 0.106942 * 0.106942 + 0.551702 * 0.551702);
  EXPECT_NEAR(std::abs(q.w()), 0.069433 / n, 1e-12);  // w first in ASL files
  EXPECT_NEAR(q.x() * (q.w() > 0 ? 1 : -1), -0.824237 / n, 1e-12);
  EXPECT_DOUBLE_EQ(gt[0].v_w.x(), 0.00157587);
  EXPECT_DOUBLE_EQ(gt[0].accel_bias.z(), 0.0309774);
  VTI_REQUIRE_SHARED_DATA(gt0, "euroc/V1_02_imu_gt/mav0/gt0/data.csv");
  const auto gt2 = read_asl_groundtruth(gt0);
  ASSERT_FALSE(gt2.empty());
  EXPECT_EQ(gt2[0].t_ns, 1403715524922140000LL);
  EXPECT_DOUBLE_EQ(gt2[0].gyro_bias.z(), 0.075806);
}

TEST(Asl, RoundTripsAllThreeFiles) {
  const std::string dir = test::temp_dir("asl_round_trip");
  std::vector<ImuSample> imu(3);
  std::vector<GroundTruthState> gt(3);
  std::vector<ImageRecord> frames;
  for (int i = 0; i < 3; ++i) {
    imu[i].t_ns = 1000000000LL + i * 5000000LL;
    imu[i].gyro = Vec3(0.1 * i, -1.0 / 3.0, M_PI);
    imu[i].accel = Vec3(9.81, 1e-17, -2.5e3 * i);
    gt[i].t_ns = imu[i].t_ns;
    gt[i].T_w_b = SE3::exp((Vec6() << i, 2, 3, 0.1, -0.2 * i, 0.3).finished());
    gt[i].v_w = Vec3(1, 2, 3) * i;
    gt[i].gyro_bias = Vec3(1e-3, 2e-3, 3e-3);
    gt[i].accel_bias = Vec3(-0.1, 0.2, -0.3);
    frames.push_back({imu[i].t_ns, dir + "/cam0/data/" + std::to_string(imu[i].t_ns) + ".png"});
  }
  write_imu_csv(dir + "/imu0/data.csv", imu);
  write_asl_groundtruth(dir + "/gt/data.csv", gt);
  write_camera_csv(dir + "/cam0/data.csv", frames);
  const auto imu2 = read_imu_csv(dir + "/imu0/data.csv");
  const auto gt2 = read_asl_groundtruth(dir + "/gt/data.csv");
  const auto frames2 = read_camera_csv(dir + "/cam0/data.csv");
  ASSERT_EQ(imu2.size(), 3u);
  ASSERT_EQ(gt2.size(), 3u);
  ASSERT_EQ(frames2.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(imu2[i].t_ns, imu[i].t_ns);
    EXPECT_EQ(imu2[i].gyro, imu[i].gyro);  // %.17g round-trips bit-exactly
    EXPECT_EQ(imu2[i].accel, imu[i].accel);
    EXPECT_EQ(gt2[i].t_ns, gt[i].t_ns);
    EXPECT_LT((gt2[i].T_w_b.matrix() - gt[i].T_w_b.matrix()).norm(), 1e-15);
    EXPECT_EQ(gt2[i].v_w, gt[i].v_w);
    EXPECT_EQ(gt2[i].accel_bias, gt[i].accel_bias);
    EXPECT_EQ(frames2[i].t_ns, frames[i].t_ns);
    EXPECT_EQ(frames2[i].path, frames[i].path);
  }
}

TEST(Asl, GroundTruthPoseOnlyRowsAreAccepted) {
  const std::string f = write_text_file(test::temp_dir("asl_gt8") + "/data.csv",
                                        "#t,px,py,pz,qw,qx,qy,qz\n100,1,2,3,1,0,0,0\n200,1,2,3,0,1,0,0\n");
  const auto gt = read_asl_groundtruth(f);
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[1].v_w, Vec3::Zero());
  EXPECT_NEAR(so3::angle(gt[1].T_w_b.rotation()), M_PI, 1e-12);
}

TEST(AslBadInput, MissingFile) {
  const std::string f = test::temp_dir("asl_missing") + "/nope.csv";
  expect_error([&] { read_imu_csv(f); }, f);
  expect_error([&] { read_camera_csv(f); }, f);
  expect_error([&] { read_asl_groundtruth(f); }, f);
}

TEST(AslBadInput, WrongColumnCount) {
  const std::string dir = test::temp_dir("asl_columns");
  const std::string imu = write_text_file(dir + "/imu.csv", std::string(kImuHeader) +
                                                                 "100,0,0,0,0,0,9.8\n200,0,0,0,0,9.8\n");
  const std::string msg = expect_error([&] { read_imu_csv(imu); }, imu, 3, "columns");
  EXPECT_NE(msg.find("got 6"), std::string::npos) << msg;
  const std::string cam = write_text_file(dir + "/cam.csv", "#timestamp [ns],filename\n100,100.png,extra\n");
  expect_error([&] { read_camera_csv(cam); }, cam, 2, "columns");
  const std::string gt = write_text_file(dir + "/gt.csv", "#t\n100,1,2,3,1,0,0,0,5\n");
  expect_error([&] { read_asl_groundtruth(gt); }, gt, 2, "columns");
}

TEST(AslBadInput, NonMonotonicAndDuplicateTimestamps) {
  const std::string dir = test::temp_dir("asl_stamps");
  const std::string back = write_text_file(dir + "/back.csv", std::string(kImuHeader) +
                                                                   "100,0,0,0,0,0,9.8\n300,0,0,0,0,0,9.8\n200,0,0,0,0,0,9.8\n");
  std::string msg = expect_error([&] { read_imu_csv(back); }, back, 4, "timestamp");
  EXPECT_NE(msg.find("non-monotonic"), std::string::npos) << msg;
  const std::string dup = write_text_file(dir + "/dup.csv", "#timestamp [ns],filename\n100,a.png\n100,b.png\n");
  msg = expect_error([&] { read_camera_csv(dup); }, dup, 3, "timestamp");
  EXPECT_NE(msg.find("duplicate"), std::string::npos) << msg;
  const std::string gt = write_text_file(dir + "/gt.csv", "#t\n200,1,2,3,1,0,0,0\n100,1,2,3,1,0,0,0\n");
  expect_error([&] { read_asl_groundtruth(gt); }, gt, 3, "timestamp");
}

TEST(AslBadInput, NanAndInfInImuAndGroundTruth) {
  const std::string dir = test::temp_dir("asl_nan");
  const std::string imu = write_text_file(dir + "/imu.csv", std::string(kImuHeader) + "100,0,nan,0,0,0,9.8\n");
  expect_error([&] { read_imu_csv(imu); }, imu, 2, "w_RS_S_y");
  const std::string imu_inf = write_text_file(dir + "/imu_inf.csv", std::string(kImuHeader) + "100,0,0,0,0,0,9.8\n105,0,0,0,inf,0,9.8\n");
  expect_error([&] { read_imu_csv(imu_inf); }, imu_inf, 3, "a_RS_S_x");
  const std::string gt = write_text_file(dir + "/gt.csv", "#t\n100,1,-inf,3,1,0,0,0\n");
  expect_error([&] { read_asl_groundtruth(gt); }, gt, 2, "p_RS_R_y");
  const std::string gt_nan = write_text_file(dir + "/gt_nan.csv", "#t\n100,1,2,3,NaN,0,0,0,0,0,0,0,0,0,0,0,0\n");
  expect_error([&] { read_asl_groundtruth(gt_nan); }, gt_nan, 2, "q_RS_w");
}

TEST(AslBadInput, MalformedNumbersAndQuaternions) {
  const std::string dir = test::temp_dir("asl_malformed");
  const std::string imu = write_text_file(dir + "/imu.csv", std::string(kImuHeader) + "100,0,0,0x,0,0,9.8\n");
  expect_error([&] { read_imu_csv(imu); }, imu, 2, "w_RS_S_z");
  const std::string stamp = write_text_file(dir + "/stamp.csv", std::string(kImuHeader) + "1.5e9,0,0,0,0,0,9.8\n");
  expect_error([&] { read_imu_csv(stamp); }, stamp, 2, "timestamp");
  const std::string q = write_text_file(dir + "/q.csv", "#t\n100,1,2,3,0.5,0,0,0\n");
  expect_error([&] { read_asl_groundtruth(q); }, q, 2, "q_RS");
}

}  // namespace
}  // namespace vti::io

namespace vti::io {
namespace {

TEST(Asl, ExposureNucAndFrozenFilesRoundTrip) {
  const std::string dir = test::temp_dir("asl_extras");
  write_exposure_csv(dir + "/exposure.csv", {{100, 5000.5, 1.0}, {200, 4000.0, 2.5}});
  const auto e = read_exposure_csv(dir + "/exposure.csv");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_DOUBLE_EQ(e[0].exposure_us, 5000.5);
  EXPECT_DOUBLE_EQ(e[1].gain, 2.5);
  write_nuc_csv(dir + "/nuc.csv", {{1000, 1500}, {9000, 9800}});
  const auto n = read_nuc_csv(dir + "/nuc.csv");
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[1].end_ns, 9800);
  write_stamp_csv(dir + "/frozen.csv", {1600, 1640}, "timestamp [ns]");
  EXPECT_EQ(read_stamp_csv(dir + "/frozen.csv"), (std::vector<int64_t>{1600, 1640}));
}

TEST(AslBadInput, ExposureNucAndFrozenRows) {
  const std::string dir = test::temp_dir("asl_extras_bad");
  const std::string exp0 = test::write_text_file(dir + "/exp.csv", "#t,e,g\n100,0,1\n");
  test::expect_error([&] { read_exposure_csv(exp0); }, exp0, 2, "exposure_us");
  const std::string nuc = test::write_text_file(dir + "/nuc.csv", "#s,e\n100,200\n150,300\n");
  test::expect_error([&] { read_nuc_csv(nuc); }, nuc, 3, "start");
  const std::string rev = test::write_text_file(dir + "/rev.csv", "#s,e\n300,200\n");
  test::expect_error([&] { read_nuc_csv(rev); }, rev, 2, "end");
  const std::string frozen = test::write_text_file(dir + "/frozen.csv", "#t\n5\n5\n");
  test::expect_error([&] { read_stamp_csv(frozen); }, frozen, 3, "timestamp");
}

TEST(Asl, HeaderWithoutHashIsSkippedButNanIsNot) {
  const std::string dir = test::temp_dir("asl_header");
  const std::string plain = test::write_text_file(dir + "/plain.csv", "timestamp,filename\n100,a.png\n");
  EXPECT_EQ(read_camera_csv(plain).size(), 1u);
  const std::string nan = test::write_text_file(dir + "/nan.csv", "nan,0,0,0,0,0,9.8\n");
  test::expect_error([&] { read_imu_csv(nan); }, nan, 1, "timestamp");
}

}  // namespace
}  // namespace vti::io
