#include "core/io/kalibr.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "core/io/csv.hpp"
#include "core/io/ros_topics.hpp"

namespace fs = std::filesystem;

namespace vti::io {

namespace {

// Every accessor takes the dotted key path so that errors read "cam1.intrinsics".
struct Doc {
  std::string file;

  [[noreturn]] void fail(const std::string& message, const std::string& key) const { throw Error(message, {file, 0, key}); }

  YAML::Node child(const YAML::Node& n, const std::string& key, const std::string& path) const {
    if (!n.IsMap()) fail("expected a mapping", path);
    YAML::Node c = n[key];
    if (!c.IsDefined() || c.IsNull()) fail("missing field", path.empty() ? key : path + "." + key);
    return c;
  }
  bool has(const YAML::Node& n, const std::string& key) const {
    return n.IsMap() && n[key].IsDefined() && !n[key].IsNull();
  }
  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail("expected a number", path);
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + n.Scalar() + "'", path);
    }
    if (!std::isfinite(v)) fail("NaN or Inf value", path);
    return v;
  }
  int integer(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail("expected an integer", path);
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      fail("expected an integer, got '" + n.Scalar() + "'", path);
    }
  }
  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail("expected a string", path);
    return n.Scalar();
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& path, size_t expected) const {
    if (!n.IsSequence()) fail("expected a list of " + std::to_string(expected) + " numbers", path);
    if (n.size() != expected)
      fail("expected " + std::to_string(expected) + " values, got " + std::to_string(n.size()), path);
    std::vector<double> out;
    for (size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }
  // A rigid 4x4 transform given as 4 rows of 4 (Kalibr) or as a flat list of 16 (ASL "data").
  SE3 transform(const YAML::Node& n, const std::string& path) const {
    Eigen::Matrix4d T;
    if (n.IsSequence() && n.size() == 4 && n[0].IsSequence()) {
      for (int r = 0; r < 4; ++r) {
        const auto row = numbers(n[r], path + "[" + std::to_string(r) + "]", 4);
        for (int c = 0; c < 4; ++c) T(r, c) = row[c];
      }
    } else if (n.IsSequence() && n.size() == 16) {
      const auto flat = numbers(n, path, 16);
      for (int k = 0; k < 16; ++k) T(k / 4, k % 4) = flat[k];
    } else {
      fail("expected a 4x4 matrix", path);
    }
    if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-6) fail("last row of a rigid transform must be 0 0 0 1", path);
    const Mat3 R = T.topLeftCorner<3, 3>();
    if ((R * R.transpose() - Mat3::Identity()).norm() > 1e-3 || R.determinant() < 0)
      fail("rotation block is not a rotation", path);
    return SE3::from_matrix(T);
  }
};

YAML::Node load(const std::string& path) {
  require(fs::is_regular_file(path), "calibration file not found", {path});
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw Error(std::string("YAML syntax error: ") + e.msg, {path, e.mark.line + 1});
  } catch (const YAML::Exception& e) {
    throw Error(std::string("cannot read YAML: ") + e.what(), {path});
  }
}

std::string key_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// Shared by the Kalibr camchain and the ASL sensor.yaml, which name a few keys differently.
void read_intrinsics(const Doc& d, const YAML::Node& cam, const std::string& label, const std::string& coeffs_key,
                     CameraModel* model) {
  auto key = [&](const std::string& k) { return key_path(label, k); };
  const std::string model_name = d.text(d.child(cam, "camera_model", label), key("camera_model"));
  if (model_name != "pinhole")
    d.fail("unknown camera model '" + model_name + "' (supported: pinhole)", key("camera_model"));
  const auto k = d.numbers(d.child(cam, "intrinsics", label), key("intrinsics"), 4);
  if (k[0] <= 0 || k[1] <= 0) d.fail("focal lengths must be positive", key("intrinsics"));
  model->fx = k[0];
  model->fy = k[1];
  model->cx = k[2];
  model->cy = k[3];
  const YAML::Node res = d.child(cam, "resolution", label);
  if (!res.IsSequence() || res.size() != 2) d.fail("expected [width, height]", key("resolution"));
  model->width = d.integer(res[0], key("resolution[0]"));
  model->height = d.integer(res[1], key("resolution[1]"));
  if (model->width <= 0 || model->height <= 0) d.fail("resolution must be positive", key("resolution"));
  const std::string dist_name = d.text(d.child(cam, "distortion_model", label), key("distortion_model"));
  try {
    model->distortion = parse_distortion(dist_name);
  } catch (const Error& e) {
    d.fail(e.message(), key("distortion_model"));
  }
  model->coeffs = {0, 0, 0, 0};
  if (model->distortion != Distortion::kNone) {
    const auto c = d.numbers(d.child(cam, coeffs_key, label), key(coeffs_key), 4);
    std::copy(c.begin(), c.end(), model->coeffs.begin());
  }
}

// FLIR's Planck constants of a TIR camera: radiometric {R1, R2, B, F, O}, each required.
PlanckRadiometry read_radiometric(const Doc& d, const YAML::Node& n, const std::string& path,
                                  const CameraCalibration& c) {
  if (c.modality != Modality::kThermal) d.fail("only a TIR camera (modality: tir) has a radiometric block", path);
  PlanckRadiometry r;
  r.R1 = d.number(d.child(n, "R1", path), path + ".R1");
  r.R2 = d.number(d.child(n, "R2", path), path + ".R2");
  r.B = d.number(d.child(n, "B", path), path + ".B");
  r.F = d.number(d.child(n, "F", path), path + ".F");
  r.O = d.number(d.child(n, "O", path), path + ".O");
  if (!r.valid()) d.fail("R1, R2 and B must be positive", path);
  return r;
}

// Our extension keys (modality, bit_depth, rate_hz, radiometric); all optional.
void read_extensions(const Doc& d, const YAML::Node& cam, const std::string& label, CameraCalibration* c) {
  auto key = [&](const std::string& k) { return key_path(label, k); };
  if (d.has(cam, "modality")) {
    const std::string m = d.text(cam["modality"], key("modality"));
    if (m == "rgb") {
      c->modality = Modality::kRgb;
    } else if (m == "tir" || m == "thermal") {
      c->modality = Modality::kThermal;
      c->bit_depth = 14;
    } else {
      d.fail("unknown modality '" + m + "' (supported: rgb, tir)", key("modality"));
    }
  }
  if (d.has(cam, "bit_depth")) {
    c->bit_depth = d.integer(cam["bit_depth"], key("bit_depth"));
    if (c->bit_depth < 1 || c->bit_depth > 16) d.fail("bit depth must be in [1, 16]", key("bit_depth"));
  }
  if (d.has(cam, "rate_hz")) {
    c->rate_hz = d.number(cam["rate_hz"], key("rate_hz"));
    if (c->rate_hz <= 0) d.fail("rate must be positive", key("rate_hz"));
  }
  if (d.has(cam, "radiometric")) c->radiometric = read_radiometric(d, cam["radiometric"], key("radiometric"), *c);
}

int camera_index(const std::string& key) {
  // At most 6 digits: "cam99999999999" is no camera, and would overflow std::stoi.
  if (key.size() < 4 || key.size() > 9 || key.compare(0, 3, "cam") != 0) return -1;
  for (size_t i = 3; i < key.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(key[i]))) return -1;
  return std::stoi(key.substr(3));
}

// Shortest text that reads back to the same double (0.00399, not 0.0039899999999999996).
std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}
std::string num(int v) { return std::to_string(v); }

void emit_matrix(YAML::Emitter& out, const Eigen::Matrix4d& T) {
  out << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    out << YAML::Flow << YAML::BeginSeq;
    for (int c = 0; c < 4; ++c) out << num(T(r, c));
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

template <class It>
void emit_flow(YAML::Emitter& out, It begin, It end) {
  out << YAML::Flow << YAML::BeginSeq;
  for (It it = begin; it != end; ++it) out << num(*it);
  out << YAML::EndSeq;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f = open_for_writing(path);
  f << text;
  require(f.good(), "write failed", {path});
}

}  // namespace

Calibration read_kalibr(const std::string& camchain_path, const std::string& imu_path) {
  Calibration calib;
  {
    const Doc d{camchain_path};
    const YAML::Node root = load(camchain_path);
    if (!root.IsMap()) d.fail("expected a mapping of cam0..camN", "<root>");
    std::vector<std::pair<int, std::string>> keys;
    for (const auto& kv : root) {
      if (!kv.first.IsScalar()) continue;  // a list or map as a key ("? [a, b]") names no camera
      const std::string key = kv.first.Scalar();
      if (camera_index(key) >= 0) keys.emplace_back(camera_index(key), key);
    }
    if (keys.empty()) d.fail("no camera entries (cam0, cam1, ...)", "cam0");
    std::sort(keys.begin(), keys.end());
    for (const auto& [index, label] : keys) {
      const YAML::Node cam = root[label];
      CameraCalibration c;
      c.label = label;
      read_intrinsics(d, cam, label, "distortion_coeffs", &c.model);
      // Kalibr writes T_cam_imu; some converted files (OpenVINS) carry T_imu_cam instead.
      if (d.has(cam, "T_cam_imu")) {
        c.T_b_c = d.transform(cam["T_cam_imu"], label + ".T_cam_imu").inverse();
      } else if (d.has(cam, "T_imu_cam")) {
        c.T_b_c = d.transform(cam["T_imu_cam"], label + ".T_imu_cam");
      } else {
        d.fail("missing field", label + ".T_cam_imu");
      }
      if (d.has(cam, "timeshift_cam_imu"))
        c.time_offset_ns = std::llround(d.number(cam["timeshift_cam_imu"], label + ".timeshift_cam_imu") * 1e9);
      read_extensions(d, cam, label, &c);
      calib.cameras.push_back(c);
    }
  }
  {
    const Doc d{imu_path};
    const YAML::Node root = load(imu_path);
    const YAML::Node imu = d.child(root, "imu0", "");
    ImuCalibration& i = calib.imu;
    i.accel_noise_density = d.number(d.child(imu, "accelerometer_noise_density", "imu0"), "imu0.accelerometer_noise_density");
    i.accel_random_walk = d.number(d.child(imu, "accelerometer_random_walk", "imu0"), "imu0.accelerometer_random_walk");
    i.gyro_noise_density = d.number(d.child(imu, "gyroscope_noise_density", "imu0"), "imu0.gyroscope_noise_density");
    i.gyro_random_walk = d.number(d.child(imu, "gyroscope_random_walk", "imu0"), "imu0.gyroscope_random_walk");
    i.rate_hz = d.number(d.child(imu, "update_rate", "imu0"), "imu0.update_rate");
    if (d.has(imu, "gravity_magnitude")) i.gravity_magnitude = d.number(imu["gravity_magnitude"], "imu0.gravity_magnitude");
    for (auto [v, key] : {std::pair{i.accel_noise_density, "accelerometer_noise_density"},
                          {i.accel_random_walk, "accelerometer_random_walk"},
                          {i.gyro_noise_density, "gyroscope_noise_density"},
                          {i.gyro_random_walk, "gyroscope_random_walk"},
                          {i.rate_hz, "update_rate"}})
      if (v <= 0) d.fail("must be positive", std::string("imu0.") + key);
  }
  return calib;
}

void write_kalibr(const std::string& camchain_path, const std::string& imu_path, const Calibration& calib) {
  YAML::Emitter cams;
  cams << YAML::BeginMap;
  for (const auto& c : calib.cameras) {
    cams << YAML::Key << c.label << YAML::Value << YAML::BeginMap;
    cams << YAML::Key << "T_cam_imu" << YAML::Value;
    emit_matrix(cams, c.T_b_c.inverse().matrix());
    // Every camera of our rig looks forward, so each overlaps all others.
    std::vector<int> overlaps;
    for (const auto& o : calib.cameras)
      if (o.label != c.label && camera_index(o.label) >= 0) overlaps.push_back(camera_index(o.label));
    cams << YAML::Key << "cam_overlaps" << YAML::Value;
    emit_flow(cams, overlaps.begin(), overlaps.end());
    cams << YAML::Key << "camera_model" << YAML::Value << "pinhole";
    cams << YAML::Key << "distortion_coeffs" << YAML::Value;
    emit_flow(cams, c.model.coeffs.begin(), c.model.coeffs.end());
    cams << YAML::Key << "distortion_model" << YAML::Value << distortion_name(c.model.distortion);
    const std::vector<double> k = {c.model.fx, c.model.fy, c.model.cx, c.model.cy};
    cams << YAML::Key << "intrinsics" << YAML::Value;
    emit_flow(cams, k.begin(), k.end());
    const std::vector<int> res = {c.model.width, c.model.height};
    cams << YAML::Key << "resolution" << YAML::Value;
    emit_flow(cams, res.begin(), res.end());
    cams << YAML::Key << "rostopic" << YAML::Value << camera_topic(c.label);
    cams << YAML::Key << "timeshift_cam_imu" << YAML::Value << num(static_cast<double>(c.time_offset_ns) * 1e-9);
    cams << YAML::Key << "modality" << YAML::Value << (c.modality == Modality::kThermal ? "tir" : "rgb");
    cams << YAML::Key << "bit_depth" << YAML::Value << c.bit_depth;
    cams << YAML::Key << "rate_hz" << YAML::Value << num(c.rate_hz);
    if (c.radiometric) {
      const PlanckRadiometry& r = *c.radiometric;
      cams << YAML::Key << "radiometric" << YAML::Value << YAML::Flow << YAML::BeginMap;
      for (const auto& [name, value] :
           {std::pair<const char*, double>{"R1", r.R1}, {"R2", r.R2}, {"B", r.B}, {"F", r.F}, {"O", r.O}})
        cams << YAML::Key << name << YAML::Value << num(value);
      cams << YAML::EndMap;
    }
    cams << YAML::EndMap;
  }
  cams << YAML::EndMap;
  write_text(camchain_path, std::string(cams.c_str()) + "\n");

  YAML::Emitter imu;
  imu << YAML::BeginMap << YAML::Key << "imu0" << YAML::Value << YAML::BeginMap;
  imu << YAML::Key << "T_i_b" << YAML::Value;
  emit_matrix(imu, Eigen::Matrix4d::Identity());
  imu << YAML::Key << "accelerometer_noise_density" << YAML::Value << num(calib.imu.accel_noise_density);
  imu << YAML::Key << "accelerometer_random_walk" << YAML::Value << num(calib.imu.accel_random_walk);
  imu << YAML::Key << "gyroscope_noise_density" << YAML::Value << num(calib.imu.gyro_noise_density);
  imu << YAML::Key << "gyroscope_random_walk" << YAML::Value << num(calib.imu.gyro_random_walk);
  imu << YAML::Key << "model" << YAML::Value << "calibrated";
  imu << YAML::Key << "rostopic" << YAML::Value << kImuTopic;
  imu << YAML::Key << "time_offset" << YAML::Value << num(0.0);
  imu << YAML::Key << "update_rate" << YAML::Value << num(calib.imu.rate_hz);
  imu << YAML::Key << "gravity_magnitude" << YAML::Value << num(calib.imu.gravity_magnitude);
  imu << YAML::EndMap << YAML::EndMap;
  write_text(imu_path, std::string(imu.c_str()) + "\n");
}

CameraCalibration read_asl_camera_yaml(const std::string& sensor_yaml, const std::string& label) {
  const Doc d{sensor_yaml};
  const YAML::Node root = load(sensor_yaml);
  if (!root.IsMap()) d.fail("expected a mapping", "<root>");
  CameraCalibration c;
  c.label = label;
  // The keys are top-level in an ASL file; errors still name them plainly ("intrinsics").
  read_intrinsics(d, root, "", "distortion_coefficients", &c.model);
  const YAML::Node T = d.child(root, "T_BS", "");
  if (T.IsMap()) {
    const int rows = d.integer(d.child(T, "rows", "T_BS"), "T_BS.rows");
    const int cols = d.integer(d.child(T, "cols", "T_BS"), "T_BS.cols");
    if (rows != 4 || cols != 4) d.fail("expected a 4x4 matrix", "T_BS");
    c.T_b_c = d.transform(d.child(T, "data", "T_BS"), "T_BS.data");
  } else {
    c.T_b_c = d.transform(T, "T_BS");
  }
  read_extensions(d, root, "", &c);
  return c;
}

void write_asl_camera_yaml(const std::string& sensor_yaml, const CameraCalibration& cam) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "sensor_type" << YAML::Value << "camera";
  out << YAML::Key << "comment" << YAML::Value << cam.label;
  out << YAML::Key << "T_BS" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "cols" << YAML::Value << 4 << YAML::Key << "rows" << YAML::Value << 4;
  const Eigen::Matrix4d T = cam.T_b_c.matrix();
  std::vector<double> flat;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) flat.push_back(T(r, c));
  out << YAML::Key << "data" << YAML::Value;
  emit_flow(out, flat.begin(), flat.end());
  out << YAML::EndMap;
  out << YAML::Key << "rate_hz" << YAML::Value << num(cam.rate_hz);
  const std::vector<int> res = {cam.model.width, cam.model.height};
  out << YAML::Key << "resolution" << YAML::Value;
  emit_flow(out, res.begin(), res.end());
  out << YAML::Key << "camera_model" << YAML::Value << "pinhole";
  const std::vector<double> k = {cam.model.fx, cam.model.fy, cam.model.cx, cam.model.cy};
  out << YAML::Key << "intrinsics" << YAML::Value;
  emit_flow(out, k.begin(), k.end());
  // ASL spells radtan "radial-tangential"; parse_distortion accepts both.
  const std::string dist = cam.model.distortion == Distortion::kRadtan ? "radial-tangential" : distortion_name(cam.model.distortion);
  out << YAML::Key << "distortion_model" << YAML::Value << dist;
  out << YAML::Key << "distortion_coefficients" << YAML::Value;
  emit_flow(out, cam.model.coeffs.begin(), cam.model.coeffs.end());
  out << YAML::Key << "modality" << YAML::Value << (cam.modality == Modality::kThermal ? "tir" : "rgb");
  out << YAML::Key << "bit_depth" << YAML::Value << cam.bit_depth;
  out << YAML::EndMap;
  write_text(sensor_yaml, "%YAML:1.0\n" + std::string(out.c_str()) + "\n");
}

ImuCalibration read_asl_imu_yaml(const std::string& sensor_yaml) {
  const Doc d{sensor_yaml};
  const YAML::Node root = load(sensor_yaml);
  ImuCalibration i;
  i.accel_noise_density = d.number(d.child(root, "accelerometer_noise_density", ""), "accelerometer_noise_density");
  i.accel_random_walk = d.number(d.child(root, "accelerometer_random_walk", ""), "accelerometer_random_walk");
  i.gyro_noise_density = d.number(d.child(root, "gyroscope_noise_density", ""), "gyroscope_noise_density");
  i.gyro_random_walk = d.number(d.child(root, "gyroscope_random_walk", ""), "gyroscope_random_walk");
  if (d.has(root, "rate_hz")) i.rate_hz = d.number(root["rate_hz"], "rate_hz");
  return i;
}

}  // namespace vti::io
