// OpenVINS (rpng/open_vins, config/euroc_mav @ 02cedc9 estimator_config.yaml, 14211e2
// kalibr_imucam_chain.yaml, 1d10d12 kalibr_imu_chain.yaml). ROS only: a wrapper plays the exported
// ASL folder into ov_msckf. Output: with save_total_state the node itself writes filepath_est,
// "timestamp(s) q_GtoI(x y z w, JPL) p_IinG v_IinG b_g b_a ..." (ov_msckf ROS1Visualizer); a
// JPL q_GtoI read as a Hamilton quaternion is R_GtoI^T = R_w_b, so the numbers are our body pose.
// The alternative `ov_eval` format is ov_eval's pose_to_file output "t(s) tx ty tz qx qy qz qw"
// of /ov_msckf/poseimu (IMU in global). See README.md.
#include "baselines_adapters/baseline.hpp"
#include "baselines_adapters/common/asl_export.hpp"
#include "baselines_adapters/common/native_rows.hpp"
#include "baselines_adapters/common/text_out.hpp"
#include "baselines_adapters/registry.hpp"
#include "core/common/error.hpp"
#include "core/io/dataset.hpp"
#include "core/io/ros_topics.hpp"

namespace vti::baselines {
namespace {

std::string ov_distortion(const CameraModel& m) { return m.distortion == Distortion::kEquidistant ? "equidistant" : "radtan"; }

class OpenVinsAdapter : public Adapter {
 public:
  std::string name() const override { return "openvins"; }
  std::string method() const override { return "OpenVINS"; }
  std::vector<Setup> setups() const override { return {Setup::kStereoRgb, Setup::kStereoTir}; }
  std::vector<std::string> output_formats() const override { return {"total_state", "ov_eval"}; }

  ExportResult export_inputs(const ExportContext& ctx) const override {
    ExportResult res;
    const auto window = tir_window_for(ctx, &res);
    const AslExport asl = export_asl(ctx, ctx.work_dir, window);
    const Calibration& calib = ctx.dataset->calibration();
    const auto labels = setup_cameras(ctx.setup);
    const std::string dir = ctx.work_dir + "/openvins";
    const double rate = calib.camera(labels[0]).rate_hz;

    std::string chain = "%YAML:1.0\n# Cameras " + labels[0] + "+" + labels[1] + " as native cam0+cam1.\n\n";
    for (size_t i = 0; i < labels.size(); ++i) {
      const CameraCalibration& c = calib.camera(labels[i]);
      const auto& m = c.model;
      const std::string cam = "cam" + std::to_string(i);
      chain += cam + ":\n  T_imu_cam: # R_CtoI, p_CinI (OpenVINS reads T_imu_cam)\n" + yaml_rows(c.T_b_c.matrix(), "    ");
      chain += "  cam_overlaps: [" + std::to_string(1 - i) + "]\n  camera_model: pinhole\n";
      chain += "  distortion_coeffs: " + flow_list({m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3]}) + "\n";
      chain += "  distortion_model: " + ov_distortion(m) + "\n";
      chain += "  intrinsics: " + flow_list({m.fx, m.fy, m.cx, m.cy}) + " # fu, fv, cu, cv\n";
      chain += "  resolution: [" + std::to_string(m.width) + ", " + std::to_string(m.height) + "]\n";
      chain += "  rostopic: " + io::camera_topic(cam) + "\n";
      chain += "  timeshift_cam_imu: " + num(static_cast<double>(c.time_offset_ns) * 1e-9) + "\n";
    }
    write_text_file(dir + "/kalibr_imucam_chain.yaml", chain);

    const auto& imu = calib.imu;
    const std::string I3 = "    - [1.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0]\n    - [0.0, 0.0, 1.0]\n";
    std::string ic = "%YAML:1.0\n\nimu0:\n  T_i_b:\n" + yaml_rows(Eigen::Matrix4d::Identity(), "    ");
    ic += "  accelerometer_noise_density: " + num(imu.accel_noise_density) + "\n";
    ic += "  accelerometer_random_walk: " + num(imu.accel_random_walk) + "\n";
    ic += "  gyroscope_noise_density: " + num(imu.gyro_noise_density) + "\n";
    ic += "  gyroscope_random_walk: " + num(imu.gyro_random_walk) + "\n";
    ic += "  rostopic: " + std::string(io::kImuTopic) + "\n  time_offset: 0.0\n  update_rate: " + num(imu.rate_hz) + "\n";
    ic += "  model: \"kalibr\"\n  Tw:\n" + I3 + "  R_IMUtoGYRO:\n" + I3 + "  Ta:\n" + I3 + "  R_IMUtoACC:\n" + I3;
    ic += "  Tg:\n    - [0.0, 0.0, 0.0]\n    - [0.0, 0.0, 0.0]\n    - [0.0, 0.0, 0.0]\n";
    write_text_file(dir + "/kalibr_imu_chain.yaml", ic);

    const std::string estimate = ctx.work_dir + "/ov_estimate.txt";
    std::string e = "%YAML:1.0 # need to specify the file type at the top!\n\n";
    e += "verbosity: \"INFO\"\n\nuse_fej: true\nuse_imuavg: true\nuse_rk4int: true\n\n";
    e += "use_stereo: true\nmax_cameras: 2\n\n";
    e += "calib_cam_extrinsics: true\ncalib_cam_intrinsics: true\ncalib_cam_timeoffset: true\n\n";
    e += "max_clones: 11\nmax_slam: 50\nmax_slam_in_update: 25\nmax_msckf_in_update: 40\ndt_slam_delay: 1\n\n";
    e += "gravity_mag: " + num(imu.gravity_magnitude) + "\n\n";
    e += "feat_rep_msckf: \"GLOBAL_3D\"\nfeat_rep_slam: \"ANCHORED_MSCKF_INVERSE_DEPTH\"\n";
    e += "feat_rep_aruco: \"ANCHORED_MSCKF_INVERSE_DEPTH\"\n\n";
    e += "try_zupt: false\nzupt_chi2_multipler: 0\nzupt_max_velocity: 0.1\nzupt_noise_multiplier: 10\n";
    e += "zupt_max_disparity: 0.5\nzupt_only_at_beginning: false\n\n";
    e += "init_window_time: 2.0\ninit_imu_thresh: 1.5\ninit_max_disparity: 10.0\ninit_max_features: 75\n\n";
    e += "init_dyn_use: false\ninit_dyn_min_movement: 0\ninit_dyn_mle_opt_calib: false\ninit_dyn_mle_max_iter: 50\n";
    e += "init_dyn_mle_max_time: 0.05\ninit_dyn_mle_max_threads: 6\ninit_dyn_num_pose: 6\ninit_dyn_min_deg: 10.0\n";
    e += "init_dyn_inflation_ori: 10\ninit_dyn_inflation_vel: 100\ninit_dyn_inflation_bg: 10\n";
    e += "init_dyn_inflation_ba: 100\ninit_dyn_min_rec_cond: 1e-12\n";
    e += "init_dyn_bias_g: [0.0, 0.0, 0.0]\ninit_dyn_bias_a: [0.0, 0.0, 0.0]\n\n";
    e += "record_timing_information: false\nrecord_timing_filepath: \"" + ctx.work_dir + "/ov_timing.txt\"\n\n";
    e += "# The node writes its own trajectory: this is the file the adapter imports.\n";
    e += "save_total_state: true\nfilepath_est: \"" + estimate + "\"\n";
    e += "filepath_std: \"" + ctx.work_dir + "/ov_estimate_std.txt\"\nfilepath_gt: \"" + ctx.work_dir +
         "/ov_groundtruth.txt\"\n\n";
    e += "use_klt: true\nnum_pts: 200\nfast_threshold: 20\ngrid_x: 5\ngrid_y: 5\nmin_px_dist: 10\nknn_ratio: 0.70\n";
    // As the EuRoC config (21 Hz for a 20 Hz camera): slightly above the camera rate, every frame is tracked.
    e += "track_frequency: " + num(rate + 1.0) + "\n";
    e += "downsample_cameras: false\nnum_opencv_threads: 4\nhistogram_method: \"HISTOGRAM\"\n\n";
    e += "use_aruco: false\nnum_aruco: 1024\ndownsize_aruco: true\n\n";
    e += "up_msckf_sigma_px: 1\nup_msckf_chi2_multipler: 1\nup_slam_sigma_px: 1\nup_slam_chi2_multipler: 1\n";
    e += "up_aruco_sigma_px: 1\nup_aruco_chi2_multipler: 1\n\nuse_mask: false\n\n";
    e += "relative_config_imu: \"kalibr_imu_chain.yaml\"\nrelative_config_imucam: \"kalibr_imucam_chain.yaml\"\n";
    write_text_file(dir + "/estimator_config.yaml", e);

    res.vars["config"] = dir + "/estimator_config.yaml";
    res.vars["input"] = asl.mav0;
    res.frame_stamps = asl.stamps;
    return res;
  }

  Trajectory import_trajectory(const std::string& path, const std::string& format, const Calibration&,
                               Setup) const override {
    if (format == "total_state") {
      // t q_GtoI(JPL x y z w) p_IinG ...; JPL q_GtoI has the components of Hamilton q_ItoG.
      return parse_pose_table(path, " \t", {PoseColumns::Time::kSeconds, {0, 5, 6, 7, 1, 2, 3, 4},
                                             {"timestamp(s)", "p_IinG_x", "p_IinG_y", "p_IinG_z", "q_GtoI_x",
                                              "q_GtoI_y", "q_GtoI_z", "q_GtoI_w"}});
    }
    require(format == "ov_eval", "unsupported OpenVINS output format '" + format + "'", {path, 0, "format"});
    return parse_pose_table(path, " \t", kTumColumns);
  }
};

}  // namespace

std::unique_ptr<Adapter> make_openvins_adapter() { return std::make_unique<OpenVinsAdapter>(); }

}  // namespace vti::baselines
