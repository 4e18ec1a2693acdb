// ROVTIO (ntnu-arl/rovtio @ 1e0c51e cfg/rovtio/rovtio.info, 8801a0e launch/rovtio.launch and
// cfg/rovtio/charlie_visual.yaml; ROVIO conventions from its README). ROS only: a wrapper plays the
// exported ASL folder (cam0 = RGB, cam1 = TIR) into rovtio_node with the exported launch file and
// records /rovtio/odometry. Output (wrapper): TUM "t(s) x y z qx qy qz qw" of the odometry pose,
// which is WrWB and kindr's passive qBW -- numerically the Hamilton attitude of the IMU in the
// world -- so it is imported as T_w_b unchanged. See README.md.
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

// ROS camera_info yaml, as ROVIO's camera loader reads it.
std::string camera_info_yaml(const CameraModel& m, const std::string& name) {
  std::string y = "image_width: " + std::to_string(m.width) + "\nimage_height: " + std::to_string(m.height) + "\n";
  y += "camera_name: " + name + "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: " +
       flow_list({m.fx, 0.0, m.cx, 0.0, m.fy, m.cy, 0.0, 0.0, 1.0}) + "\n";
  const bool equi = m.distortion == Distortion::kEquidistant;
  y += std::string("distortion_model: ") + (equi ? "equidistant" : "plumb_bob") + "\n";
  std::vector<double> d = {m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3]};
  if (!equi) d.push_back(0.0);  // plumb_bob: k1 k2 p1 p2 k3
  y += "distortion_coefficients:\n  rows: 1\n  cols: " + std::to_string(d.size()) + "\n  data: " + flow_list(d) + "\n";
  return y;
}

std::string camera_block(int i, const CameraCalibration& c, const std::string& yaml) {
  // qCM: IMU-to-camera rotation (Hamilton) = R_c_b; MrMC: camera position in the IMU frame = t_b_c.
  Quat q_c_b = c.T_b_c.inverse().so3();
  if (q_c_b.w() < 0) q_c_b.coeffs() *= -1.0;  // one of the two equivalent signs, for readable files
  const Vec3 t = c.T_b_c.translation();
  std::string s = "Camera" + std::to_string(i) + "\n{\n";
  s += "  CalibrationFile " + yaml + ";\n";
  s += "  qCM_x " + num(q_c_b.x()) + ";\n  qCM_y " + num(q_c_b.y()) + ";\n  qCM_z " + num(q_c_b.z()) + ";\n  qCM_w " +
       num(q_c_b.w()) + ";\n";
  s += "  MrMC_x " + num(t.x()) + ";\n  MrMC_y " + num(t.y()) + ";\n  MrMC_z " + num(t.z()) + ";\n}\n";
  return s;
}

class RovtioAdapter : public Adapter {
 public:
  std::string name() const override { return "rovtio"; }
  std::string method() const override { return "ROVTIO"; }
  std::vector<Setup> setups() const override { return {Setup::kRgbTir}; }
  std::vector<std::string> output_formats() const override { return {"tum"}; }

  ExportResult export_inputs(const ExportContext& ctx) const override {
    ExportResult res;
    const auto window = tir_window_for(ctx, &res);
    const AslExport asl = export_asl(ctx, ctx.work_dir, window);
    const Calibration& calib = ctx.dataset->calibration();
    const auto labels = setup_cameras(ctx.setup);
    const std::string dir = ctx.work_dir + "/rovtio";
    std::vector<std::string> yamls;
    for (size_t i = 0; i < labels.size(); ++i) {
      yamls.push_back(dir + "/cam" + std::to_string(i) + ".yaml");
      write_text_file(yamls.back(), camera_info_yaml(calib.camera(labels[i]).model, "cam" + std::to_string(i)));
    }
    const auto& imu = calib.imu;
    auto sq = [](double v) { return num(v * v); };
    std::string f = "; Written by vti baseline (rovtio adapter) from the sequence's Kalibr calibration.\n";
    f += "; Camera0 = " + labels[0] + " (RGB), Camera1 = " + labels[1] + " (TIR, 8-bit fixed window).\n";
    f += "; Parameters not listed keep ROVTIO's built-in defaults.\n";
    f += "Common\n{\n  doVECalibration false;\n  depthType 1;\n  verbose false;\n  store_runtimes false;\n}\n";
    for (size_t i = 0; i < labels.size(); ++i) f += camera_block(static_cast<int>(i), calib.camera(labels[i]), yamls[i]);
    f += "Init\n{\n  State\n  {\n";
    for (const char* k : {"pos_0", "pos_1", "pos_2", "vel_0", "vel_1", "vel_2", "acb_0", "acb_1", "acb_2", "gyb_0",
                          "gyb_1", "gyb_2", "att_x", "att_y", "att_z"})
      f += std::string("    ") + k + " 0;\n";
    f += "    att_w 1;\n  }\n  Covariance\n  {\n";
    f += "    pos_0 0.0001;\n    pos_1 0.0001;\n    pos_2 0.0001;\n    vel_0 1.0;\n    vel_1 1.0;\n    vel_2 1.0;\n";
    f += "    acb_0 4e-4;\n    acb_1 4e-4;\n    acb_2 4e-4;\n    gyb_0 3e-4;\n    gyb_1 3e-4;\n    gyb_2 3e-4;\n";
    f += "    vep 0.0001;\n    att_0 0.1;\n    att_1 0.1;\n    att_2 0.1;\n    vea 0.01;\n  }\n}\n";
    f += "ImgUpdate\n{\n  updateVecNormTermination 1.0e-4;\n  maxNumIteration 20;\n  doPatchWarping true;\n";
    f += "  doFrameVisualisation false;\n  visualizePatches false;\n  useDirectMethod true;\n  startLevel 2;\n";
    f += "  endLevel 1;\n  nDetectionBuckets 100;\n  MahalanobisTh 9.21;\n";
    f += "  UpdateNoise0\n  {\n    pix 4;\n    int 450;\n  }\n  UpdateNoise1\n  {\n    pix 5;\n    int 1000;\n  }\n";
    f += "  initCovFeature_0 0.5;\n  initCovFeature_1 1.0e-5;\n  initCovFeature_2 1.0e-5;\n  initDepth 0.5;\n";
    f += "  startDetectionTh 0.8;\n  scoreDetectionExponent 0.25;\n  penaltyDistance 75;\n  zeroDistancePenalty 100;\n";
    f += "  minAbsoluteSTScore0 5.0;\n  minAbsoluteSTScore1 4.0;\n  fastDetectionThreshold0 5;\n";
    f += "  fastDetectionThreshold1 5;\n  patchRejectionTh0 50.0;\n  patchRejectionTh1 60.0;\n";
    f += "  minSTScoreForModalitySelection0 40;\n  minSTScoreForModalitySelection1 220;\n";
    f += "  additionalScoreFromOtherModality0 50.0;\n  additionalScoreFromOtherModality1 70.0;\n";
    f += "  useCrossCameraMeasurements false;\n  doStereoInitialization false;\n}\n";
    // ROVIO's prediction noise is continuous-time variance: the squares of Kalibr's densities.
    f += "Prediction\n{\n  PredictionNoise\n  {\n";
    f += "    pos_0 1.0e-4;\n    pos_1 1.0e-4;\n    pos_2 1.0e-4;\n";
    for (int k = 0; k < 3; ++k) f += "    vel_" + std::to_string(k) + " " + sq(imu.accel_noise_density) + ";\n";
    for (int k = 0; k < 3; ++k) f += "    acb_" + std::to_string(k) + " " + sq(imu.accel_random_walk) + ";\n";
    for (int k = 0; k < 3; ++k) f += "    gyb_" + std::to_string(k) + " " + sq(imu.gyro_random_walk) + ";\n";
    f += "    vep 1.0e-8;\n";
    for (int k = 0; k < 3; ++k) f += "    att_" + std::to_string(k) + " " + sq(imu.gyro_noise_density) + ";\n";
    f += "    vea 1.0e-8;\n    dep 0.0001;\n    nor 0.00001;\n  }\n";
    f += "  GravityVector\n  {\n    g_x 0.0;\n    g_y 0.0;\n    g_z " + num(-imu.gravity_magnitude) + ";\n  }\n}\n";
    const std::string info = dir + "/rovtio.info";
    write_text_file(info, f);

    std::string launch = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<launch>\n";
    launch += "  <node pkg=\"rovtio\" type=\"rovtio_node\" name=\"rovtio\" output=\"screen\">\n";
    launch += "  <param name=\"filter_config\" value=\"" + info + "\"/>\n";
    launch += "  <param name=\"imu_topic\" value=\"" + std::string(io::kImuTopic) + "\"/>\n";
    for (size_t i = 0; i < labels.size(); ++i) {
      const std::string n = std::to_string(i);
      launch += "  <param name=\"camera_topic" + n + "\" value=\"" + io::camera_topic("cam" + n) + "\"/>\n";
      launch += "  <param name=\"camera" + n + "_config\" value=\"" + yamls[i] + "\"/>\n";
      launch += "  <param name=\"cam" + n + "_offset\" value=\"" +
                num(static_cast<double>(calib.camera(labels[i]).time_offset_ns) * 1e-9) +
                "\"/> <!-- t_imu = t_cam + shift -->\n";
    }
    launch += "  <param name=\"maxDelayBeforeDropping\" value=\"-0.2\"/>\n";
    launch += "  <param name=\"maxTimeCamInactive\" value=\"" + num(2.0 * 1.0 / calib.camera(labels[0]).rate_hz + 0.04) +
              "\"/>\n";
    launch += "  </node>\n</launch>\n";
    write_text_file(dir + "/rovtio.launch", launch);

    res.vars["config"] = info;
    res.vars["launch"] = dir + "/rovtio.launch";
    res.vars["input"] = asl.mav0;
    res.frame_stamps = asl.stamps;
    return res;
  }

  Trajectory import_trajectory(const std::string& path, const std::string& format, const Calibration&,
                               Setup) const override {
    require(format == "tum", "unsupported ROVTIO output format '" + format + "'", {path, 0, "format"});
    return parse_pose_table(path, " \t", kTumColumns);
  }
};

}  // namespace

std::unique_ptr<Adapter> make_rovtio_adapter() { return std::make_unique<RovtioAdapter>(); }

}  // namespace vti::baselines
