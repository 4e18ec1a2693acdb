// OKVIS2 (smartroboticslab/okvis2 @ 0f18f34, config/euroc.yaml, okvis_apps/src/okvis_app_synchronous.cpp).
// Input: an EuRoC mav0 folder read by okvis::DatasetReader. Output: <mav0>/okvis2-vio_trajectory.csv
// (live estimate, one row per frame) and okvis2-vio-final_trajectory.csv, both
// "timestamp [ns], p_WS_W xyz, q_WS xyzw (Hamilton), v, b_g, b_a" with S = the IMU. See README.md.
#include <filesystem>

#include "baselines_adapters/baseline.hpp"
#include "baselines_adapters/common/asl_export.hpp"
#include "baselines_adapters/common/native_rows.hpp"
#include "baselines_adapters/common/text_out.hpp"
#include "baselines_adapters/registry.hpp"
#include "core/common/error.hpp"
#include "core/io/dataset.hpp"

namespace vti::baselines {
namespace {

std::string okvis_distortion(const CameraModel& m) {
  return m.distortion == Distortion::kEquidistant ? "equidistant" : "radialtangential";
}

class Okvis2Adapter : public Adapter {
 public:
  std::string name() const override { return "okvis2"; }
  std::string method() const override { return "OKVIS2"; }
  std::vector<Setup> setups() const override { return {Setup::kStereoRgb, Setup::kStereoTir}; }
  std::vector<std::string> output_formats() const override { return {"okvis_csv"}; }

  ExportResult export_inputs(const ExportContext& ctx) const override {
    ExportResult res;
    const AslExport asl = export_setup_asl(ctx, &res);
    const Calibration& calib = ctx.dataset->calibration();
    const auto labels = setup_cameras(ctx.setup);
    std::string y = "%YAML:1.0\n# Written by vti baseline (okvis2 adapter) from the sequence's Kalibr calibration.\n";
    y += "# Cameras " + labels[0] + "+" + labels[1] + " as native cam0+cam1; T_SC = T_b_c (S = IMU).\ncameras:\n";
    for (const auto& label : labels) {
      const CameraCalibration& c = calib.camera(label);
      const auto& m = c.model;
      y += "     - {T_SC: " + flow_list(row_major(c.T_b_c.matrix())) + ",\n";
      y += "        image_dimension: [" + std::to_string(m.width) + ", " + std::to_string(m.height) + "],\n";
      y += "        distortion_coefficients: " + flow_list({m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3]}) + ",\n";
      y += "        distortion_type: " + okvis_distortion(m) + ",\n";
      y += "        focal_length: " + flow_list({m.fx, m.fy}) + ",\n";
      y += "        principal_point: " + flow_list({m.cx, m.cy}) + ",\n";
      y += "        camera_type: gray,\n        slam_use: okvis}\n";
    }
    const CameraCalibration& c0 = calib.camera(labels[0]);
    const auto& imu = calib.imu;
    y += "\ncamera_parameters:\n";
    y += "    timestamp_tolerance: 0.005\n    sync_cameras: [0, 1]\n";
    // OKVIS: t_correct = t_cam - image_delay; Kalibr: t_imu = t_cam + timeshift.
    y += "    image_delay: " + num(-static_cast<double>(c0.time_offset_ns) * 1e-9) + "\n";
    y += "    online_calibration:\n        do_extrinsics: false\n        do_extrinsics_final_ba: false\n";
    y += "        sigma_r: 0.01\n        sigma_alpha: 0.05\n";
    y += "\nimu_parameters:\n    use: true\n    a_max: 176.0\n    g_max: 7.8\n";
    y += "    sigma_g_c: " + num(imu.gyro_noise_density) + "\n";
    y += "    sigma_a_c: " + num(imu.accel_noise_density) + "\n";
    y += "    sigma_bg: 0.01\n    sigma_ba: 0.1\n";
    y += "    sigma_gw_c: " + num(imu.gyro_random_walk) + "\n";
    y += "    sigma_aw_c: " + num(imu.accel_random_walk) + "\n";
    y += "    g: " + num(imu.gravity_magnitude) + "\n";
    y += "    g0: [0.0, 0.0, 0.0]\n    a0: [0.0, 0.0, 0.0]\n";
    y += "    T_BS: " + flow_list(row_major(Eigen::Matrix4d::Identity())) + "\n";
    y += "\nfrontend_parameters:\n    detection_threshold: 38.0\n    absolute_threshold: 150.0\n";
    y += "    matching_threshold: 60.0\n    octaves: 0\n    max_num_keypoints: 700\n    keyframe_overlap: 0.60\n";
    y += "    use_cnn: false\n    parallelise_detection: true\n    num_matching_threads: 4\n";
    y += "\nestimator_parameters:\n    num_keyframes: 5\n    num_loop_closure_frames: 3\n    num_imu_frames: 3\n";
    // VIO, like the other baselines. No trailing comment: OpenCV keeps it in a plain scalar.
    y += "    do_loop_closures: false\n    do_final_ba: false\n";
    y += "    enforce_realtime: false\n    realtime_min_iterations: 3\n    realtime_max_iterations: 10\n";
    y += "    realtime_time_limit: 0.035\n    realtime_num_threads: 3\n    full_graph_iterations: 15\n";
    y += "    full_graph_num_threads: 3\n";
    y += "\noutput_parameters:\n    display_matches: false\n    display_overhead: false\n";
    const std::string config = ctx.work_dir + "/okvis2_config.yaml";
    write_text_file(config, y);
    res.vars["config"] = config;
    res.vars["input"] = asl.mav0;
    res.frame_stamps = asl.stamps;
    return res;
  }

  Trajectory import_trajectory(const std::string& path, const std::string& format, const Calibration&,
                               Setup) const override {
    require(format == "okvis_csv", "unsupported OKVIS2 output format '" + format + "'", {path, 0, "format"});
    // T_WS with T_BS = identity (our config): S is the body/IMU frame already.
    return parse_pose_table(path, ",", {PoseColumns::Time::kNanoseconds, {0, 1, 2, 3, 4, 5, 6, 7},
                                        {"timestamp", "p_WS_W_x", "p_WS_W_y", "p_WS_W_z", "q_WS_x", "q_WS_y",
                                         "q_WS_z", "q_WS_w"}});
  }
};

}  // namespace

std::unique_ptr<Adapter> make_okvis2_adapter() { return std::make_unique<Okvis2Adapter>(); }

}  // namespace vti::baselines
