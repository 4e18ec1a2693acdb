#include "core/io/tum.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/time.hpp"

namespace vti::io {

Trajectory read_tum(const std::string& path, const TumReadOptions& options) {
  std::ifstream in(path);
  require(in.good(), "cannot open trajectory file", {path});
  Trajectory out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';  // some tools write comma-separated TUM
    std::istringstream ss(line);
    std::string stamp;
    ss >> stamp;
    double v[7];
    int n = 0;
    std::string tok;
    while (ss >> tok) {
      if (n >= 7) {
        n = 8;
        break;
      }
      char* end = nullptr;
      v[n] = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') throw Error("not a number: '" + tok + "'", {path, line_no});
      ++n;
    }
    if (n != 7) throw Error("expected 8 columns (timestamp tx ty tz qx qy qz qw), got " + std::to_string(n + 1), {path, line_no});
    StampedPose p;
    if (!parse_seconds(stamp, &p.t_ns)) throw Error("malformed timestamp '" + stamp + "'", {path, line_no, "timestamp"});
    for (double x : v)
      if (!std::isfinite(x)) throw Error("NaN or Inf value", {path, line_no});
    const Quat q(v[6], v[3], v[4], v[5]);
    if (std::abs(q.norm() - 1.0) > 1e-2) throw Error("quaternion norm " + std::to_string(q.norm()) + " is not 1", {path, line_no, "q"});
    p.T_w_b = SE3(q, Vec3(v[0], v[1], v[2]));
    if (options.require_sorted && !out.empty()) {
      if (p.t_ns == out.back().t_ns) {
        if (options.drop_duplicate_stamps) continue;
        throw Error("duplicate timestamp " + stamp, {path, line_no, "timestamp"});
      }
      if (p.t_ns < out.back().t_ns) throw Error("timestamp " + stamp + " is earlier than the previous row", {path, line_no, "timestamp"});
    }
    out.push_back(p);
  }
  if (!options.allow_empty) require(!out.empty(), "trajectory file holds no poses", {path});
  return out;
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path, std::ios::trunc);
  require(out.good(), "cannot open file for writing", {path});
  out << "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (const auto& p : trajectory) {
    const Vec3& t = p.T_w_b.translation();
    const Quat& q = p.T_w_b.so3();
    std::snprintf(buf, sizeof(buf), "%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", format_seconds(p.t_ns).c_str(), t.x(),
                  t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    out << buf;
  }
  require(out.good(), "write failed", {path});
}

}  // namespace vti::io
