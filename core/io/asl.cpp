#include "core/io/asl.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "core/io/csv.hpp"

namespace fs = std::filesystem;

namespace vti::io {

namespace {
// %.17g round-trips every double; the files are read back by our own tests bit-exactly.
void put(std::ofstream& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), ",%.17g", v);
  out << buf;
}
}  // namespace

std::vector<ImageRecord> read_camera_csv(const std::string& csv_path) {
  CsvReader csv(csv_path);
  const std::string data_dir = join_path(parent_dir(csv_path), "data");
  std::vector<ImageRecord> out;
  while (csv.next()) {
    csv.require_columns({2}, "timestamp [ns], filename");
    ImageRecord r;
    r.t_ns = csv.integer(0, "timestamp");
    const std::string& name = csv.text(1);
    if (name.empty()) throw Error("empty filename", {csv_path, csv.line(), "column 2 (filename)"});
    check_increasing(csv, out.empty(), out.empty() ? 0 : out.back().t_ns, r.t_ns);
    r.path = join_path(data_dir, name);
    out.push_back(std::move(r));
  }
  return out;
}

void write_camera_csv(const std::string& csv_path, const std::vector<ImageRecord>& records) {
  std::ofstream out = open_for_writing(csv_path);
  out << "#timestamp [ns],filename\n";
  for (const auto& r : records) out << r.t_ns << ',' << fs::path(r.path).filename().string() << '\n';
  require(out.good(), "write failed", {csv_path});
}

std::vector<ImuSample> read_imu_csv(const std::string& csv_path) {
  static const char* kNames[] = {"timestamp", "w_RS_S_x", "w_RS_S_y", "w_RS_S_z", "a_RS_S_x", "a_RS_S_y", "a_RS_S_z"};
  CsvReader csv(csv_path);
  std::vector<ImuSample> out;
  while (csv.next()) {
    csv.require_columns({7}, "timestamp [ns], w_RS_S_x/y/z, a_RS_S_x/y/z");
    ImuSample s;
    s.t_ns = csv.integer(0, kNames[0]);
    for (int k = 0; k < 3; ++k) s.gyro[k] = csv.number(1 + k, kNames[1 + k]);
    for (int k = 0; k < 3; ++k) s.accel[k] = csv.number(4 + k, kNames[4 + k]);
    check_increasing(csv, out.empty(), out.empty() ? 0 : out.back().t_ns, s.t_ns);
    out.push_back(s);
  }
  return out;
}

void write_imu_csv(const std::string& csv_path, const std::vector<ImuSample>& samples) {
  std::ofstream out = open_for_writing(csv_path);
  out << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  for (const auto& s : samples) {
    out << s.t_ns;
    for (int k = 0; k < 3; ++k) put(out, s.gyro[k]);
    for (int k = 0; k < 3; ++k) put(out, s.accel[k]);
    out << '\n';
  }
  require(out.good(), "write failed", {csv_path});
}

std::vector<GroundTruthState> read_asl_groundtruth(const std::string& csv_path) {
  static const char* kNames[] = {"timestamp", "p_RS_R_x", "p_RS_R_y", "p_RS_R_z", "q_RS_w", "q_RS_x",
                                 "q_RS_y", "q_RS_z", "v_RS_R_x", "v_RS_R_y", "v_RS_R_z", "b_w_RS_S_x",
                                 "b_w_RS_S_y", "b_w_RS_S_z", "b_a_RS_S_x", "b_a_RS_S_y", "b_a_RS_S_z"};
  CsvReader csv(csv_path);
  std::vector<GroundTruthState> out;
  while (csv.next()) {
    csv.require_columns({8, 17}, "timestamp, p xyz, q wxyz[, v xyz, b_w xyz, b_a xyz]");
    double v[17];
    for (size_t k = 1; k < csv.fields().size(); ++k) v[k] = csv.number(k, kNames[k]);
    GroundTruthState s;
    s.t_ns = csv.integer(0, kNames[0]);
    const Quat q(v[4], v[5], v[6], v[7]);  // ASL order: w x y z
    if (std::abs(q.norm() - 1.0) > 1e-2)
      throw Error("quaternion norm " + std::to_string(q.norm()) + " is not 1", {csv_path, csv.line(), "q_RS_wxyz"});
    s.T_w_b = SE3(q, Vec3(v[1], v[2], v[3]));
    if (csv.fields().size() == 17) {
      s.v_w = Vec3(v[8], v[9], v[10]);
      s.gyro_bias = Vec3(v[11], v[12], v[13]);
      s.accel_bias = Vec3(v[14], v[15], v[16]);
    }
    check_increasing(csv, out.empty(), out.empty() ? 0 : out.back().t_ns, s.t_ns);
    out.push_back(s);
  }
  return out;
}

void write_asl_groundtruth(const std::string& csv_path, const std::vector<GroundTruthState>& states) {
  std::ofstream out = open_for_writing(csv_path);
  out << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
         "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
         "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  for (const auto& s : states) {
    const Vec3& p = s.T_w_b.translation();
    const Quat& q = s.T_w_b.so3();
    out << s.t_ns;
    for (int k = 0; k < 3; ++k) put(out, p[k]);
    put(out, q.w());
    put(out, q.x());
    put(out, q.y());
    put(out, q.z());
    for (int k = 0; k < 3; ++k) put(out, s.v_w[k]);
    for (int k = 0; k < 3; ++k) put(out, s.gyro_bias[k]);
    for (int k = 0; k < 3; ++k) put(out, s.accel_bias[k]);
    out << '\n';
  }
  require(out.good(), "write failed", {csv_path});
}

std::vector<ExposureRecord> read_exposure_csv(const std::string& csv_path) {
  CsvReader csv(csv_path);
  std::vector<ExposureRecord> out;
  while (csv.next()) {
    csv.require_columns({3}, "timestamp [ns], exposure_us, gain");
    ExposureRecord r;
    r.t_ns = csv.integer(0, "timestamp");
    r.exposure_us = csv.number(1, "exposure_us");
    r.gain = csv.number(2, "gain");
    if (r.exposure_us <= 0) throw Error("exposure must be positive", {csv_path, csv.line(), "column 2 (exposure_us)"});
    if (r.gain <= 0) throw Error("gain must be positive", {csv_path, csv.line(), "column 3 (gain)"});
    check_increasing(csv, out.empty(), out.empty() ? 0 : out.back().t_ns, r.t_ns);
    out.push_back(r);
  }
  return out;
}

void write_exposure_csv(const std::string& csv_path, const std::vector<ExposureRecord>& records) {
  std::ofstream out = open_for_writing(csv_path);
  out << "#timestamp [ns],exposure_us,gain\n";
  for (const auto& r : records) {
    out << r.t_ns;
    put(out, r.exposure_us);
    put(out, r.gain);
    out << '\n';
  }
  require(out.good(), "write failed", {csv_path});
}

std::vector<NucEvent> read_nuc_csv(const std::string& csv_path) {
  CsvReader csv(csv_path);
  std::vector<NucEvent> out;
  while (csv.next()) {
    csv.require_columns({2}, "start [ns], end [ns]");
    NucEvent e{csv.integer(0, "start"), csv.integer(1, "end")};
    if (e.end_ns < e.start_ns) throw Error("end is before start", {csv_path, csv.line(), "column 2 (end)"});
    if (!out.empty() && e.start_ns <= out.back().end_ns)
      throw Error("event starts before the previous one ends", {csv_path, csv.line(), "column 1 (start)"});
    out.push_back(e);
  }
  return out;
}

void write_nuc_csv(const std::string& csv_path, const std::vector<NucEvent>& events) {
  std::ofstream out = open_for_writing(csv_path);
  out << "#start [ns],end [ns]\n";
  for (const auto& e : events) out << e.start_ns << ',' << e.end_ns << '\n';
  require(out.good(), "write failed", {csv_path});
}

std::vector<int64_t> read_stamp_csv(const std::string& csv_path) {
  CsvReader csv(csv_path);
  std::vector<int64_t> out;
  while (csv.next()) {
    csv.require_columns({1}, "timestamp [ns]");
    const int64_t t = csv.integer(0, "timestamp");
    check_increasing(csv, out.empty(), out.empty() ? 0 : out.back(), t);
    out.push_back(t);
  }
  return out;
}

void write_stamp_csv(const std::string& csv_path, const std::vector<int64_t>& stamps, const std::string& header) {
  std::ofstream out = open_for_writing(csv_path);
  out << '#' << header << '\n';
  for (int64_t t : stamps) out << t << '\n';
  require(out.good(), "write failed", {csv_path});
}

}  // namespace vti::io
