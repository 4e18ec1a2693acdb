#include "tests/support/test_support.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/source_dir.hpp"

namespace fs = std::filesystem;

namespace vti::test {

std::string shared_data_dir() {
  if (const char* env = std::getenv("VTI_SHARED_DATA")) {
    if (fs::is_directory(env)) return env;
  }
  const fs::path p = fs::path(vti::source_dir()).parent_path() / "shared" / "data";
  return fs::is_directory(p) ? p.string() : std::string();
}

std::string shared_data(const std::string& relative) {
  const std::string root = shared_data_dir();
  if (root.empty()) return {};
  const fs::path p = fs::path(root) / relative;
  return fs::exists(p) ? p.string() : std::string();
}

std::string build_dir() { return VTI_BINARY_DIR; }
std::string vti_binary() { return (fs::path(VTI_BINARY_DIR) / "bin" / "vti").string(); }

std::string process_temp_dir(const std::string& name) { return temp_dir(name + "_" + std::to_string(::getpid())); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(VTI_BINARY_DIR) / "test_tmp" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

Eigen::MatrixXd numeric_jacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x, double step,
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&, const Eigen::VectorXd&)>& plus, int tangent_dim) {
  const int n = tangent_dim > 0 ? tangent_dim : static_cast<int>(x.size());
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d[i] = step;
    const Eigen::VectorXd xp = plus ? plus(x, d) : Eigen::VectorXd(x + d);
    const Eigen::VectorXd xm = plus ? plus(x, -d) : Eigen::VectorXd(x - d);
    J.col(i) = (f(xp) - f(xm)) / (2.0 * step);
  }
  return J;
}

::testing::AssertionResult jacobians_match(const Eigen::MatrixXd& a, const Eigen::MatrixXd& n, double abs_tol,
                                           double rel_tol) {
  if (a.rows() != n.rows() || a.cols() != n.cols())
    return ::testing::AssertionFailure() << "shape mismatch: analytic " << a.rows() << "x" << a.cols()
                                         << " vs numeric " << n.rows() << "x" << n.cols();
  if (!a.allFinite()) return ::testing::AssertionFailure() << "analytic Jacobian is not finite:\n" << a;
  for (int r = 0; r < a.rows(); ++r)
    for (int c = 0; c < a.cols(); ++c)
      if (std::abs(a(r, c) - n(r, c)) > abs_tol + rel_tol * std::abs(n(r, c))) {
        std::ostringstream ss;
        ss << "entry (" << r << "," << c << "): analytic " << a(r, c) << " vs numeric " << n(r, c)
           << "\nanalytic:\n" << a << "\nnumeric:\n" << n;
        return ::testing::AssertionFailure() << ss.str();
      }
  return ::testing::AssertionSuccess();
}

}  // namespace vti::test
