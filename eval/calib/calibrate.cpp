#include "eval/calib/calibrate.hpp"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/io/calib_target.hpp"
#include "core/io/dataset.hpp"
#include "core/io/kalibr.hpp"
#include "eval/calib/adjust.hpp"
#include "eval/calib/collect.hpp"
#include "eval/calib/report.hpp"

namespace fs = std::filesystem;

namespace vti::calib {

namespace {

std::vector<Distortion> models_for(const io::Dataset& ds, const std::vector<std::string>& labels, CameraModelChoice choice) {
  std::vector<Distortion> out;
  for (const auto& l : labels) {
    if (choice == CameraModelChoice::kRadtan) out.push_back(Distortion::kRadtan);
    else if (choice == CameraModelChoice::kEquidistant) out.push_back(Distortion::kEquidistant);
    else out.push_back(ds.calibration().camera(l).modality == Modality::kThermal ? Distortion::kEquidistant : Distortion::kRadtan);
  }
  return out;
}

nlohmann::json camera_json(const CameraData& c) {
  nlohmann::json dropped = nlohmann::json::array(), views = nlohmann::json::array(), failed = nlohmann::json::array();
  for (const auto& v : c.views) {
    if (!v.used) dropped.push_back({{"t_ns", v.t_ns}, {"reason", v.dropped}});
    views.push_back({{"t_ns", v.t_ns}, {"used", v.used}, {"rms_px", v.rms_px}, {"tilt_deg", v.tilt_deg}});
  }
  for (const auto& [t_ns, why] : c.failures) failed.push_back({{"t_ns", t_ns}, {"reason", why}});
  const CameraModel& m = c.estimate;
  return {{"modality", c.modality == Modality::kThermal ? "tir" : "rgb"},
          {"model", "pinhole-" + std::string(c.model == Distortion::kRadtan ? "radtan" : "equi")},
          {"frames", c.frames},
          {"views_detected", c.views.size()},
          {"views_used", c.used_views()},
          {"detection_failures", c.rejected},
          {"dropped_views", dropped},
          {"views", views},
          {"failed_frames", failed},
          {"reprojection_rms_px", c.rms_px},
          {"intrinsics", {m.fx, m.fy, m.cx, m.cy}},
          {"distortion_coeffs", m.coeffs},
          {"baseline_to_reference_m", c.T_c_ref.translation().norm()}};
}

Calibration read_truth(const std::string& camchain) {
  const fs::path p(camchain);
  return io::read_kalibr(p.string(), (p.parent_path() / "imu.yaml").string());
}

void add_check(nlohmann::json& rep, CalibResult& result, const std::map<std::string, double>& rms,
               const Calibration& truth, const std::vector<std::string>& labels, const std::string& truth_path) {
  rep["check"]["items"] = check_calibration(result.calibration, rms, truth, labels, &result.check_passed);
  rep["check"]["passed"] = result.check_passed;
  rep["check"]["truth"] = truth_path;
}

// Per-camera intrinsics, the joint adjustment, the bias rounds and the outlier drops. Returns the
// number of views dropped.
int estimate(std::vector<CameraData>& cams, const io::CircleGridTarget& target, const CalibRequest& q, Logger& log) {
  for (auto& c : cams) calibrate_camera(c, target, q.options);
  BoardPoses boards = init_rig(cams);
  log.info("calibrate: joint adjustment {}", solve_joint(cams, boards, target, q.options));
  int dropped = drop_outlier_views(cams, q.options);
  for (int it = 0; it < q.options.bias_iterations; ++it) {
    correct_bias(cams, boards, target);
    log.info("calibrate: bias round {}: {}", it + 1, solve_joint(cams, boards, target, q.options));
  }
  // Outliers once more with the corrected centres, and a final solve without them.
  const int late = drop_outlier_views(cams, q.options);
  if (late > 0) log.info("calibrate: after dropping {} views: {}", late, solve_joint(cams, boards, target, q.options));
  check_views(cams, q.options, q.sequence_dir);  // still enough views after the drops?
  return dropped + late;
}

// The first RGB-TIR pair gets the figure (cam0-cam2 on the standard rig).
void add_figure(nlohmann::json& rep, const io::Dataset& ds, const std::vector<CameraData>& cams, const std::string& out_dir) {
  for (const auto& r : cams)
    for (const auto& t : cams) {
      if (r.modality != Modality::kRgb || t.modality != Modality::kThermal) continue;
      const std::string png = (fs::path(out_dir) / ("epipolar_" + r.label + "_" + t.label + ".png")).string();
      const int64_t stamp = write_epipolar_figure(png, ds, cams, estimated_geometry(cams), r.label, t.label);
      if (stamp < 0) continue;
      rep["figure"] = {{"path", png}, {"t_ns", stamp}};
      return;
    }
}

void write_report(const std::string& out_dir, const nlohmann::json& rep) {
  const std::string path = (fs::path(out_dir) / "report.json").string();
  std::ofstream f(path);
  require(f.good(), "cannot write file", {path});
  f << rep.dump(2) << '\n';
}

}  // namespace

CameraModelChoice parse_model(const std::string& name) {
  if (name == "pinhole-radtan") return CameraModelChoice::kRadtan;
  if (name == "pinhole-equi") return CameraModelChoice::kEquidistant;
  throw Error("unknown camera model '" + name + "' (pinhole-radtan, pinhole-equi)", {"", 0, "--model"});
}

CalibResult calibrate(const CalibRequest& q, Logger& log) {
  io::DatasetOptions dopt;
  dopt.require_imu = false;
  const io::Dataset ds = io::Dataset::open(q.sequence_dir, dopt);
  const std::string target_path = (fs::path(q.sequence_dir) / "calib/target.yaml").string();
  require(fs::exists(target_path), "missing calibration target file (calib/target.yaml)", {target_path});
  const io::CircleGridTarget target = io::read_circle_grid_target(target_path);
  std::vector<std::string> labels = q.cameras.empty() ? ds.camera_labels() : q.cameras;
  for (const auto& l : labels)
    require(ds.calibration().has_camera(l) && !ds.frames(l).empty(), "no camera '" + l + "' with images in the sequence",
            {q.sequence_dir, 0, "--cameras"});

  std::vector<CameraData> cams =
      detect_views(ds, labels, models_for(ds, labels, q.model), target, q.options, log, q.quiet);
  check_views(cams, q.options, q.sequence_dir);
  const int dropped = estimate(cams, target, q, log);

  CalibResult result;
  result.calibration = output_calibration(ds.calibration(), cams);
  fs::create_directories(q.out_dir);
  const std::string camchain = (fs::path(q.out_dir) / "camchain.yaml").string();
  io::write_kalibr(camchain, (fs::path(q.out_dir) / "imu.yaml").string(), result.calibration);

  nlohmann::json& rep = result.report;
  rep["sequence"] = q.sequence_dir;
  rep["reference_camera"] = labels.front();
  rep["target"] = {{"cols", target.cols}, {"rows", target.rows}, {"spacing_m", target.spacing_m},
                   {"diameter_m", target.diameter_m}, {"asymmetric", target.asymmetric}};
  rep["note"] = "camera-IMU extrinsics: the reference camera keeps the input T_cam_imu; the others are derived from it "
                "and the estimated camera-camera poses (the board does not observe the IMU)";
  for (const auto& c : cams) rep["cameras"][c.label] = camera_json(c);
  rep["views_dropped"] = dropped;
  rep["epipolar"] = epipolar_errors(cams, estimated_geometry(cams));
  add_figure(rep, ds, cams, q.out_dir);
  if (!q.check_calib.empty()) {
    const Calibration truth = read_truth(q.check_calib);
    std::map<std::string, double> rms;
    for (const auto& c : cams) rms[c.label] = c.rms_px;
    add_check(rep, result, rms, truth, labels, q.check_calib);
    rep["epipolar_under_truth"] = epipolar_errors(cams, calibration_geometry(truth, labels));
  }
  write_report(q.out_dir, rep);
  return result;
}

CalibResult check_existing(const std::string& out_dir, const std::string& truth_camchain) {
  const fs::path dir(out_dir);
  const std::string report_path = (dir / "report.json").string();
  require(fs::exists(report_path), "no report.json: run vti calibrate with --sequence first", {report_path});
  CalibResult result;
  result.report = config::read_json_file(report_path);
  result.calibration = io::read_kalibr((dir / "camchain.yaml").string(), (dir / "imu.yaml").string());
  require(result.report.contains("cameras") && result.report.contains("reference_camera"),
          "not a vti calibrate report (no cameras / reference_camera)", {report_path});
  std::vector<std::string> labels{result.report["reference_camera"].get<std::string>()};
  std::map<std::string, double> rms;
  for (const auto& [label, c] : result.report["cameras"].items()) {
    if (label != labels.front()) labels.push_back(label);
    rms[label] = c["reprojection_rms_px"].get<double>();
  }
  add_check(result.report, result, rms, read_truth(truth_camchain), labels, truth_camchain);
  write_report(out_dir, result.report);
  return result;
}

}  // namespace vti::calib
