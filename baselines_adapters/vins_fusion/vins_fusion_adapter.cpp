// VINS-Fusion (HKUST-Aerial-Robotics/VINS-Fusion @ 939f012: config/euroc/euroc_stereo_imu_config.yaml,
// cam0_pinhole.yaml; vins_estimator/src/utility/visualization.cpp pubOdometry). ROS only: a wrapper
// plays the exported ASL folder into vins_node on the topics named in the config. Output: the node
// appends to <output_path>/vio.csv one row per optimised frame, "t*1e9 (fixed, 0 decimals), p xyz,
// q w x y z, v xyz," -- Ps/Rs[WINDOW_SIZE], the IMU (body) pose in VINS's world. See README.md.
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

// camodocal's camera yaml (VINS-Fusion reads intrinsics through camodocal::CameraFactory).
std::string camodocal_yaml(const CameraModel& m) {
  std::string y = "%YAML:1.0\n---\n";
  if (m.distortion == Distortion::kEquidistant) {
    y += "model_type: KANNALA_BRANDT\ncamera_name: camera\n";
    y += "image_width: " + std::to_string(m.width) + "\nimage_height: " + std::to_string(m.height) + "\n";
    y += "projection_parameters:\n   k2: " + num(m.coeffs[0]) + "\n   k3: " + num(m.coeffs[1]) + "\n   k4: " +
         num(m.coeffs[2]) + "\n   k5: " + num(m.coeffs[3]) + "\n";
    y += "   mu: " + num(m.fx) + "\n   mv: " + num(m.fy) + "\n   u0: " + num(m.cx) + "\n   v0: " + num(m.cy) + "\n";
    return y;
  }
  y += "model_type: PINHOLE\ncamera_name: camera\n";
  y += "image_width: " + std::to_string(m.width) + "\nimage_height: " + std::to_string(m.height) + "\n";
  y += "distortion_parameters:\n   k1: " + num(m.coeffs[0]) + "\n   k2: " + num(m.coeffs[1]) + "\n   p1: " +
       num(m.coeffs[2]) + "\n   p2: " + num(m.coeffs[3]) + "\n";
  y += "projection_parameters:\n   fx: " + num(m.fx) + "\n   fy: " + num(m.fy) + "\n   cx: " + num(m.cx) +
       "\n   cy: " + num(m.cy) + "\n";
  return y;
}

class VinsFusionAdapter : public Adapter {
 public:
  std::string name() const override { return "vins-fusion"; }
  std::string method() const override { return "VINS-Fusion"; }
  std::vector<Setup> setups() const override { return {Setup::kStereoRgb, Setup::kStereoTir}; }
  std::vector<std::string> output_formats() const override { return {"vio_csv"}; }

  ExportResult export_inputs(const ExportContext& ctx) const override {
    ExportResult res;
    const AslExport asl = export_setup_asl(ctx, &res);
    const Calibration& calib = ctx.dataset->calibration();
    const auto labels = setup_cameras(ctx.setup);
    const std::string dir = ctx.work_dir + "/vins_fusion";
    for (size_t i = 0; i < labels.size(); ++i)
      write_text_file(dir + "/cam" + std::to_string(i) + ".yaml", camodocal_yaml(calib.camera(labels[i]).model));
    const CameraCalibration& c0 = calib.camera(labels[0]);
    const auto& imu = calib.imu;
    std::string y = "%YAML:1.0\n\n# Written by vti baseline (vins-fusion adapter) from the sequence's Kalibr calibration.\n";
    y += "# cam0 = " + labels[0] + ", cam1 = " + labels[1] + ".\n";
    y += "imu: 1\nnum_of_cam: 2\n\n";
    y += "imu_topic: \"" + std::string(io::kImuTopic) + "\"\nimage0_topic: \"" + io::camera_topic("cam0") +
         "\"\nimage1_topic: \"" + io::camera_topic("cam1") + "\"\n";
    y += "output_path: \"" + ctx.work_dir + "/\"\n\n";
    y += "cam0_calib: \"cam0.yaml\"\ncam1_calib: \"cam1.yaml\"\n";
    y += "image_width: " + std::to_string(c0.model.width) + "\nimage_height: " + std::to_string(c0.model.height) + "\n\n";
    y += "estimate_extrinsic: 0\n\n";
    for (size_t i = 0; i < labels.size(); ++i)
      y += opencv_matrix("body_T_cam" + std::to_string(i), calib.camera(labels[i]).T_b_c.matrix()) + "\n";
    y += "multiple_thread: 1\n\n";
    y += "max_cnt: 150\nmin_dist: 30\n";
    y += "# camera rate: every frame is published\nfreq: " + num(c0.rate_hz) + "\n";
    y += "F_threshold: 1.0\nshow_track: 0\nflow_back: 1\n\n";
    y += "max_solver_time: 0.04\nmax_num_iterations: 8\nkeyframe_parallax: 10.0\n\n";
    y += "acc_n: " + num(imu.accel_noise_density) + "\ngyr_n: " + num(imu.gyro_noise_density) + "\n";
    y += "acc_w: " + num(imu.accel_random_walk) + "\ngyr_w: " + num(imu.gyro_random_walk) + "\n";
    y += "g_norm: " + num(imu.gravity_magnitude) + "\n\n";
    y += "# image clock + td = IMU clock (Kalibr timeshift_cam_imu)\nestimate_td: 0\ntd: " +
         num(static_cast<double>(c0.time_offset_ns) * 1e-9) + "\n\n";
    y += "load_previous_pose_graph: 0\npose_graph_save_path: \"" + ctx.work_dir + "/pose_graph/\"\nsave_image: 0\n";
    const std::string config = dir + "/vins_stereo_imu_config.yaml";
    write_text_file(config, y);
    res.vars["config"] = config;
    res.vars["input"] = asl.mav0;
    res.frame_stamps = asl.stamps;
    return res;
  }

  Trajectory import_trajectory(const std::string& path, const std::string& format, const Calibration&,
                               Setup) const override {
    require(format == "vio_csv", "unsupported VINS-Fusion output format '" + format + "'", {path, 0, "format"});
    // Rows are "t px py pz qw qx qy qz ...": w comes first.
    return parse_pose_table(path, ",", {PoseColumns::Time::kNanoseconds, {0, 1, 2, 3, 5, 6, 7, 4},
                                        {"timestamp [ns]", "px", "py", "pz", "qx", "qy", "qz", "qw"}});
  }
};

}  // namespace

std::unique_ptr<Adapter> make_vins_fusion_adapter() { return std::make_unique<VinsFusionAdapter>(); }

}  // namespace vti::baselines
