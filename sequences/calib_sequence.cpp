#include "sequences/calib_sequence.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"
#include "core/common/progress.hpp"
#include "core/io/asl.hpp"
#include "core/io/csv.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "sequences/figures.hpp"
#include "sequences/motion_blur.hpp"
#include "sequences/noise.hpp"
#include "sequences/rgb_sensor.hpp"
#include "sequences/rig.hpp"
#include "sequences/tir_sensor.hpp"

namespace fs = std::filesystem;

namespace vti::sequences {

namespace {

constexpr int64_t kEpochNs = 1'000'000'000;
constexpr int64_t kViewNs = 200'000'000;  // one held pose every 5th trigger of the 25 Hz rig
constexpr double kDeg = M_PI / 180.0;

struct BoardView {
  SE3 T_c0_board;
  double distance_m = 0, tilt_deg = 0;
};

// Rotation whose z axis is `z` and whose x axis is as close as possible to the camera's x.
Mat3 facing(const Vec3& z) {
  const Vec3 zz = z.normalized();
  const Vec3 x = (Vec3::UnitX() - zz * zz.x()).normalized();
  Mat3 R;
  R.col(0) = x, R.col(1) = zz.cross(x), R.col(2) = zz;
  return R;
}

std::vector<BoardView> board_views(const CalibProfile& p, const Calibration& calib, const io::CircleGridTarget& t,
                                   uint64_t seed) {
  // The board is aimed at a point between the two TIR cameras (the narrowest view; the RGB
  // cameras see it anyway), moved sideways between their optical axes. Near the rig the board
  // fills one camera's view and leaves the others', so a near view is aimed at one camera.
  const SE3 T_c0_b = calib.cameras[0].T_b_c.inverse();
  std::vector<Vec3> centres;
  for (const auto& c : calib.cameras) centres.push_back((T_c0_b * c.T_b_c).translation());
  const Vec3 p2 = centres[2], p3 = centres[3];
  SeqRng rng(hash_combine(seed, 0xCA11B));
  const Vec3 board_centre(0.5 * t.width(), 0.5 * t.height(), 0.0);
  std::vector<BoardView> out;
  for (int k = 0; k < p.views; ++k) {
    BoardView v;
    v.distance_m = rng.uniform(p.min_distance_m, p.max_distance_m);
    const double ax = rng.uniform(-p.max_offset_deg, p.max_offset_deg) * kDeg;
    const double ay = rng.uniform(-0.75 * p.max_offset_deg, 0.75 * p.max_offset_deg) * kDeg;
    const Vec3 dir = Vec3(std::tan(ax), std::tan(ay), 1.0).normalized();
    const double along = rng.uniform();
    const int aimed_at = rng.integer(0, static_cast<int>(centres.size()) - 1);
    const Vec3 origin = v.distance_m < p.near_aim_m ? centres[aimed_at] : Vec3(p2 + along * (p3 - p2));
    const Vec3 P = origin + v.distance_m * dir;
    v.tilt_deg = rng.uniform(0.0, p.max_tilt_deg);
    const double tilt_axis = rng.uniform(0.0, 2.0 * M_PI);
    const double roll = rng.uniform(-p.max_roll_deg, p.max_roll_deg) * kDeg;
    const Mat3 R = facing(dir) *
                   Eigen::AngleAxisd(v.tilt_deg * kDeg, Vec3(std::cos(tilt_axis), std::sin(tilt_axis), 0)).toRotationMatrix() *
                   Eigen::AngleAxisd(roll, Vec3::UnitZ()).toRotationMatrix();
    v.T_c0_board = SE3(R, P - R * board_centre);
    out.push_back(v);
  }
  return out;
}

// The rig at the profile's resolution with the driving sequences' camera-IMU time offset
// (generate.cpp): the rig is the same.
Calibration calib_rig(const CalibProfile& profile, const TirSensorOptions& tir_opts) {
  Calibration calib = make_rig(profile.image_scale);
  const auto shift = static_cast<int64_t>(std::llround(TimeKernel::exponential(tir_opts.time_constant_s).centroid() * 1e9));
  for (auto& c : calib.cameras)
    if (c.modality == Modality::kThermal) c.time_offset_ns = shift;
  return calib;
}

// Empty sequence folder with the calibration, the target and the per-camera sensor.yaml.
void start_folder(const fs::path& root, const Calibration& calib, const io::CircleGridTarget& target) {
  std::error_code ec;
  fs::remove_all(root, ec);
  for (const char* d : {"calib", "mav0/cam0/data", "mav0/cam1/data", "mav0/cam2/data", "mav0/cam3/data", "mav0/board_gt"}) {
    fs::create_directories(root / d, ec);
    require(!ec, "cannot create directory: " + ec.message(), {(root / d).string()});
  }
  io::write_kalibr((root / "calib/camchain-imucam.yaml").string(), (root / "calib/imu.yaml").string(), calib);
  io::write_circle_grid_target((root / "calib/target.yaml").string(), target);
  for (const auto& c : calib.cameras) io::write_asl_camera_yaml((root / "mav0" / c.label / "sensor.yaml").string(), c);
}

std::string pose_row(int64_t t_ns, const SE3& T) {
  return std::to_string(t_ns) + fmt::format(",{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f}\n", T.translation().x(),
                                            T.translation().y(), T.translation().z(), T.so3().w(), T.so3().x(),
                                            T.so3().y(), T.so3().z());
}

nlohmann::json sequence_info(const CalibProfile& profile, uint64_t seed, int views, int nuc_view,
                             const io::CircleGridTarget& target, const BoardAppearance& look) {
  nlohmann::json info;
  info["name"] = kCalibSequenceName;
  info["kind"] = "calibration";
  info["profile"] = profile.name;
  info["seed"] = seed;
  info["generator_version"] = kCalibGeneratorVersion;
  info["duration_s"] = views * kViewNs * 1e-9;
  info["views"] = views;
  info["distance_m"] = {profile.min_distance_m, profile.max_distance_m};
  info["max_tilt_deg"] = profile.max_tilt_deg;
  info["nuc_events"] = nlohmann::json::array();
  if (nuc_view > 0 && nuc_view < views)
    info["nuc_events"].push_back({{"start_ns", kEpochNs + nuc_view * kViewNs}, {"end_ns", kEpochNs + nuc_view * kViewNs}});
  info["board"] = {{"cols", target.cols},          {"rows", target.rows},           {"spacing_m", target.spacing_m},
                   {"diameter_m", target.diameter_m}, {"asymmetric", target.asymmetric}, {"board_k", look.board_k},
                   {"circle_k", look.circle_k},      {"heat_spread_m", look.heat_spread_m}};
  info["rates_hz"] = {{"camera", 1e9 / kViewNs}};
  return info;
}

}  // namespace

CalibProfile calib_profile(const std::string& name) {
  CalibProfile p;
  p.name = name;
  if (name == "smoke") {
    p.image_scale = 0.5;
    p.views = 24;
    p.max_distance_m = 1.6;
  } else if (name == "quick") {
  } else if (name == "full") {
    p.views = 120;
  } else {
    throw Error("unknown profile '" + name + "' (smoke, quick, full)", {"", 0, "profile"});
  }
  return p;
}

GenerateResult generate_calib(const CalibProfile& profile, const std::string& out_root, uint64_t seed, Logger& log,
                              bool quiet, const io::CircleGridTarget& target, const BoardAppearance& look) {
  const double t_start_ms = now_ms();
  const TirSensorOptions tir_opts;
  const Calibration calib = calib_rig(profile, tir_opts);
  const std::vector<BoardView> views = board_views(profile, calib, target, seed);
  GenerateResult result;
  result.path = (fs::path(out_root) / kCalibSequenceName).string();
  const fs::path root(result.path);
  start_folder(root, calib, target);
  log.info("generate {} ({} profile, seed {}): {} board poses, {:.1f}-{:.1f} m, tilt <= {:.0f} deg", kCalibSequenceName,
           profile.name, seed, views.size(), profile.min_distance_m, profile.max_distance_m, profile.max_tilt_deg);

  std::vector<BoardRenderer> renderers;
  for (const auto& c : calib.cameras) renderers.emplace_back(c, profile.samples);
  const RgbSensorOptions rgb_opts;
  const RgbSensor rgb0(calib.cameras[0].model, rgb_opts), rgb1(calib.cameras[1].model, rgb_opts);
  TirSensor tir2(calib.cameras[2].model, tir_opts, profile.image_scale, hash_combine(seed, 2));
  TirSensor tir3(calib.cameras[3].model, tir_opts, profile.image_scale, hash_combine(seed, 3));
  const int nuc_view = static_cast<int>(std::lround(profile.nuc_at_view * views.size()));
  double last_nuc_s = 0;

  std::vector<ImageRecord> rec[4];
  auto gt = io::open_for_writing((root / "mav0/board_gt/data.csv").string());
  gt << "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z  (T_c0_board)\n";
  auto exposure_csv = io::open_for_writing((root / "mav0/cam0/exposure.csv").string());
  exposure_csv << "#timestamp [ns],exposure_us,gain\n";
  Exposure exposure;
  ProgressBar bar(std::string("generate ") + kCalibSequenceName, views.size(), quiet);
  for (int k = 0; k < static_cast<int>(views.size()); ++k) {
    const int64_t t_ns = kEpochNs + k * kViewNs;
    const double t_s = k * kViewNs * 1e-9;
    if (k == nuc_view && k > 0) {
      tir2.nuc(1), tir3.nuc(1);
      last_nuc_s = t_s;
    }
    const uint64_t key = hash3(seed, 0xCA11F, static_cast<uint64_t>(k));
    const std::string name = std::to_string(t_ns) + ".png";
    cv::Mat images[4];
    for (int c = 0; c < 4; ++c) {
      const CameraCalibration& cam = calib.cameras[c];
      const SE3 T_c_board = cam.T_b_c.inverse() * calib.cameras[0].T_b_c * views[k].T_c0_board;
      const cv::Mat radiance = renderers[c].render(target, look, T_c_board);
      if (c < 2) {
        if (k == 0 && c == 0)
          for (int i = 0; i < 40; ++i)  // the camera ran before the recording: converged exposure
            exposure = auto_exposure_step(exposure, rgb0.predicted_mean(radiance, exposure), rgb_opts);
        images[c] = (c == 0 ? rgb0 : rgb1).capture(radiance, exposure, hash_combine(key, c));
      } else {
        images[c] = (c == 2 ? tir2 : tir3).capture(radiance, t_s - last_nuc_s, hash_combine(key, c));
      }
      io::write_png((root / "mav0" / cam.label / "data" / name).string(), images[c], io::kPngFast);
      rec[c].push_back({t_ns, name});
    }
    exposure_csv << t_ns << ',' << fmt::format("{:.3f},{:.4f}", exposure.exposure_s * 1e6, exposure.gain) << '\n';
    exposure = auto_exposure_step(exposure, mean_intensity(images[0]), rgb_opts);
    gt << pose_row(t_ns, views[k].T_c0_board);
    bar.update(k + 1);
  }
  bar.finish();
  for (int c = 0; c < 4; ++c)
    io::write_camera_csv((root / "mav0" / calib.cameras[c].label / "data.csv").string(), rec[c]);

  const nlohmann::json info =
      sequence_info(profile, seed, static_cast<int>(views.size()), nuc_view, target, look);
  {
    auto f = io::open_for_writing((root / "sequence.json").string());
    f << info.dump(2) << '\n';
  }
  result.frames = static_cast<int>(views.size());
  result.tir_frames = result.frames;
  result.duration_s = info["duration_s"];
  result.wall_s = (now_ms() - t_start_ms) / 1000.0;
  result.figures = nlohmann::json::object();
  log.info("generate {}: {} frame sets in {:.1f} s", kCalibSequenceName, result.frames, result.wall_s);
  return result;
}

}  // namespace vti::sequences
