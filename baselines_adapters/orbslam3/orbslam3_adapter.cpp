// ORB-SLAM3 (UZ-SLAMLab/ORB_SLAM3 v1.0, settings "File.version 1.0" as read by src/Settings.cc;
// Examples/Stereo-Inertial/stereo_inertial_euroc.cc). Input: <work>/mav0/cam0|cam1/data/<ns>.png,
// mav0/imu0/data.csv and a times file of ns stamps. Output: SaveTrajectoryEuRoC ->
// "<name>_frames.txt", one row per tracked frame, "1e9*t (fixed, ns) tx ty tz qx qy qz qw"; in the
// inertial modes the pose is Twb (IMU/body in world), otherwise Twc (src/System.cc). The `tum`
// format is SaveTrajectoryTUM: seconds, camera (left) frame. See README.md.
#include "baselines_adapters/baseline.hpp"
#include "baselines_adapters/common/asl_export.hpp"
#include "baselines_adapters/common/native_rows.hpp"
#include "baselines_adapters/common/text_out.hpp"
#include "baselines_adapters/registry.hpp"
#include "core/common/error.hpp"
#include "core/io/dataset.hpp"

namespace vti::baselines {
namespace {

class OrbSlam3Adapter : public Adapter {
 public:
  std::string name() const override { return "orbslam3"; }
  std::string method() const override { return "ORB-SLAM3"; }
  std::vector<Setup> setups() const override { return {Setup::kStereoRgb, Setup::kStereoTir}; }
  std::vector<std::string> output_formats() const override { return {"euroc", "tum"}; }

  ExportResult export_inputs(const ExportContext& ctx) const override {
    ExportResult res;
    const AslExport asl = export_setup_asl(ctx, &res);
    const Calibration& calib = ctx.dataset->calibration();
    const auto labels = setup_cameras(ctx.setup);
    const CameraCalibration& c1 = calib.camera(labels[0]);
    const CameraCalibration& c2 = calib.camera(labels[1]);
    const bool kb = c1.model.distortion == Distortion::kEquidistant;
    require(c2.model.distortion == c1.model.distortion, "ORB-SLAM3 needs one camera model for both cameras",
            {ctx.dataset->root(), 0, labels[1] + ".distortion_model"});
    if (c1.time_offset_ns != 0 || c2.time_offset_ns != 0) {
      const std::string note = "ORB-SLAM3 has no camera-IMU time offset setting; timeshift_cam_imu ignored";
      res.notes.push_back(note);
      ctx.log->warn("{}", note);
    }
    std::string y = "%YAML:1.0\n\n# Written by vti baseline (orbslam3 adapter) from the sequence's Kalibr calibration.\n";
    y += "# Camera1 = " + labels[0] + ", Camera2 = " + labels[1] + ".\n";
    y += "File.version: \"1.0\"\n\n";
    y += std::string("Camera.type: \"") + (kb ? "KannalaBrandt8" : "PinHole") + "\"\n\n";
    int idx = 1;
    for (const CameraCalibration* c : {&c1, &c2}) {
      const std::string p = "Camera" + std::to_string(idx++) + ".";
      const auto& m = c->model;
      y += p + "fx: " + num(m.fx) + "\n" + p + "fy: " + num(m.fy) + "\n" + p + "cx: " + num(m.cx) + "\n" + p +
           "cy: " + num(m.cy) + "\n";
      if (kb) {
        for (int k = 0; k < 4; ++k) y += p + "k" + std::to_string(k + 1) + ": " + num(m.coeffs[k]) + "\n";
        y += p + "overlappingBegin: 0\n" + p + "overlappingEnd: " + std::to_string(m.width - 1) + "\n";
      } else {
        y += p + "k1: " + num(m.coeffs[0]) + "\n" + p + "k2: " + num(m.coeffs[1]) + "\n" + p + "p1: " +
             num(m.coeffs[2]) + "\n" + p + "p2: " + num(m.coeffs[3]) + "\n";
      }
      y += "\n";
    }
    y += "Camera.width: " + std::to_string(c1.model.width) + "\nCamera.height: " + std::to_string(c1.model.height) + "\n";
    y += "Camera.fps: " + num(c1.rate_hz) + "\n";
    y += "# 0: BGR (as OpenCV reads our PNGs); ignored for grey (TIR) images\nCamera.RGB: 0\n\n";
    y += "Stereo.ThDepth: 60.0\n";
    y += "# Camera2 in Camera1: T_c1_c2 = T_b_c1^-1 T_b_c2\n";
    y += opencv_matrix("Stereo.T_c1_c2", (c1.T_b_c.inverse() * c2.T_b_c).matrix()) + "\n";
    y += "# Camera1 in the body (IMU) frame\n" + opencv_matrix("IMU.T_b_c1", c1.T_b_c.matrix());
    y += "IMU.InsertKFsWhenLost: 0\n";
    const auto& imu = calib.imu;
    y += "IMU.NoiseGyro: " + num(imu.gyro_noise_density) + "\nIMU.NoiseAcc: " + num(imu.accel_noise_density) + "\n";
    y += "IMU.GyroWalk: " + num(imu.gyro_random_walk) + "\nIMU.AccWalk: " + num(imu.accel_random_walk) + "\n";
    y += "IMU.Frequency: " + num(imu.rate_hz) + "\n\n";
    y += "ORBextractor.nFeatures: 1200\nORBextractor.scaleFactor: 1.2\nORBextractor.nLevels: 8\n";
    y += "ORBextractor.iniThFAST: 20\nORBextractor.minThFAST: 7\n\n";
    y += "Viewer.KeyFrameSize: 0.05\nViewer.KeyFrameLineWidth: 1.0\nViewer.GraphLineWidth: 0.9\nViewer.PointSize: 2.0\n";
    y += "Viewer.CameraSize: 0.08\nViewer.CameraLineWidth: 3.0\nViewer.ViewpointX: 0.0\nViewer.ViewpointY: -0.7\n";
    y += "Viewer.ViewpointZ: -1.8\nViewer.ViewpointF: 500.0\n";
    const std::string config = ctx.work_dir + "/orbslam3_settings.yaml";
    write_text_file(config, y);
    std::string times;
    for (const int64_t t : asl.stamps) times += std::to_string(t) + "\n";
    const std::string times_path = ctx.work_dir + "/orbslam3_times.txt";
    write_text_file(times_path, times);
    res.vars["config"] = config;
    res.vars["input"] = asl.root;  // the example appends /mav0/cam0/data itself
    res.vars["times"] = times_path;
    res.frame_stamps = asl.stamps;
    return res;
  }

  Trajectory import_trajectory(const std::string& path, const std::string& format, const Calibration& calib,
                               Setup setup) const override {
    if (format == "euroc") {
      // Stereo-inertial: Twb, stamps 1e9*t printed fixed -> ns.
      PoseColumns euroc = kTumColumns;
      euroc.time = PoseColumns::Time::kNanoseconds;
      euroc.name[0] = "timestamp [ns]";
      return parse_pose_table(path, " \t", euroc);
    }
    require(format == "tum", "unsupported ORB-SLAM3 output format '" + format + "'", {path, 0, "format"});
    const Trajectory T_w_c = parse_pose_table(path, " \t", kTumColumns);
    return camera_to_body(T_w_c, calib.camera(setup_cameras(setup)[0]).T_b_c);
  }
};

}  // namespace

std::unique_ptr<Adapter> make_orbslam3_adapter() { return std::make_unique<OrbSlam3Adapter>(); }

}  // namespace vti::baselines
