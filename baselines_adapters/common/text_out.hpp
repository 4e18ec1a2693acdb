#pragma once
// Small writers for the text configuration formats the systems read (OpenCV FileStorage YAML,
// plain YAML, DSO camera.txt, boost INFO). Numbers are written with 17 significant digits so a
// calibration value survives the round trip exactly.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace vti::baselines {

/// "%.17g" of v (always with a decimal point or exponent, so YAML reads a float).
std::string num(double v);
/// "[a, b, c]"
std::string flow_list(const std::vector<double>& values);
/// Row-major flattening of a matrix.
std::vector<double> row_major(const Eigen::MatrixXd& m);
/// OpenCV FileStorage matrix node: "key: !!opencv-matrix\n   rows: r\n   cols: c\n   dt: d\n   data: [...]\n".
std::string opencv_matrix(const std::string& key, const Eigen::MatrixXd& m);
/// Kalibr-style nested rows: "<indent>- [a, b, c, d]\n" per row.
std::string yaml_rows(const Eigen::MatrixXd& m, const std::string& indent);
/// Writes `text` to `path` (parent folders created); errors name the file.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace vti::baselines
