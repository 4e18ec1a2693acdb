// Dataset::open on the real EuRoC excerpt (ASL sensor.yaml fallback) and on a synthetic
// sequence in our extended layout (calib/, four cameras, ground truth, LiDAR GT, depth, json).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/asl.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::io {
namespace {

using test::expect_error;
using test::write_text_file;

TEST(Dataset, OpensTheEurocMicroExcerpt) {
  VTI_REQUIRE_SHARED_DATA(mav0, "euroc/V1_01_micro/mav0");
  const Dataset ds = Dataset::open(mav0);
  EXPECT_FALSE(ds.has_kalibr_calibration());
  EXPECT_EQ(ds.camera_labels(), (std::vector<std::string>{"cam0", "cam1"}));
  EXPECT_EQ(ds.frames("cam0").size(), 95u);  // rows of cam0/data.csv
  EXPECT_EQ(ds.frames("cam1").size(), 99u);
  EXPECT_EQ(ds.imu().size(), 29120u);
  EXPECT_TRUE(ds.groundtruth().empty());  // the excerpt has no ground-truth CSV
  EXPECT_FALSE(ds.lidar_gt_path());
  EXPECT_TRUE(ds.info().empty());
  const auto& c0 = ds.calibration().camera("cam0");
  EXPECT_DOUBLE_EQ(c0.model.fx, 458.654);
  EXPECT_DOUBLE_EQ(c0.rate_hz, 20.0);
  EXPECT_NEAR(c0.T_b_c.translation().y(), -0.064676986768, 1e-12);
  EXPECT_DOUBLE_EQ(ds.calibration().imu.accel_random_walk, 3.0e-3);
  EXPECT_THROW(ds.frames("cam2"), Error);
  // The root above mav0 opens the same sequence.
  EXPECT_EQ(Dataset::open(fs::path(mav0).parent_path().string()).frames("cam1").size(), 99u);

  // Only five image pairs are stored; kDrop keeps those, kError names the first missing one.
  DatasetOptions drop;
  drop.missing_images = MissingImages::kDrop;
  const Dataset present = Dataset::open(mav0, drop);
  ASSERT_EQ(present.frames("cam0").size(), 5u);
  for (const auto& r : present.frames("cam0")) {
    const cv::Mat img = read_image(r.path, {c0.model.width, c0.model.height, CV_8U, 1});
    EXPECT_FALSE(img.empty());
  }
  DatasetOptions strict;
  strict.missing_images = MissingImages::kError;
  expect_error([&] { Dataset::open(mav0, strict); }, mav0 + "/cam0/data.csv", 0, "filename");
}

// A sequence in the extended layout, written with our own writers.
struct SyntheticSequence {
  std::string root;
  Calibration calib;

  explicit SyntheticSequence(const std::string& name) : root(test::temp_dir(name)) {
    for (int i = 0; i < 4; ++i) {
      CameraCalibration c;
      c.label = "cam" + std::to_string(i);
      c.model.width = 64;
      c.model.height = 48;
      c.model.fx = c.model.fy = 50;
      c.model.cx = 31.5;
      c.model.cy = 23.5;
      c.model.distortion = i < 2 ? Distortion::kRadtan : Distortion::kEquidistant;
      c.T_b_c = SE3(Quat::Identity(), Vec3(0.1 * i, 0, 0));
      c.modality = i < 2 ? Modality::kRgb : Modality::kThermal;
      c.bit_depth = i < 2 ? 8 : 14;
      calib.cameras.push_back(c);
    }
    write_kalibr(root + "/calib/camchain-imucam.yaml", root + "/calib/imu.yaml", calib);
    for (int i = 0; i < 4; ++i) {
      std::vector<ImageRecord> recs;
      for (int k = 0; k < 3; ++k) {
        if (i >= 2 && k == 1) continue;  // a TIR frame lost to a NUC has no row
        const int64_t t = 1000000000LL + k * 40000000LL;
        const std::string path = root + "/mav0/cam" + std::to_string(i) + "/data/" + std::to_string(t) + ".png";
        write_png(path, i < 2 ? cv::Mat(48, 64, CV_8UC3, cv::Scalar(k, 2, 3)) : cv::Mat(48, 64, CV_16UC1, cv::Scalar(7000 + k)));
        recs.push_back({t, path});
      }
      write_camera_csv(root + "/mav0/cam" + std::to_string(i) + "/data.csv", recs);
    }
    std::vector<ImuSample> imu;
    for (int k = 0; k < 20; ++k) imu.push_back({1000000000LL + k * 5000000LL, Vec3(0, 0, 0.1), Vec3(0, 0, 9.81)});
    write_imu_csv(root + "/mav0/imu0/data.csv", imu);
    std::vector<GroundTruthState> gt(2);
    gt[0].t_ns = 1000000000LL;
    gt[1].t_ns = 1040000000LL;
    gt[1].T_w_b = SE3(Quat::Identity(), Vec3(0.04, 0, 0));
    write_asl_groundtruth(root + "/mav0/state_groundtruth_estimate0/data.csv", gt);
    fs::create_directories(root + "/mav0/lidar_gt");
    write_tum(root + "/mav0/lidar_gt/data.tum", {StampedPose{1000000000LL, SE3()}});
    cv::Mat depth(48, 64, CV_32FC1, cv::Scalar(4.5f));
    write_exr_depth(root + "/mav0/depth/cam0/1000000000.exr", depth);
    write_text_file(root + "/mav0/depth/cam0/data.csv", "#timestamp [ns],filename\n1000000000,1000000000.exr\n");
    write_nuc_csv(root + "/mav0/cam2/nuc.csv", {{1030000000LL, 1050000000LL}});
    write_stamp_csv(root + "/mav0/cam2/frozen.csv", {1080000000LL}, "timestamp [ns]");
    write_exposure_csv(root + "/mav0/cam0/exposure.csv", {{1000000000LL, 8000, 1}, {1040000000LL, 8000, 1}, {1080000000LL, 9000, 1.5}});
    write_text_file(root + "/sequence.json", R"({"name": "DAY-OUT", "length_m": 104.0, "platform": "wheeled"})");
  }
};

TEST(Dataset, OpensTheExtendedLayout) {
  const SyntheticSequence seq("dataset_extended");
  const Dataset ds = Dataset::open(seq.root);
  EXPECT_TRUE(ds.has_kalibr_calibration());
  EXPECT_EQ(ds.camera_labels(), (std::vector<std::string>{"cam0", "cam1", "cam2", "cam3"}));
  EXPECT_EQ(ds.frames("cam0").size(), 3u);
  EXPECT_EQ(ds.frames("cam3").size(), 2u);
  EXPECT_EQ(ds.frames("cam3")[1].t_ns, 1080000000LL);
  EXPECT_EQ(ds.calibration().camera("cam3").modality, Modality::kThermal);
  EXPECT_EQ(ds.calibration().camera("cam3").bit_depth, 14);
  EXPECT_EQ(ds.calibration().camera("cam2").model.distortion, Distortion::kEquidistant);
  EXPECT_EQ(ds.imu().size(), 20u);
  ASSERT_EQ(ds.groundtruth().size(), 2u);
  EXPECT_DOUBLE_EQ(ds.groundtruth()[1].T_w_b.translation().x(), 0.04);
  ASSERT_TRUE(ds.lidar_gt_path());
  EXPECT_EQ(read_tum(*ds.lidar_gt_path()).size(), 1u);
  EXPECT_EQ(ds.info().at("name"), "DAY-OUT");
  const auto depth = ds.depth_frames("cam0");
  ASSERT_EQ(depth.size(), 1u);
  EXPECT_FLOAT_EQ(read_exr_depth(depth[0].path).at<float>(10, 10), 4.5f);
  EXPECT_TRUE(ds.depth_frames("cam2").empty());
  ASSERT_EQ(ds.nuc_events("cam2").size(), 1u);
  EXPECT_EQ(ds.nuc_events("cam2")[0].end_ns, 1050000000LL);
  EXPECT_EQ(ds.frozen_stamps("cam2"), (std::vector<int64_t>{1080000000LL}));
  EXPECT_TRUE(ds.nuc_events("cam0").empty());
  ASSERT_EQ(ds.exposures("cam0").size(), 3u);
  EXPECT_DOUBLE_EQ(ds.exposures("cam0")[2].gain, 1.5);
  const cv::Mat tir = ds.read_frame("cam2", 0);
  EXPECT_EQ(tir.type(), CV_16UC1);
  EXPECT_EQ(tir.at<uint16_t>(0, 0), 7000);
  EXPECT_EQ(ds.read_frame("cam1", 2).type(), CV_8UC3);
  EXPECT_THROW(ds.read_frame("cam1", 3), Error);
}

TEST(DatasetBadInput, FrameOfWrongSizeOrBitDepth) {
  const SyntheticSequence seq("dataset_bad_frames");
  const Dataset ds = Dataset::open(seq.root);
  // An 8-bit image where the thermal camera needs 16-bit counts.
  write_png(ds.frames("cam3")[0].path, cv::Mat(48, 64, CV_8UC1, cv::Scalar(3)));
  expect_error([&] { ds.read_frame("cam3", 0); }, ds.frames("cam3")[0].path, 0, "bit depth");
  // An RGB image of the wrong size.
  write_png(ds.frames("cam0")[1].path, cv::Mat(40, 64, CV_8UC3, cv::Scalar(3)));
  expect_error([&] { ds.read_frame("cam0", 1); }, ds.frames("cam0")[1].path, 0, "height");
}

TEST(DatasetBadInput, MissingPiecesAndUncalibratedCameras) {
  expect_error([] { Dataset::open("/nonexistent/sequence"); }, "/nonexistent/sequence");
  {
    const SyntheticSequence seq("dataset_no_imu");
    fs::remove(seq.root + "/mav0/imu0/data.csv");
    expect_error([&] { Dataset::open(seq.root); }, seq.root + "/mav0/imu0/data.csv");
  }
  {
    const SyntheticSequence seq("dataset_extra_cam");
    fs::create_directories(seq.root + "/mav0/cam4");
    write_text_file(seq.root + "/mav0/cam4/data.csv", "#timestamp [ns],filename\n1,1.png\n");
    expect_error([&] { Dataset::open(seq.root); }, seq.root + "/mav0/cam4/data.csv");
  }
  {
    // A folder name with a camera number past int is no camera (it overflowed std::stoi).
    const SyntheticSequence seq("dataset_huge_cam_number");
    fs::create_directories(seq.root + "/mav0/cam99999999999");
    write_text_file(seq.root + "/mav0/cam99999999999/data.csv", "#timestamp [ns],filename\n1,1.png\n");
    EXPECT_EQ(Dataset::open(seq.root).camera_labels().size(), 4u);
  }
  {
    const SyntheticSequence seq("dataset_bad_json");
    write_text_file(seq.root + "/sequence.json", "{\"name\": ");
    expect_error([&] { Dataset::open(seq.root); }, seq.root + "/sequence.json");
  }
  {
    const SyntheticSequence seq("dataset_bad_imu_row");
    write_text_file(seq.root + "/mav0/imu0/data.csv", "#t\n1,0,0,0,0,0,9.8\n2,0,0,0,0,0\n");
    expect_error([&] { Dataset::open(seq.root); }, seq.root + "/mav0/imu0/data.csv", 3, "columns");
  }
  {
    const SyntheticSequence seq("dataset_no_imu_yaml");
    fs::remove(seq.root + "/calib/imu.yaml");
    expect_error([&] { Dataset::open(seq.root); }, seq.root + "/calib/imu.yaml");
  }
}

}  // namespace
}  // namespace vti::io
