// DM-VIO (lukasvst/dm-vio @ 432b7af: README "Running on your own datasets", src/dso/util/DatasetReader.h,
// src/util/MainSettings.cpp, configs/euroc.yaml, configs/tumvi_calib/camchain.yaml; DSO camera.txt
// format from src/dso/util/Undistort.cpp). Monocular + IMU. Input: an image folder, times.txt next to
// it ("<ns> <seconds>" per image), an IMU text file "<ns> wx wy wz ax ay az" that holds a sample at
// exactly every image stamp (DatasetReader::loadIMUData asserts it), camchain.yaml (only
// cam0/T_cam_imu is read) and a settings yaml with the IMU noise. Output: printResult(...,
// saveMetricPoses=true) -> resultScaled.txt, "t(s) x y z qx qy qz qw", the metric IMU pose in
// DM-VIO's gravity-aligned world, one row per frame with a valid pose. See README.md.
#include <iomanip>
#include <sstream>

#include "baselines_adapters/baseline.hpp"
#include "baselines_adapters/common/asl_export.hpp"
#include "baselines_adapters/common/native_rows.hpp"
#include "baselines_adapters/common/text_out.hpp"
#include "baselines_adapters/registry.hpp"
#include "core/common/error.hpp"
#include "core/common/time.hpp"
#include "core/io/dataset.hpp"

namespace vti::baselines {
namespace {

// DSO camera.txt: model line, input size, output mode, output size.
std::string dso_camera_txt(const CameraModel& m) {
  const std::string size = std::to_string(m.width) + " " + std::to_string(m.height) + "\n";
  std::string first;
  switch (m.distortion) {
    case Distortion::kRadtan:
      first = "RadTan " + num(m.fx) + " " + num(m.fy) + " " + num(m.cx) + " " + num(m.cy) + " " + num(m.coeffs[0]) +
              " " + num(m.coeffs[1]) + " " + num(m.coeffs[2]) + " " + num(m.coeffs[3]);
      return first + "\n" + size + "crop\n" + size;
    case Distortion::kEquidistant:
      first = "EquiDistant " + num(m.fx) + " " + num(m.fy) + " " + num(m.cx) + " " + num(m.cy) + " " +
              num(m.coeffs[0]) + " " + num(m.coeffs[1]) + " " + num(m.coeffs[2]) + " " + num(m.coeffs[3]);
      return first + "\n" + size + "crop\n" + size;
    case Distortion::kNone:
      break;
  }
  first = "Pinhole " + num(m.fx) + " " + num(m.fy) + " " + num(m.cx) + " " + num(m.cy) + " 0";
  return first + "\n" + size + "none\n" + size;
}

class DmvioAdapter : public Adapter {
 public:
  std::string name() const override { return "dmvio"; }
  std::string method() const override { return "DM-VIO"; }
  std::vector<Setup> setups() const override { return {Setup::kMonoRgb}; }
  std::vector<std::string> output_formats() const override { return {"scaled", "dso"}; }

  ExportResult export_inputs(const ExportContext& ctx) const override {
    ExportResult res;
    const io::Dataset& ds = *ctx.dataset;
    const auto labels = setup_cameras(ctx.setup);
    const CameraCalibration& cam = ds.calibration().camera(labels[0]);
    const auto window = tir_window_for(ctx, &res);
    const std::string dir = ctx.work_dir + "/dmvio";
    const std::string cam_dir = dir + "/cam0";
    // Only frames inside the IMU span: each needs an IMU sample at its own stamp.
    std::vector<int64_t> stamps;
    const auto& imu = ds.imu();
    require(!imu.empty(), "sequence has no IMU samples", {ds.root()});
    for (const int64_t t : common_stamps(ds, labels))
      if (t >= imu.front().t_ns && t <= imu.back().t_ns) stamps.push_back(t);
    require(!stamps.empty(), "no camera frame inside the IMU time span", {ds.root()});
    export_images(ds, labels[0], stamps, cam_dir + "/images", window);

    std::ostringstream times;
    for (const int64_t t : stamps) times << t << ' ' << format_seconds(t) << '\n';
    write_text_file(cam_dir + "/times.txt", times.str());

    std::ostringstream imu_txt;
    imu_txt << "#timestamp [ns] w_RS_S_x [rad s^-1] w_RS_S_y w_RS_S_z a_RS_S_x [m s^-2] a_RS_S_y a_RS_S_z\n";
    imu_txt << std::setprecision(17);
    for (const auto& s : imu_with_samples_at(imu, stamps))
      imu_txt << s.t_ns << ' ' << s.gyro.x() << ' ' << s.gyro.y() << ' ' << s.gyro.z() << ' ' << s.accel.x() << ' '
              << s.accel.y() << ' ' << s.accel.z() << '\n';
    write_text_file(cam_dir + "/imu.txt", imu_txt.str());

    write_text_file(dir + "/camera.txt", dso_camera_txt(cam.model));

    const auto& m = cam.model;
    std::string chain = "# cam0 = " + labels[0] + "; DM-VIO reads only cam0/T_cam_imu from this file.\ncam0:\n";
    chain += "  T_cam_imu:\n" + yaml_rows(cam.T_b_c.inverse().matrix(), "  ");
    chain += "  camera_model: pinhole\n  distortion_coeffs: " +
             flow_list({m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3]}) + "\n";
    chain += std::string("  distortion_model: ") +
             (m.distortion == Distortion::kEquidistant ? "equidistant" : "radtan") + "\n";
    chain += "  intrinsics: " + flow_list({m.fx, m.fy, m.cx, m.cy}) + "\n";
    chain += "  resolution: [" + std::to_string(m.width) + ", " + std::to_string(m.height) + "]\n";
    chain += "  timeshift_cam_imu: " + num(static_cast<double>(cam.time_offset_ns) * 1e-9) + "\n";
    write_text_file(dir + "/camchain.yaml", chain);
    if (cam.time_offset_ns != 0) {
      const std::string note = "DM-VIO reads no camera-IMU time offset; timeshift_cam_imu ignored";
      res.notes.push_back(note);
      ctx.log->warn("{}", note);
    }

    const auto& n = ds.calibration().imu;
    std::string settings = "# IMU noise from the sequence's Kalibr imu.yaml (no inflation).\n";
    settings += "accelerometer_noise_density: " + num(n.accel_noise_density) + "\n";
    settings += "gyroscope_noise_density: " + num(n.gyro_noise_density) + "\n";
    settings += "accelerometer_random_walk: " + num(n.accel_random_walk) + "\n";
    settings += "gyroscope_random_walk: " + num(n.gyro_random_walk) + "\n";
    settings += "integration_sigma: 0.316227\n";
    write_text_file(dir + "/settings.yaml", settings);

    res.vars["images"] = cam_dir + "/images";
    res.vars["input"] = cam_dir + "/images";
    res.vars["times"] = cam_dir + "/times.txt";
    res.vars["imu"] = cam_dir + "/imu.txt";
    res.vars["calib"] = dir + "/camera.txt";
    res.vars["imu_calib"] = dir + "/camchain.yaml";
    res.vars["settings"] = dir + "/settings.yaml";
    res.vars["config"] = dir + "/settings.yaml";
    res.frame_stamps = stamps;
    return res;
  }

  Trajectory import_trajectory(const std::string& path, const std::string& format, const Calibration& calib,
                               Setup setup) const override {
    require(format == "scaled" || format == "dso", "unsupported DM-VIO output format '" + format + "'",
            {path, 0, "format"});
    const Trajectory poses = parse_pose_table(path, " \t", kTumColumns);
    if (format == "scaled") return poses;  // metric T_w_imu already
    // result.txt: camToFirst of cam0 in DSO's (unscaled) frame.
    return camera_to_body(poses, calib.camera(setup_cameras(setup)[0]).T_b_c);
  }
};

}  // namespace

std::unique_ptr<Adapter> make_dmvio_adapter() { return std::make_unique<DmvioAdapter>(); }

}  // namespace vti::baselines
