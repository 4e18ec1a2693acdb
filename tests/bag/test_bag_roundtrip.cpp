// vti export-bag and vti import-bag through the program, on a short smoke DAY-OUT: the round
// trip gives back every image pixel, IMU row and stamp; a bag that Debian's python3-rosbag
// wrote (other topics, encodings and message types) imports to the same sequence, and
// `vti run` on it gives the very trajectory of the original.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/common/log.hpp"
#include "core/config/config.hpp"
#include "core/io/asl.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/io/tum.hpp"
#include "sequences/generate.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti {
namespace {

using test::slurp;

int run(const std::string& cmd) {
  std::fprintf(stderr, "$ %s\n", cmd.c_str());
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// A 2.5 s smoke DAY-OUT, generated once per vti binary and shared by the cases (each is its
/// own process; the finished sequence is renamed into place).
std::string smoke_sequence() {
  const std::string stamp = std::to_string(fs::last_write_time(test::vti_binary()).time_since_epoch().count());
  const fs::path cache = fs::path(test::build_dir()) / "test_cache" / "bags" / stamp;
  const fs::path seq = cache / "DAY-OUT";
  if (fs::exists(seq / "sequence.json")) return seq.string();
  std::error_code ec;
  if (fs::is_directory(cache.parent_path()))
    for (const auto& e : fs::directory_iterator(cache.parent_path()))
      if (e.path().filename() != stamp) fs::remove_all(e.path(), ec);
  const std::string tmp = test::process_temp_dir("bags_gen");
  auto spec = sequences::sequence_spec("DAY-OUT");
  auto profile = sequences::profile_by_name("smoke", "DAY-OUT");
  profile.max_duration_s = 2.5;
  const auto r = sequences::generate(spec, profile, tmp, 11, Logger::silent(), true);
  fs::create_directories(cache);
  fs::rename(r.path, seq, ec);
  fs::remove_all(tmp);
  return seq.string();
}

/// Every camera image and stamp, IMU row and ground-truth stamp of `copy` equals `source`'s.
void expect_same_streams(const std::string& source, const std::string& copy) {
  const io::Dataset a = io::Dataset::open(source), b = io::Dataset::open(copy);
  ASSERT_EQ(a.camera_labels(), b.camera_labels());
  for (const auto& label : a.camera_labels()) {
    ASSERT_EQ(a.frames(label).size(), b.frames(label).size()) << label;
    ASSERT_FALSE(a.frames(label).empty()) << label;
    for (size_t i = 0; i < a.frames(label).size(); ++i) {
      ASSERT_EQ(a.frames(label)[i].t_ns, b.frames(label)[i].t_ns) << label << " " << i;
      const cv::Mat pa = a.read_frame(label, i), pb = b.read_frame(label, i);
      ASSERT_EQ(pa.type(), pb.type()) << label << " " << i;
      ASSERT_EQ(cv::norm(pa, pb, cv::NORM_INF), 0.0) << label << " frame " << i;
      // The import encodes PNGs as the generator does, so even the files are the same.
      ASSERT_EQ(slurp(a.frames(label)[i].path), slurp(b.frames(label)[i].path)) << b.frames(label)[i].path;
    }
  }
  EXPECT_EQ(slurp(a.mav0_dir() + "/imu0/data.csv"), slurp(b.mav0_dir() + "/imu0/data.csv"));
  ASSERT_EQ(a.imu().size(), b.imu().size());
  for (size_t i = 0; i < a.imu().size(); ++i) {
    ASSERT_EQ(a.imu()[i].t_ns, b.imu()[i].t_ns) << i;
    ASSERT_EQ(a.imu()[i].gyro, b.imu()[i].gyro) << i;  // bit-exact doubles
    ASSERT_EQ(a.imu()[i].accel, b.imu()[i].accel) << i;
  }
  ASSERT_TRUE(a.lidar_gt_path() && b.lidar_gt_path());
  const Trajectory ga = io::read_tum(*a.lidar_gt_path()), gb = io::read_tum(*b.lidar_gt_path());
  ASSERT_EQ(ga.size(), gb.size());
  for (size_t i = 0; i < ga.size(); ++i) {
    ASSERT_EQ(ga[i].t_ns, gb[i].t_ns) << i;
    // TUM keeps 9 decimals; re-normalising the read quaternion moves the last one at most.
    EXPECT_LE((ga[i].T_w_b.translation() - gb[i].T_w_b.translation()).norm(), 2e-9) << i;
    EXPECT_LE(ga[i].T_w_b.so3().angularDistance(gb[i].T_w_b.so3()), 1e-8) << i;
  }
}

TEST(BagRoundTrip, ExportThenImportGivesBackEveryStream) {
  const std::string seq = smoke_sequence();
  const std::string dir = test::temp_dir("bag_roundtrip");
  const std::string vti = test::vti_binary();
  ASSERT_EQ(run(vti + " export-bag --sequence " + seq + " --out " + dir + "/seq.bag --topics-out " + dir +
                "/topics.json --quiet > " + dir + "/export.txt 2>&1"),
            0)
      << slurp(dir + "/export.txt");
  ASSERT_EQ(run(vti + " import-bag --bag " + dir + "/seq.bag --topics " + dir + "/topics.json --calib " + seq +
                "/calib/camchain-imucam.yaml --out " + dir + "/imported --quiet > " + dir + "/import.txt 2>&1"),
            0)
      << slurp(dir + "/import.txt");
  const std::string summary = slurp(dir + "/import.txt");
  EXPECT_NE(summary.find("/cam2/image_raw"), std::string::npos) << summary;
  EXPECT_NE(summary.find("200.000 Hz"), std::string::npos) << summary;
  expect_same_streams(seq, dir + "/imported");
}

TEST(BagRoundTrip, ChosenCamerasGoOutAsTheAdaptersNumberThem) {
  const std::string seq = smoke_sequence();
  const std::string dir = test::temp_dir("bag_cameras");
  const std::string vti = test::vti_binary();
  ASSERT_EQ(run(vti + " export-bag --sequence " + seq + " --cameras cam2,cam3 --compression lz4 --out " + dir +
                "/tir.bag --topics-out " + dir + "/topics.json --quiet > " + dir + "/export.txt 2>&1"),
            0)
      << slurp(dir + "/export.txt");
  const auto topics = config::read_json_file(dir + "/topics.json");
  EXPECT_EQ(topics.at("cam2"), "/cam0/image_raw");
  EXPECT_EQ(topics.at("cam3"), "/cam1/image_raw");
  EXPECT_EQ(topics.at("cam0"), "");
  ASSERT_EQ(run(vti + " import-bag --bag " + dir + "/tir.bag --topics " + dir + "/topics.json --calib " + seq +
                "/calib/camchain-imucam.yaml --out " + dir + "/imported --quiet > " + dir + "/import.txt 2>&1"),
            0)
      << slurp(dir + "/import.txt");
  const io::Dataset a = io::Dataset::open(seq), b = io::Dataset::open(dir + "/imported");
  ASSERT_EQ(b.camera_labels(), (std::vector<std::string>{"cam2", "cam3"}));
  for (const auto& label : b.camera_labels()) {
    ASSERT_EQ(a.frames(label).size(), b.frames(label).size());
    for (size_t i = 0; i < a.frames(label).size(); ++i)
      ASSERT_EQ(slurp(a.frames(label)[i].path), slurp(b.frames(label)[i].path)) << label << " " << i;
  }
  // The rewritten camchain (two of four cameras) keeps what the source states.
  EXPECT_EQ(b.calibration().camera("cam2").modality, Modality::kThermal);
  EXPECT_EQ(b.calibration().camera("cam2").rate_hz, a.calibration().camera("cam2").rate_hz);
}

// The smoke PNGs as PNM files, the one image format the script can read without libraries.
void write_pnm_copies(const io::Dataset& ds, const std::string& dir) {
  for (const auto& label : ds.camera_labels()) {
    fs::create_directories(dir + "/" + label);
    for (size_t i = 0; i < ds.frames(label).size(); ++i) {
      const cv::Mat image = ds.read_frame(label, i);
      const std::string ext = image.channels() == 3 ? ".ppm" : ".pgm";
      ASSERT_TRUE(cv::imwrite(dir + "/" + label + "/" + std::to_string(ds.frames(label)[i].t_ns) + ext, image));
    }
  }
}

TEST(BagFromPythonRosbag, ImportsAndRunsLikeTheSource) {
  const std::string python = VTI_ROS_PYTHON;
  if (python.empty() || run(python + " -c 'import rosbag, sensor_msgs.msg, nav_msgs.msg' 2>/dev/null") != 0)
    GTEST_SKIP() << "no system python3 with rosbag (python3-rosbag, scripts/setup)";
  const std::string seq = smoke_sequence();
  const std::string dir = test::temp_dir("bag_python");
  const std::string vti = test::vti_binary();
  write_pnm_copies(io::Dataset::open(seq), dir + "/pnm");
  ASSERT_EQ(run(python + " " + VTI_WRITE_BAG_PY + " --sequence " + seq + " --pnm " + dir + "/pnm --out " + dir +
                "/py.bag > " + dir + "/py.txt 2>&1"),
            0)
      << slurp(dir + "/py.txt");
  std::ofstream(dir + "/topics.json") << R"({"cam0": "/rig/left/image_rect", "cam1": "/rig/right/image_rect/compressed",
 "cam2": "/thermal/left/image_raw", "cam3": "/thermal/right/image_raw", "imu0": "/imu/data", "groundtruth": "/gt/odom"})";
  ASSERT_EQ(run(vti + " import-bag --bag " + dir + "/py.bag --topics " + dir + "/topics.json --calib " + seq +
                "/calib/camchain-imucam.yaml --out " + dir + "/imported > " + dir + "/import.txt 2>&1"),
            0)
      << slurp(dir + "/import.txt");
  const std::string summary = slurp(dir + "/import.txt");
  EXPECT_NE(summary.find("sensor_msgs/CompressedImage"), std::string::npos) << summary;
  EXPECT_NE(summary.find("nav_msgs/Odometry"), std::string::npos) << summary;
  expect_same_streams(seq, dir + "/imported");

  // The same input gives the same run: blocking mode is deterministic (ARCHITECTURE.md).
  for (const auto& [from, out] : {std::pair{seq, dir + "/run_source"}, {dir + "/imported", dir + "/run_imported"}})
    ASSERT_EQ(run("timeout 300 " + vti + " run --sequence " + from + " --config stereo-rgb --out " + out +
                  " --quiet > " + out + ".txt 2>&1"),
              0)
        << slurp(out + ".txt");
  const std::string traj = slurp(dir + "/run_imported/trajectory.tum");
  EXPECT_GT(std::count(traj.begin(), traj.end(), '\n'), 30) << traj;
  EXPECT_EQ(traj, slurp(dir + "/run_source/trajectory.tum"));
}

}  // namespace
}  // namespace vti
