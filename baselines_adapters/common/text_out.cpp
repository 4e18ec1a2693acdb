#include "baselines_adapters/common/text_out.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"

namespace vti::baselines {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  std::string s(buf);
  // YAML 1.1 readers (and OpenCV) would read "3" as an integer; keep floats floats.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string flow_list(const std::vector<double>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + num(values[i]);
  return out + "]";
}

std::vector<double> row_major(const Eigen::MatrixXd& m) {
  std::vector<double> out;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
  return out;
}

std::string opencv_matrix(const std::string& key, const Eigen::MatrixXd& m) {
  return key + ": !!opencv-matrix\n   rows: " + std::to_string(m.rows()) + "\n   cols: " + std::to_string(m.cols()) +
         "\n   dt: d\n   data: " + flow_list(row_major(m)) + "\n";
}

std::string yaml_rows(const Eigen::MatrixXd& m, const std::string& indent) {
  std::string out;
  for (int r = 0; r < m.rows(); ++r) {
    std::vector<double> row;
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out += indent + "- " + flow_list(row) + "\n";
  }
  return out;
}

void write_text_file(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream out(path, std::ios::trunc);
  require(out.good(), "cannot open file for writing", {path});
  out << text;
  require(out.good(), "write failed", {path});
}

}  // namespace vti::baselines
