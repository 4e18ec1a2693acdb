#pragma once
// Helpers shared by every test: where the real data lives, and one numeric-vs-analytic
// Jacobian check used for every cost function and camera model.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <functional>
#include <string>

namespace vti::test {

/// ../shared/data relative to the repository (or $VTI_SHARED_DATA). Empty if absent.
std::string shared_data_dir();

/// Path under shared data; the calling test should GTEST_SKIP when it is empty.
std::string shared_data(const std::string& relative);

/// The `vti` program built alongside the tests.
std::string vti_binary();
/// The CMake build folder (bin/, test caches).
std::string build_dir();

/// The whole file as bytes (empty when it cannot be read).
std::string slurp(const std::string& path);

/// A fresh, empty temporary directory for one test (removed at process exit is not promised).
std::string temp_dir(const std::string& name);
/// temp_dir(name + "_" + pid): for a folder that a helper makes for several cases, which CTest
/// runs as parallel processes (a fixed name races: one case removes what another is writing).
std::string process_temp_dir(const std::string& name);

/// Central-difference Jacobian of f at x, where x is perturbed by `plus(x, delta)` (a manifold
/// retraction; default: vector addition).
Eigen::MatrixXd numeric_jacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double step = 1e-6,
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&, const Eigen::VectorXd&)>& plus = nullptr,
    int tangent_dim = -1);

/// Expects |analytic - numeric| <= abs_tol + rel_tol * |numeric| element-wise, and prints both
/// matrices on failure.
::testing::AssertionResult jacobians_match(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric,
                                           double abs_tol = 1e-6, double rel_tol = 1e-5);

}  // namespace vti::test

/// Skips the current test with a message when shared data is missing.
#define VTI_REQUIRE_SHARED_DATA(path_var, relative)                                        \
  const std::string path_var = ::vti::test::shared_data(relative);                        \
  if (path_var.empty()) GTEST_SKIP() << "shared data not found: " << (relative)           \
                                     << " (expected under ../shared/data or $VTI_SHARED_DATA)"
