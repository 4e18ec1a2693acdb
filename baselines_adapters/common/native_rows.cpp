#include "baselines_adapters/common/native_rows.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/time.hpp"

namespace vti::baselines {

std::vector<NativeRow> read_native_rows(const std::string& path, const std::string& delims, bool* ends_with_newline) {
  std::ifstream in(path, std::ios::binary);
  require(in.good(), "cannot open trajectory file", {path});
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  if (ends_with_newline) *ends_with_newline = text.empty() || text.back() == '\n';
  std::vector<NativeRow> rows;
  int line_no = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    const char c0 = line[first];
    if (c0 == '#' || std::isalpha(static_cast<unsigned char>(c0))) continue;
    NativeRow row;
    row.line = line_no;
    size_t p = 0;
    while (p <= line.size()) {
      size_t q = line.find_first_of(delims, p);
      if (q == std::string::npos) q = line.size();
      std::string f = line.substr(p, q - p);
      const size_t a = f.find_first_not_of(" \t"), b = f.find_last_not_of(" \t");
      if (a != std::string::npos) row.fields.push_back(f.substr(a, b - a + 1));
      p = q + 1;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

double field_number(const NativeRow& row, size_t i, const std::string& path, const std::string& field) {
  require(i < row.fields.size(), "missing column", {path, row.line, field});
  const std::string& s = row.fields[i];
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  require(end && *end == '\0' && end != s.c_str(), "not a number: '" + s + "'", {path, row.line, field});
  require(std::isfinite(v), "non-finite value '" + s + "'", {path, row.line, field});
  return v;
}

int64_t field_ns(const NativeRow& row, size_t i, const std::string& path, const std::string& field) {
  require(i < row.fields.size(), "missing column", {path, row.line, field});
  const std::string& s = row.fields[i];
  // Exact for integers and fixed-point text; exponent forms go through long double.
  bool plain = !s.empty();
  size_t dot = std::string::npos;
  for (size_t k = 0; k < s.size(); ++k) {
    if (s[k] == '.' && dot == std::string::npos) dot = k;
    else if (!std::isdigit(static_cast<unsigned char>(s[k])) && !(k == 0 && s[k] == '-')) plain = false;
  }
  if (plain) {
    const std::string int_part = s.substr(0, dot);
    require(!int_part.empty() && int_part != "-", "not a timestamp: '" + s + "'", {path, row.line, field});
    require(int_part.size() <= 19, "timestamp out of range: '" + s + "'", {path, row.line, field});
    int64_t v = std::strtoll(int_part.c_str(), nullptr, 10);
    if (dot != std::string::npos && dot + 1 < s.size() && s[dot + 1] >= '5') v += (v < 0 ? -1 : 1);
    return v;
  }
  char* end = nullptr;
  const long double v = std::strtold(s.c_str(), &end);
  require(end && *end == '\0' && std::isfinite(static_cast<double>(v)), "not a timestamp: '" + s + "'",
          {path, row.line, field});
  return static_cast<int64_t>(std::llround(v));
}

int64_t field_seconds(const NativeRow& row, size_t i, const std::string& path, const std::string& field) {
  require(i < row.fields.size(), "missing column", {path, row.line, field});
  int64_t t_ns = 0;
  if (parse_seconds(row.fields[i], &t_ns)) return t_ns;
  // Scientific notation (e.g. DSO's default stream formatting).
  const double s = field_number(row, i, path, field);
  return static_cast<int64_t>(std::llround(s * 1e9));
}

Trajectory parse_native_trajectory(const std::string& path, const std::string& delims, size_t min_fields,
                                   const std::function<StampedPose(const NativeRow&)>& parse) {
  bool clean_end = true;
  const auto rows = read_native_rows(path, delims, &clean_end);
  Trajectory out;
  out.reserve(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    const bool last = (k + 1 == rows.size());
    const NativeRow& row = rows[k];
    try {
      require(row.fields.size() >= min_fields,
              "expected at least " + std::to_string(min_fields) + " columns, got " + std::to_string(row.fields.size()),
              {path, row.line, "row"});
      out.push_back(parse(row));
    } catch (const Error&) {
      if (last) break;  // cut short by a crash or a kill: drop it, keep the rest
      throw;
    }
  }
  return out;
}

SE3 pose_from(double tx, double ty, double tz, double qx, double qy, double qz, double qw, const std::string& path,
              int line) {
  const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  require(std::isfinite(n) && n > 1e-6, "quaternion has zero or non-finite norm", {path, line, "quaternion"});
  return SE3(Quat(qw, qx, qy, qz), Vec3(tx, ty, tz));
}

Trajectory camera_to_body(const Trajectory& T_w_c, const SE3& T_b_c) {
  const SE3 T_c_b = T_b_c.inverse();
  Trajectory out;
  out.reserve(T_w_c.size());
  for (const auto& p : T_w_c) out.push_back({p.t_ns, p.T_w_b * T_c_b});
  return out;
}

}  // namespace vti::baselines

namespace vti::baselines {

Trajectory parse_pose_table(const std::string& path, const std::string& delims, const PoseColumns& c) {
  const size_t min_fields = *std::max_element(c.index.begin(), c.index.end()) + 1;
  return parse_native_trajectory(path, delims, min_fields, [&](const NativeRow& r) {
    double v[8];
    for (size_t k = 1; k < 8; ++k) v[k] = field_number(r, c.index[k], path, c.name[k]);
    const int64_t t = c.time == PoseColumns::Time::kNanoseconds ? field_ns(r, c.index[0], path, c.name[0])
                                                                 : field_seconds(r, c.index[0], path, c.name[0]);
    return StampedPose{t, pose_from(v[1], v[2], v[3], v[4], v[5], v[6], v[7], path, r.line)};
  });
}

}  // namespace vti::baselines
