#include "core/io/map_points.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"
#include "core/io/csv.hpp"

namespace vti::io {

namespace {

// One property per field, in file order; the header lists exactly these.
constexpr const char* kProperties[][2] = {
    {"float", "x"},     {"float", "y"},         {"float", "z"},          {"double", "t"},
    {"int", "keyframe"}, {"uchar", "camera"},   {"uchar", "modality"},   {"uchar", "red"},
    {"uchar", "green"}, {"uchar", "blue"},      {"ushort", "counts"},    {"float", "u"},
    {"float", "v"},     {"float", "u_raw"},     {"float", "v_raw"},      {"float", "inv_depth"},
    {"float", "inv_depth_var"}, {"uchar", "stereo"}};
constexpr size_t kRecordBytes = 3 * 4 + 8 + 4 + 2 + 3 + 2 + 4 * 4 + 2 * 4 + 1;

template <class T>
void put(std::string* buf, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  buf->append(b, sizeof(T));
}
template <class T>
T get(const char*& p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

std::string header(size_t n) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment vti map points (docs/map.md)\nelement vertex " << n << "\n";
  for (const auto& p : kProperties) h << "property " << p[0] << " " << p[1] << "\n";
  h << "end_header\n";
  return h.str();
}

}  // namespace

void write_map_points_ply(const std::string& path, const std::vector<MapPointRecord>& points) {
  std::string buf = header(points.size());
  buf.reserve(buf.size() + points.size() * kRecordBytes);
  for (const auto& p : points) {
    for (int k = 0; k < 3; ++k) put<float>(&buf, static_cast<float>(p.p_w[k]));
    put<double>(&buf, ns_to_sec(p.t_ns));
    put<int32_t>(&buf, p.keyframe);
    put<uint8_t>(&buf, static_cast<uint8_t>(p.camera));
    put<uint8_t>(&buf, p.modality == Modality::kThermal ? 1 : 0);
    for (uint8_t c : p.rgb) put<uint8_t>(&buf, c);
    put<uint16_t>(&buf, p.counts);
    put<float>(&buf, static_cast<float>(p.uv.x()));
    put<float>(&buf, static_cast<float>(p.uv.y()));
    put<float>(&buf, static_cast<float>(p.uv_raw.x()));
    put<float>(&buf, static_cast<float>(p.uv_raw.y()));
    put<float>(&buf, static_cast<float>(p.inv_depth));
    put<float>(&buf, static_cast<float>(p.inv_depth_var));
    put<uint8_t>(&buf, p.stereo ? 1 : 0);
  }
  ensure_parent_dir(path);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  require(f.good(), "cannot open file for writing", {path});
  f.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  require(f.good(), "write failed", {path});
}

std::vector<MapPointRecord> read_map_points_ply(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  require(f.good(), "cannot open map points file", {path});
  std::string line;
  int line_no = 0;
  auto next = [&](const char* what) {
    ++line_no;
    if (!std::getline(f, line)) throw Error(std::string("truncated header: expected ") + what, {path, line_no});
  };
  next("'ply'");
  if (line != "ply") throw Error("not a PLY file", {path, line_no});
  next("format");
  if (line != "format binary_little_endian 1.0")
    throw Error("expected 'format binary_little_endian 1.0', got '" + line + "'", {path, line_no});
  do next("element vertex"); while (line.rfind("comment", 0) == 0);
  long long n = -1;
  if (std::sscanf(line.c_str(), "element vertex %lld", &n) != 1 || n < 0)
    throw Error("expected 'element vertex N', got '" + line + "'", {path, line_no});
  for (const auto& p : kProperties) {
    next("property");
    const std::string want = std::string("property ") + p[0] + " " + p[1];
    if (line != want) throw Error("expected '" + want + "', got '" + line + "'", {path, line_no, p[1]});
  }
  next("end_header");
  if (line != "end_header") throw Error("expected 'end_header', got '" + line + "'", {path, line_no});
  std::string body(static_cast<size_t>(n) * kRecordBytes, '\0');
  f.read(body.data(), static_cast<std::streamsize>(body.size()));
  if (static_cast<size_t>(f.gcount()) != body.size())
    throw Error("file ends after " + std::to_string(f.gcount() / kRecordBytes) + " of " + std::to_string(n) + " points",
                {path});
  std::vector<MapPointRecord> out(static_cast<size_t>(n));
  const char* q = body.data();
  for (auto& p : out) {
    for (int k = 0; k < 3; ++k) p.p_w[k] = get<float>(q);
    p.t_ns = std::llround(get<double>(q) * 1e9);
    p.keyframe = get<int32_t>(q);
    p.camera = get<uint8_t>(q);
    p.modality = get<uint8_t>(q) ? Modality::kThermal : Modality::kRgb;
    for (auto& c : p.rgb) c = get<uint8_t>(q);
    p.counts = get<uint16_t>(q);
    p.uv.x() = get<float>(q);
    p.uv.y() = get<float>(q);
    p.uv_raw.x() = get<float>(q);
    p.uv_raw.y() = get<float>(q);
    p.inv_depth = get<float>(q);
    p.inv_depth_var = get<float>(q);
    p.stereo = get<uint8_t>(q) != 0;
  }
  return out;
}

}  // namespace vti::io
