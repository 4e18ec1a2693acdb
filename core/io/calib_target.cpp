#include "core/io/calib_target.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>

#include "core/common/error.hpp"

namespace vti::io {

Vec3 CircleGridTarget::point(int i) const {
  const int r = i / cols, c = i % cols;
  const double x = asymmetric ? (2 * c + r % 2) * spacing_m : c * spacing_m;
  return Vec3(x, r * spacing_m, 0.0);
}

std::vector<Vec3> CircleGridTarget::points() const {
  std::vector<Vec3> out;
  for (int i = 0; i < size(); ++i) out.push_back(point(i));
  return out;
}

double CircleGridTarget::width() const { return (asymmetric ? 2 * (cols - 1) + (rows > 1 ? 1 : 0) : cols - 1) * spacing_m; }
double CircleGridTarget::height() const { return (rows - 1) * spacing_m; }

CircleGridTarget read_circle_grid_target(const std::string& path) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(std::string("cannot read target file: ") + e.what(), {path});
  }
  auto get = [&](const char* key) {
    const YAML::Node v = n[key];
    require(v.IsDefined() && v.IsScalar(), "missing field", {path, 0, key});
    return v;
  };
  try {
    require(get("target_type").as<std::string>() == "circlegrid", "only 'circlegrid' targets are supported",
            {path, 0, "target_type"});
    CircleGridTarget t;
    t.cols = get("targetCols").as<int>();
    t.rows = get("targetRows").as<int>();
    t.spacing_m = get("spacingMeters").as<double>();
    t.diameter_m = get("circleDiameterMeters").as<double>();
    t.asymmetric = get("asymmetricGrid").as<bool>();
    require(t.cols >= 2 && t.rows >= 3, "the grid needs at least 2 columns and 3 rows", {path, 0, "targetCols"});
    require(t.spacing_m > 0 && t.diameter_m > 0 && t.diameter_m < (t.asymmetric ? 1.414 : 1.0) * t.spacing_m,
            "circles must be positive and must not touch", {path, 0, "circleDiameterMeters"});
    return t;
  } catch (const YAML::Exception& e) {
    throw Error(std::string("malformed value: ") + e.what(), {path});
  }
}

void write_circle_grid_target(const std::string& path, const CircleGridTarget& t) {
  std::ofstream f(path);
  require(f.good(), "cannot open file for writing", {path});
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginMap;
  out << YAML::Key << "target_type" << YAML::Value << YAML::SingleQuoted << "circlegrid";
  out << YAML::Key << "targetCols" << YAML::Value << t.cols;
  out << YAML::Key << "targetRows" << YAML::Value << t.rows;
  out << YAML::Key << "spacingMeters" << YAML::Value << t.spacing_m;
  out << YAML::Key << "circleDiameterMeters" << YAML::Value << t.diameter_m;
  out << YAML::Key << "asymmetricGrid" << YAML::Value << t.asymmetric;
  out << YAML::EndMap;
  f << out.c_str() << '\n';
}

}  // namespace vti::io
