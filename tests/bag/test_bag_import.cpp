// vti import-bag on small bags written here with rosbag's C++ writer: each supported message
// form arrives as the sequence layout wants it, and each bad input ends in one error naming the
// bag, the topic and the message.
#include <gtest/gtest.h>

#include <rosbag/bag.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/bag/bag_topics.hpp"
#include "core/bag/import_bag.hpp"
#include "core/bag/ros_messages.hpp"
#include "core/common/error.hpp"
#include "core/io/asl.hpp"
#include "core/io/dataset.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::bag {
namespace {

constexpr int kW = 8, kH = 6;
constexpr int64_t kT0 = 1'500'000'000'123LL;  // ns; not a whole second, so no rounding hides
constexpr int64_t kFrameNs = 40'000'000, kImuNs = 5'000'000;

// cam0 RGB and cam2 TIR, 8x6. `extensions` false leaves out our modality/bit_depth/rate_hz keys,
// as a camchain straight from Kalibr does.
std::string write_camchain(const std::string& dir, bool extensions) {
  Calibration calib;
  for (const char* label : {"cam0", "cam2"}) {
    CameraCalibration c;
    c.label = label;
    c.model.fx = c.model.fy = 10;
    c.model.cx = 4;
    c.model.cy = 3;
    c.model.width = kW;
    c.model.height = kH;
    c.modality = std::string(label) == "cam2" ? Modality::kThermal : Modality::kRgb;
    c.bit_depth = c.modality == Modality::kThermal ? 14 : 8;
    c.rate_hz = 25;
    calib.cameras.push_back(c);
  }
  io::write_kalibr(dir + "/camchain.yaml", dir + "/imu.yaml", calib);
  if (!extensions) {
    std::ifstream in(dir + "/camchain.yaml");
    std::string line, kept;
    while (std::getline(in, line))
      if (line.find("modality") == std::string::npos && line.find("bit_depth") == std::string::npos &&
          line.find("rate_hz") == std::string::npos)
        kept += line + "\n";
    std::ofstream(dir + "/camchain.yaml") << kept;
  }
  return dir + "/camchain.yaml";
}

cv::Mat rgb_pattern(int k) {
  cv::Mat m(kH, kW, CV_8UC3);
  for (int r = 0; r < kH; ++r)
    for (int c = 0; c < kW; ++c) m.at<cv::Vec3b>(r, c) = cv::Vec3b(uchar(10 * c + k), uchar(20 * r), uchar(200 - k));
  return m;
}

cv::Mat tir_pattern(int k) {
  cv::Mat m(kH, kW, CV_16UC1);
  for (int r = 0; r < kH; ++r)
    for (int c = 0; c < kW; ++c) m.at<uint16_t>(r, c) = uint16_t(4000 + 300 * r + 7 * c + k);  // > 255: both bytes matter
  return m;
}

struct Streams {
  int frames = 4;
  std::function<void(rosbag::Bag&, int, int64_t)> cam0, cam2;
  std::function<int64_t(int)> imu_stamp = [](int i) { return kT0 + i * kImuNs; };
  int imu_samples = 40;
};

Streams default_streams() {
  Streams s;
  s.cam0 = [](rosbag::Bag& b, int k, int64_t t) {
    cv::Mat rgb;
    cv::cvtColor(rgb_pattern(k), rgb, cv::COLOR_BGR2RGB);
    auto msg = image_msg(rgb, t, "cam0", k);
    msg.encoding = "rgb8";
    b.write("/left/image", ros_time(t, "t"), msg);
  };
  s.cam2 = [](rosbag::Bag& b, int k, int64_t t) {
    sensor_msgs::CompressedImage msg;
    msg.header.stamp = ros_time(t, "t");
    msg.format = "mono16; png compressed";
    cv::imencode(".png", tir_pattern(k), msg.data);
    b.write("/thermal/image/compressed", ros_time(t, "t"), msg);
  };
  return s;
}

void write_bag(const std::string& path, const Streams& s) {
  rosbag::Bag b(path, rosbag::bagmode::Write);
  for (int k = 0; k < s.frames; ++k) {
    const int64_t t = kT0 + k * kFrameNs;
    if (s.cam0) s.cam0(b, k, t);
    if (s.cam2) s.cam2(b, k, t);
  }
  for (int i = 0; i < s.imu_samples; ++i) {
    ImuSample smp;
    smp.t_ns = s.imu_stamp(i);
    smp.gyro = Vec3(0.1 * i, -0.2, 1.0 / 3.0);
    smp.accel = Vec3(0.0, 9.81, 1e-7 * i);
    // The bag time keeps the write order; only the header stamp (what the import uses) varies.
    b.write("/imu", ros_time(kT0 + i * kImuNs, "t"), imu_msg(smp, "imu0", i));
  }
  for (int k = 0; k < 3; ++k) {
    nav_msgs::Odometry odom;
    odom.header.stamp = ros_time(kT0 + k * 100'000'000, "t");
    odom.pose.pose.position.x = k;
    odom.pose.pose.orientation.w = 1;
    b.write("/odom", odom.header.stamp, odom);
  }
}

BagTopics topics() {
  BagTopics t;
  t.cam0 = "/left/image";
  t.cam2 = "/thermal/image/compressed";
  t.imu0 = "/imu";
  t.groundtruth = "/odom";
  return t;
}

struct Fixture {
  std::string dir, bag, camchain;
  BagImportRequest request() const {
    BagImportRequest r;
    r.bag = bag;
    r.topics = topics();
    r.camchain = camchain;
    r.imu_yaml = dir + "/imu.yaml";
    r.out = dir + "/seq";
    r.quiet = true;
    return r;
  }
};

Fixture make(const std::string& name, const Streams& s, bool extensions = true) {
  Fixture f;
  f.dir = test::temp_dir(name);
  f.bag = f.dir + "/in.bag";
  f.camchain = write_camchain(f.dir, extensions);
  write_bag(f.bag, s);
  return f;
}

// The import must fail with one message that starts with the bag and holds `part`.
void expect_import_error(const BagImportRequest& r, const std::string& part) {
  try {
    import_bag(r, Logger::silent());
    ADD_FAILURE() << "no error; expected one holding: " << part;
  } catch (const Error& e) {
    EXPECT_EQ(e.context().file, r.bag) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(BagImport, ConvertsEveryStreamExactly) {
  const Fixture f = make("bag_import_ok", default_streams());
  const auto result = import_bag(f.request(), Logger::silent());
  ASSERT_EQ(result.streams.size(), 4u);
  EXPECT_EQ(result.streams[0].messages, 4u);
  EXPECT_NEAR(result.streams[0].rate_hz(), 25.0, 1e-9);
  EXPECT_EQ(result.streams[2].messages, 40u);
  EXPECT_EQ(result.streams[3].type, "nav_msgs/Odometry");

  const io::Dataset ds = io::Dataset::open(f.dir + "/seq");
  ASSERT_EQ(ds.frames("cam0").size(), 4u);
  ASSERT_EQ(ds.frames("cam2").size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(ds.frames("cam0")[k].t_ns, kT0 + k * kFrameNs);
    // rgb8 arrives as the BGR PNG of the layout; PNG counts as 16-bit counts, unchanged.
    EXPECT_EQ(cv::norm(ds.read_frame("cam0", k), rgb_pattern(k), cv::NORM_INF), 0.0) << k;
    EXPECT_EQ(cv::norm(ds.read_frame("cam2", k), tir_pattern(k), cv::NORM_INF), 0.0) << k;
  }
  ASSERT_EQ(ds.imu().size(), 40u);
  EXPECT_EQ(ds.imu()[7].t_ns, kT0 + 7 * kImuNs);
  EXPECT_EQ(ds.imu()[7].gyro, Vec3(0.1 * 7, -0.2, 1.0 / 3.0));  // bit-exact through the bag and the CSV
  EXPECT_EQ(ds.imu()[7].accel, Vec3(0.0, 9.81, 1e-7 * 7));
  ASSERT_TRUE(ds.lidar_gt_path());
  EXPECT_TRUE(ds.has_kalibr_calibration());
  EXPECT_EQ(ds.calibration().camera("cam2").modality, Modality::kThermal);
}

TEST(BagImport, InfersWhatAPlainKalibrCamchainLeavesOut) {
  const Fixture f = make("bag_import_infer", default_streams(), false);
  import_bag(f.request(), Logger::silent());
  const Calibration c = io::read_kalibr(f.dir + "/seq/calib/camchain-imucam.yaml", f.dir + "/seq/calib/imu.yaml");
  EXPECT_EQ(c.camera("cam0").modality, Modality::kRgb);
  EXPECT_EQ(c.camera("cam0").bit_depth, 8);
  EXPECT_EQ(c.camera("cam2").modality, Modality::kThermal);  // from the 16-bit images
  EXPECT_EQ(c.camera("cam2").bit_depth, 14);
  EXPECT_NEAR(c.camera("cam2").rate_hz, 25.0, 1e-9);  // measured: 40 ms between stamps
}

TEST(BagImport, DecodesJpegAndBigEndianMono16) {
  Streams s = default_streams();
  s.cam0 = [](rosbag::Bag& b, int k, int64_t t) {
    sensor_msgs::CompressedImage msg;
    msg.header.stamp = ros_time(t, "t");
    msg.format = "jpeg";
    cv::imencode(".jpg", rgb_pattern(k), msg.data, {cv::IMWRITE_JPEG_QUALITY, 100});
    b.write("/left/image", msg.header.stamp, msg);
  };
  s.cam2 = [](rosbag::Bag& b, int k, int64_t t) {
    auto msg = image_msg(tir_pattern(k), t, "cam2", k);
    msg.is_bigendian = 1;
    for (size_t i = 0; i + 1 < msg.data.size(); i += 2) std::swap(msg.data[i], msg.data[i + 1]);
    b.write("/thermal/image/compressed", msg.header.stamp, msg);
  };
  const Fixture f = make("bag_import_jpeg", s);
  import_bag(f.request(), Logger::silent());
  const io::Dataset ds = io::Dataset::open(f.dir + "/seq");
  for (int k = 0; k < 4; ++k) {
    const cv::Mat jpeg = ds.read_frame("cam0", k);
    ASSERT_EQ(jpeg.type(), CV_8UC3);
    EXPECT_LE(cv::norm(jpeg, rgb_pattern(k), cv::NORM_INF), 40.0);  // lossy, but the same picture
    EXPECT_EQ(cv::norm(ds.read_frame("cam2", k), tir_pattern(k), cv::NORM_INF), 0.0) << k;
  }
}

TEST(BagImport, MissingTopicIsNamed) {
  const Fixture f = make("bag_import_missing", default_streams());
  BagImportRequest r = f.request();
  r.topics.cam2 = "/thermal/nope";
  expect_import_error(r, "topic /thermal/nope (cam2) is not in the bag");
  EXPECT_FALSE(fs::exists(r.out)) << "nothing is written before the topics are checked";
}

TEST(BagImport, UnknownEncodingNamesTopicAndMessage) {
  Streams s = default_streams();
  auto good = s.cam0;
  s.cam0 = [good](rosbag::Bag& b, int k, int64_t t) {
    if (k != 2) return good(b, k, t);
    auto msg = image_msg(rgb_pattern(k), t, "cam0", k);
    msg.encoding = "yuv422";
    b.write("/left/image", msg.header.stamp, msg);
  };
  const Fixture f = make("bag_import_encoding", s);
  expect_import_error(f.request(), "topic /left/image, message 2: unknown image encoding 'yuv422'");
}

TEST(BagImport, StampsOutOfOrderAreNamed) {
  Streams s = default_streams();
  s.imu_stamp = [](int i) { return kT0 + (i == 9 ? 7 : i) * kImuNs; };
  const Fixture f = make("bag_import_order", s);
  expect_import_error(f.request(), "topic /imu, message 9: header stamp " + std::to_string(kT0 + 7 * kImuNs) +
                                       " ns is not after the previous message's " + std::to_string(kT0 + 8 * kImuNs));
}

TEST(BagImport, ImuGapLongerThanTheOptionIsAnError) {
  Streams s = default_streams();
  s.imu_stamp = [](int i) { return kT0 + i * kImuNs + (i >= 20 ? 150'000'000 : 0); };
  const Fixture f = make("bag_import_gap", s);
  BagImportRequest r = f.request();
  expect_import_error(r, "topic /imu, message 20: IMU gap of 0.155 s after the previous message (max_imu_gap_s 0.1)");
  EXPECT_FALSE(fs::exists(r.out)) << "a failed import leaves no half sequence";
  r.options.max_imu_gap_s = 0.2;
  EXPECT_NO_THROW(import_bag(r, Logger::silent()));
}

TEST(BagImport, ImageSizeDisagreeingWithTheCamchainIsNamed) {
  Streams s = default_streams();
  s.cam0 = [](rosbag::Bag& b, int k, int64_t t) {
    cv::Mat big(kH + 1, kW, CV_8UC3, cv::Scalar(1, 2, 3));
    b.write("/left/image", ros_time(t, "t"), image_msg(big, t, "cam0", k));
  };
  const Fixture f = make("bag_import_size", s);
  expect_import_error(f.request(), "topic /left/image, message 0: 8x7 image, the camchain's cam0.resolution is 8x6");
}

TEST(BagImport, GroundTruthFromATumFile) {
  const Fixture f = make("bag_import_tum", default_streams());
  Trajectory gt;
  for (int k = 0; k < 5; ++k) gt.push_back({kT0 + k * 50'000'000, SE3(Quat::Identity(), Vec3(0.5 * k, 0, 1))});
  io::write_tum(f.dir + "/gt.tum", gt);
  BagImportRequest r = f.request();
  r.topics.groundtruth.clear();
  r.topics.groundtruth_tum = f.dir + "/gt.tum";
  const auto result = import_bag(r, Logger::silent());
  EXPECT_EQ(result.streams.back().type, "TUM file");
  const Trajectory back = io::read_tum(r.out + "/mav0/lidar_gt/data.tum");
  ASSERT_EQ(back.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(back[k].t_ns, gt[k].t_ns);
    EXPECT_NEAR(back[k].T_w_b.translation().x(), 0.5 * k, 1e-9);
  }
}

TEST(BagImport, WrongMessageTypeIsNamed) {
  const Fixture f = make("bag_import_type", default_streams());
  BagImportRequest r = f.request();
  r.topics.imu0 = "/odom";
  r.topics.groundtruth.clear();
  expect_import_error(r, "topic /odom, message 0: message of type nav_msgs/Odometry (expected sensor_msgs/Imu)");
}

TEST(BagTopicsFile, UnknownKeysAndIncompleteFilesAreRejected) {
  const std::string dir = test::temp_dir("bag_topics_file");
  auto expect_bad = [&](const std::string& text, const std::string& part) {
    std::ofstream(dir + "/t.json") << text;
    try {
      read_bag_topics(dir + "/t.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_bad(R"({"cam0": "/a", "imu0": "/i", "camera4": "/b"})", "camera4");
  expect_bad(R"({"imu0": "/i"})", "no camera topic");
  expect_bad(R"({"cam0": "/a"})", "the IMU topic is required");
  expect_bad(R"({"cam0": "/a", "cam1": "/a", "imu0": "/i"})", "topic /a is given twice");
  std::ofstream(dir + "/t.json") << R"({"cam0": "/a", "imu0": "/i", "groundtruth_tum": "gt.tum"})";
  EXPECT_EQ(read_bag_topics(dir + "/t.json").groundtruth_tum, dir + "/gt.tum");
}

}  // namespace
}  // namespace vti::bag
