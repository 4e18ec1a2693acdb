// Exports: every (system, set-up) writes a configuration that parses in the reader the system
// itself uses (OpenCV FileStorage for the %YAML:1.0 files, yaml-cpp for DM-VIO's and ROS's
// yamls, a small INFO reader for ROVTIO) and that carries the sequence's calibration values.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <sstream>

#include "baselines_adapters/common/asl_export.hpp"
#include "baselines_adapters/common/tir_rescale.hpp"
#include "baselines_adapters/registry.hpp"
#include "baselines_adapters/run_baseline.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "tests/baselines/synthetic_sequence.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::baselines {
namespace bl = ::vti::baselines;  // gtest fixtures have a member named Setup()
namespace {

// ctest runs every case in its own process, possibly in parallel: folders must not be shared.

class BaselineExport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    seq_ = new test::SyntheticSequence(test::write_synthetic_sequence(test::process_temp_dir("baselines_export_seq") + "/SYNTH", 12));
    ds_ = new io::Dataset(io::Dataset::open(seq_->root));
  }
  static void TearDownTestSuite() {
    delete ds_;
    delete seq_;
  }
  ExportResult run_export(const std::string& system, bl::Setup setup, std::string* work) {
    *work = test::process_temp_dir("baselines_export_" + system + "_" + setup_name(setup));
    ExportContext ctx;
    ctx.dataset = ds_;
    ctx.setup = setup;
    ctx.work_dir = *work;
    return find_adapter(system).export_inputs(ctx);
  }
  // The calibration as the adapters see it: read back from the sequence's Kalibr files.
  const CameraCalibration& cam(bl::Setup s, int i) const { return ds_->calibration().camera(setup_cameras(s)[i]); }
  const ImuCalibration& imu_calib() const { return ds_->calibration().imu; }
  static test::SyntheticSequence* seq_;
  static io::Dataset* ds_;
};
test::SyntheticSequence* BaselineExport::seq_ = nullptr;
io::Dataset* BaselineExport::ds_ = nullptr;

std::vector<double> cv_seq(const cv::FileNode& n) {
  std::vector<double> v;
  for (const auto& x : n) {
    if (x.isSeq())
      for (const auto& y : x) v.push_back(static_cast<double>(y));
    else
      v.push_back(static_cast<double>(x));
  }
  return v;
}

void expect_matrix(const std::vector<double>& got, const Eigen::Matrix4d& want, const std::string& what) {
  ASSERT_EQ(got.size(), 16u) << what;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(got[r * 4 + c], want(r, c)) << what << " (" << r << "," << c << ")";
}

void expect_cvmat(const cv::Mat& m, const Eigen::Matrix4d& want, const std::string& what) {
  ASSERT_EQ(m.rows, 4) << what;
  ASSERT_EQ(m.cols, 4) << what;
  cv::Mat d;
  m.convertTo(d, CV_64F);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(d.at<double>(r, c), want(r, c), 1e-15) << what;
}

TEST_F(BaselineExport, EveryJobExportsAndNamesItsConfig) {
  const auto jobs = list_jobs();
  EXPECT_EQ(jobs.size(), 10u);  // 4 stereo systems x 2 + DM-VIO + ROVTIO
  for (const auto& j : jobs) {
    std::string work;
    const ExportResult r = run_export(j.name, j.setup, &work);
    ASSERT_TRUE(r.vars.count("config")) << j.name;
    EXPECT_TRUE(fs::exists(r.vars.at("config"))) << j.name;
    EXPECT_TRUE(fs::exists(r.vars.at("input"))) << j.name;
    const size_t expected = (j.setup == bl::Setup::kStereoRgb || j.setup == bl::Setup::kMonoRgb) ? seq_->stamps.size()
                                                                                          : seq_->tir_stamps.size();
    EXPECT_EQ(r.frame_stamps.size(), expected) << j.name << " " << setup_name(j.setup);
  }
}

TEST_F(BaselineExport, Okvis2YamlCarriesCalibration) {
  for (const bl::Setup s : {bl::Setup::kStereoRgb, bl::Setup::kStereoTir}) {
    std::string work;
    const auto r = run_export("okvis2", s, &work);
    cv::FileStorage fs(r.vars.at("config"), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    const cv::FileNode cams = fs["cameras"];
    ASSERT_EQ(cams.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      const auto& c = cam(s, i);
      expect_matrix(cv_seq(cams[i]["T_SC"]), c.T_b_c.matrix(), "T_SC");
      const auto f = cv_seq(cams[i]["focal_length"]);
      const auto p = cv_seq(cams[i]["principal_point"]);
      const auto d = cv_seq(cams[i]["distortion_coefficients"]);
      EXPECT_DOUBLE_EQ(f[0], c.model.fx);
      EXPECT_DOUBLE_EQ(f[1], c.model.fy);
      EXPECT_DOUBLE_EQ(p[0], c.model.cx);
      EXPECT_DOUBLE_EQ(p[1], c.model.cy);
      EXPECT_DOUBLE_EQ(d[3], c.model.coeffs[3]);
      EXPECT_EQ(static_cast<std::string>(cams[i]["distortion_type"]),
                s == bl::Setup::kStereoTir ? "equidistant" : "radialtangential");
      EXPECT_EQ(static_cast<int>(cv_seq(cams[i]["image_dimension"])[0]), 64);
    }
    const cv::FileNode imu = fs["imu_parameters"];
    EXPECT_DOUBLE_EQ(static_cast<double>(imu["sigma_g_c"]), imu_calib().gyro_noise_density);
    EXPECT_DOUBLE_EQ(static_cast<double>(imu["sigma_a_c"]), imu_calib().accel_noise_density);
    EXPECT_DOUBLE_EQ(static_cast<double>(imu["sigma_gw_c"]), imu_calib().gyro_random_walk);
    EXPECT_DOUBLE_EQ(static_cast<double>(imu["sigma_aw_c"]), imu_calib().accel_random_walk);
    // OKVIS parses booleans from their text.
    EXPECT_EQ(static_cast<std::string>(fs["estimator_parameters"]["do_loop_closures"]), "false");
  }
}

TEST_F(BaselineExport, OrbSlam3SettingsV1CarryCalibration) {
  for (const bl::Setup s : {bl::Setup::kStereoRgb, bl::Setup::kStereoTir}) {
    std::string work;
    const auto r = run_export("orbslam3", s, &work);
    cv::FileStorage fs(r.vars.at("config"), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    EXPECT_EQ(static_cast<std::string>(fs["File.version"]), "1.0");
    EXPECT_EQ(static_cast<std::string>(fs["Camera.type"]), s == bl::Setup::kStereoTir ? "KannalaBrandt8" : "PinHole");
    const auto &c1 = cam(s, 0), &c2 = cam(s, 1);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera1.fx"]), c1.model.fx);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera1.cy"]), c1.model.cy);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera2.fy"]), c2.model.fy);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera2.k2"]), c2.model.coeffs[1]);
    if (s == bl::Setup::kStereoTir) EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera1.k4"]), c1.model.coeffs[3]);
    else EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera1.p2"]), c1.model.coeffs[3]);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera.fps"]), 25.0);
    EXPECT_EQ(static_cast<int>(fs["Camera.width"]), 64);
    cv::Mat T12, Tb1;
    fs["Stereo.T_c1_c2"] >> T12;
    fs["IMU.T_b_c1"] >> Tb1;
    expect_cvmat(T12, (c1.T_b_c.inverse() * c2.T_b_c).matrix(), "Stereo.T_c1_c2");
    expect_cvmat(Tb1, c1.T_b_c.matrix(), "IMU.T_b_c1");
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["IMU.NoiseGyro"]), imu_calib().gyro_noise_density);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["IMU.AccWalk"]), imu_calib().accel_random_walk);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["IMU.Frequency"]), 200.0);
    // The times file lists exactly the exported stereo pairs, and both images exist.
    std::ifstream times(r.vars.at("times"));
    int64_t t;
    size_t n = 0;
    while (times >> t) {
      EXPECT_TRUE(fs::exists(r.vars.at("input") + "/mav0/cam1/data/" + std::to_string(t) + ".png"));
      ++n;
    }
    EXPECT_EQ(n, r.frame_stamps.size());
  }
}

TEST_F(BaselineExport, VinsFusionConfigAndCameraFilesCarryCalibration) {
  for (const bl::Setup s : {bl::Setup::kStereoRgb, bl::Setup::kStereoTir}) {
    std::string work;
    const auto r = run_export("vins-fusion", s, &work);
    cv::FileStorage fs(r.vars.at("config"), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    EXPECT_EQ(static_cast<int>(fs["num_of_cam"]), 2);
    EXPECT_EQ(static_cast<int>(fs["imu"]), 1);
    for (int i = 0; i < 2; ++i) {
      cv::Mat T;
      fs["body_T_cam" + std::to_string(i)] >> T;
      expect_cvmat(T, cam(s, i).T_b_c.matrix(), "body_T_cam");
      const std::string calib_file = fs::path(r.vars.at("config")).parent_path().string() + "/" +
                                     static_cast<std::string>(fs["cam" + std::to_string(i) + "_calib"]);
      cv::FileStorage cf(calib_file, cv::FileStorage::READ);
      ASSERT_TRUE(cf.isOpened()) << calib_file;
      const auto& m = cam(s, i).model;
      if (s == bl::Setup::kStereoTir) {
        EXPECT_EQ(static_cast<std::string>(cf["model_type"]), "KANNALA_BRANDT");
        EXPECT_DOUBLE_EQ(static_cast<double>(cf["projection_parameters"]["mu"]), m.fx);
        EXPECT_DOUBLE_EQ(static_cast<double>(cf["projection_parameters"]["k5"]), m.coeffs[3]);
      } else {
        EXPECT_EQ(static_cast<std::string>(cf["model_type"]), "PINHOLE");
        EXPECT_DOUBLE_EQ(static_cast<double>(cf["projection_parameters"]["cx"]), m.cx);
        EXPECT_DOUBLE_EQ(static_cast<double>(cf["distortion_parameters"]["k1"]), m.coeffs[0]);
      }
    }
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["acc_n"]), imu_calib().accel_noise_density);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["gyr_w"]), imu_calib().gyro_random_walk);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["freq"]), 25.0);
    EXPECT_EQ(static_cast<std::string>(fs["output_path"]), work + "/");
  }
}

TEST_F(BaselineExport, OpenVinsChainsCarryCalibration) {
  std::string work;
  const auto r = run_export("openvins", bl::Setup::kStereoTir, &work);
  const std::string dir = fs::path(r.vars.at("config")).parent_path().string();
  cv::FileStorage est(r.vars.at("config"), cv::FileStorage::READ);
  ASSERT_TRUE(est.isOpened());
  EXPECT_EQ(static_cast<int>(est["max_cameras"]), 2);
  EXPECT_EQ(static_cast<std::string>(est["filepath_est"]), work + "/ov_estimate.txt");
  EXPECT_DOUBLE_EQ(static_cast<double>(est["track_frequency"]), 26.0);
  cv::FileStorage chain(dir + "/" + static_cast<std::string>(est["relative_config_imucam"]), cv::FileStorage::READ);
  ASSERT_TRUE(chain.isOpened());
  for (int i = 0; i < 2; ++i) {
    const cv::FileNode c = chain["cam" + std::to_string(i)];
    const auto& want = cam(bl::Setup::kStereoTir, i);
    expect_matrix(cv_seq(c["T_imu_cam"]), want.T_b_c.matrix(), "T_imu_cam");
    const auto k = cv_seq(c["intrinsics"]);
    EXPECT_DOUBLE_EQ(k[0], want.model.fx);
    EXPECT_DOUBLE_EQ(k[3], want.model.cy);
    EXPECT_EQ(static_cast<std::string>(c["distortion_model"]), "equidistant");
    EXPECT_EQ(static_cast<std::string>(c["rostopic"]), "/cam" + std::to_string(i) + "/image_raw");
  }
  cv::FileStorage imu(dir + "/" + static_cast<std::string>(est["relative_config_imu"]), cv::FileStorage::READ);
  ASSERT_TRUE(imu.isOpened());
  EXPECT_DOUBLE_EQ(static_cast<double>(imu["imu0"]["gyroscope_noise_density"]), imu_calib().gyro_noise_density);
  EXPECT_DOUBLE_EQ(static_cast<double>(imu["imu0"]["accelerometer_random_walk"]), imu_calib().accel_random_walk);
  EXPECT_DOUBLE_EQ(static_cast<double>(imu["imu0"]["update_rate"]), 200.0);
}

TEST_F(BaselineExport, DmvioFilesFollowDatasetReaderRules) {
  std::string work;
  const auto r = run_export("dmvio", bl::Setup::kMonoRgb, &work);
  // camera.txt: RadTan model line with cam0's values, sizes.
  std::ifstream cam_txt(r.vars.at("calib"));
  std::string model;
  double v[8];
  cam_txt >> model;
  for (double& x : v) cam_txt >> x;
  EXPECT_EQ(model, "RadTan");
  const auto& c = cam(bl::Setup::kMonoRgb, 0);
  EXPECT_DOUBLE_EQ(v[0], c.model.fx);
  EXPECT_DOUBLE_EQ(v[3], c.model.cy);
  EXPECT_DOUBLE_EQ(v[7], c.model.coeffs[3]);
  const YAML::Node chain = YAML::LoadFile(r.vars.at("imu_calib"));
  Eigen::Matrix4d T;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) T(i, j) = chain["cam0"]["T_cam_imu"][i][j].as<double>();
  EXPECT_TRUE(T.isApprox(c.T_b_c.inverse().matrix(), 1e-15));
  const YAML::Node settings = YAML::LoadFile(r.vars.at("settings"));
  EXPECT_DOUBLE_EQ(settings["accelerometer_noise_density"].as<double>(), imu_calib().accel_noise_density);
  EXPECT_DOUBLE_EQ(settings["gyroscope_random_walk"].as<double>(), imu_calib().gyro_random_walk);
  // times.txt next to the images folder, one line per image; imu.txt has a sample at each stamp.
  std::ifstream times(fs::path(r.vars.at("images")).parent_path() / "times.txt");
  std::vector<int64_t> ids;
  int64_t id;
  double sec;
  while (times >> id >> sec) {
    ids.push_back(id);
    EXPECT_NEAR(sec, 1e-9 * static_cast<double>(id), 1e-6);
  }
  size_t images = 0;
  for (const auto& e : fs::directory_iterator(r.vars.at("images"))) images += e.path().extension() == ".png";
  EXPECT_EQ(images, ids.size());
  std::ifstream imu(r.vars.at("imu"));
  std::string line;
  std::set<int64_t> imu_stamps;
  while (std::getline(imu, line))
    if (!line.empty() && line[0] != '#') imu_stamps.insert(std::stoll(line.substr(0, line.find(' '))));
  for (const int64_t t : ids) EXPECT_TRUE(imu_stamps.count(t)) << t;
}

// Minimal boost INFO reader: "key value;" pairs and nested "Name { ... }" blocks -> "A.B.key".
std::map<std::string, std::string> read_info(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, std::string> out;
  std::vector<std::string> stack;
  std::string line, pending;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find(';') == std::string::npos ? line.size() : line.find(';'));
    std::istringstream ss(line);
    std::string key, value;
    if (!(ss >> key) || key[0] == '<') continue;
    if (key == "{") {
      stack.push_back(pending);
      continue;
    }
    if (key == "}") {
      stack.pop_back();
      continue;
    }
    std::string prefix;
    for (const auto& s : stack) prefix += s + ".";
    if (ss >> value) out[prefix + key] = value;
    else pending = key;
  }
  return out;
}

TEST_F(BaselineExport, RovtioInfoAndCameraYamlsCarryCalibration) {
  std::string work;
  const auto r = run_export("rovtio", bl::Setup::kRgbTir, &work);
  const auto info = read_info(r.vars.at("config"));
  for (int i = 0; i < 2; ++i) {
    const auto& c = cam(bl::Setup::kRgbTir, i);
    const std::string p = "Camera" + std::to_string(i) + ".";
    // qCM is R_c_b (IMU to camera, Hamilton); q and -q are the same rotation.
    const Quat q(std::stod(info.at(p + "qCM_w")), std::stod(info.at(p + "qCM_x")), std::stod(info.at(p + "qCM_y")),
                 std::stod(info.at(p + "qCM_z")));
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_TRUE(q.toRotationMatrix().isApprox(c.T_b_c.rotation().transpose(), 1e-12));
    EXPECT_GE(q.w(), 0.0);
    EXPECT_DOUBLE_EQ(std::stod(info.at(p + "MrMC_y")), c.T_b_c.translation().y());
    const YAML::Node y = YAML::LoadFile(info.at(p + "CalibrationFile"));
    EXPECT_DOUBLE_EQ(y["camera_matrix"]["data"][0].as<double>(), c.model.fx);
    EXPECT_DOUBLE_EQ(y["camera_matrix"]["data"][5].as<double>(), c.model.cy);
    EXPECT_EQ(y["distortion_model"].as<std::string>(), i == 0 ? "plumb_bob" : "equidistant");
  }
  const auto& imu = imu_calib();
  EXPECT_DOUBLE_EQ(std::stod(info.at("Prediction.PredictionNoise.vel_0")),
                   imu.accel_noise_density * imu.accel_noise_density);
  EXPECT_DOUBLE_EQ(std::stod(info.at("Prediction.PredictionNoise.att_2")),
                   imu.gyro_noise_density * imu.gyro_noise_density);
  EXPECT_DOUBLE_EQ(std::stod(info.at("Prediction.PredictionNoise.gyb_1")), imu.gyro_random_walk * imu.gyro_random_walk);
}

TEST_F(BaselineExport, RgbImagesAreLinkedAndTirIsOneFixedWindow) {
  std::string work;
  run_export("vins-fusion", bl::Setup::kStereoRgb, &work);
  const std::string rgb = work + "/mav0/cam0/data/" + std::to_string(seq_->stamps[3]) + ".png";
  EXPECT_TRUE(fs::is_symlink(rgb));
  EXPECT_EQ(fs::canonical(rgb), fs::canonical(seq_->root + "/mav0/cam0/data/" + std::to_string(seq_->stamps[3]) + ".png"));

  run_export("vins-fusion", bl::Setup::kStereoTir, &work);
  TirRescaleOptions opt;
  const TirWindow w = compute_tir_window(*ds_, {"cam2", "cam3"}, opt);
  EXPECT_LT(w.lo, w.hi);
  EXPECT_GE(w.lo, 7000.0);
  EXPECT_LE(w.hi, 7000.0 + 10 * 63 + 5 * 47 + 18);
  for (int i = 0; i < 2; ++i) {
    const std::string label = i == 0 ? "cam2" : "cam3";
    const int64_t t = seq_->tir_stamps[5];
    const cv::Mat raw = io::read_image(seq_->root + "/mav0/" + label + "/data/" + std::to_string(t) + ".png");
    const std::string out_path = work + "/mav0/cam" + std::to_string(i) + "/data/" + std::to_string(t) + ".png";
    EXPECT_FALSE(fs::is_symlink(out_path));
    const cv::Mat out = io::read_image(out_path);
    ASSERT_EQ(out.type(), CV_8UC1);
    for (const auto& px : {cv::Point(0, 0), cv::Point(40, 20), cv::Point(63, 47)}) {
      const double v = raw.at<uint16_t>(px);
      const double want = std::clamp(std::round(255.0 * (v - w.lo) / (w.hi - w.lo)), 0.0, 255.0);
      EXPECT_EQ(out.at<uint8_t>(px), static_cast<uint8_t>(want)) << label;
    }
  }
  // The NUC-lost TIR frames are not part of the stereo export.
  std::ifstream csv(work + "/mav0/cam1/data.csv");
  std::string line;
  size_t rows = 0;
  while (std::getline(csv, line)) rows += (!line.empty() && line[0] != '#');
  EXPECT_EQ(rows, seq_->tir_stamps.size());
}

}  // namespace
}  // namespace vti::baselines
