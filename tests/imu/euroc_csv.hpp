#pragma once
// Minimal EuRoC CSV reading for the IMU tests (the project's ASL reader lives in core/io; these
// tests keep to vti_imu's dependencies).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/types.hpp"

namespace vti::test {

/// Rows of a numeric CSV, the first column (ns) split off into `stamps`; '#' lines skipped.
inline std::vector<std::vector<double>> read_numeric_csv(const std::string& path, std::vector<int64_t>* stamps) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    stamps->push_back(std::stoll(cell));
    std::vector<double> row;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

inline std::vector<ImuSample> read_euroc_imu(const std::string& csv) {
  std::vector<int64_t> t;
  const auto rows = read_numeric_csv(csv, &t);
  std::vector<ImuSample> out;
  for (size_t k = 0; k < rows.size(); ++k) {
    ImuSample s;
    s.t_ns = t[k];
    s.gyro = Vec3(rows[k][0], rows[k][1], rows[k][2]);
    s.accel = Vec3(rows[k][3], rows[k][4], rows[k][5]);
    out.push_back(s);
  }
  return out;
}

}  // namespace vti::test
