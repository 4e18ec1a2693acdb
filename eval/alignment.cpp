#include "eval/alignment.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "core/common/error.hpp"
#include "eval/stats.hpp"

namespace vti::eval {

AlignMode parse_align_mode(const std::string& name, const std::string& field) {
  if (name == "se3") return AlignMode::kSE3;
  if (name == "sim3") return AlignMode::kSim3;
  if (name == "posyaw") return AlignMode::kPosYaw;
  if (name == "none") return AlignMode::kNone;
  throw Error("unknown alignment '" + name + "' (expected se3, sim3, posyaw or none)", {"", 0, field});
}

std::string align_mode_name(AlignMode mode) {
  switch (mode) {
    case AlignMode::kSE3: return "se3";
    case AlignMode::kSim3: return "sim3";
    case AlignMode::kPosYaw: return "posyaw";
    case AlignMode::kNone: return "none";
  }
  return "none";
}

nlohmann::json Alignment::to_json() const {
  nlohmann::json rot = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rot.push_back({R(r, 0), R(r, 1), R(r, 2)});
  return {{"mode", align_mode_name(mode)}, {"R", rot}, {"t", {t.x(), t.y(), t.z()}}, {"scale", scale}};
}

static void check_sizes(const std::vector<Vec3>& x, const std::vector<Vec3>& y) {
  require(x.size() == y.size(), "alignment needs equally many points (" + std::to_string(x.size()) + " vs " +
                                    std::to_string(y.size()) + ")");
  require(!x.empty(), "alignment needs at least one matched pose");
}

static Vec3 mean_of(const std::vector<Vec3>& v) {
  // numpy's x.mean(axis=1) sums each coordinate pairwise; do the same.
  Vec3 m;
  std::vector<double> c(v.size());
  for (int k = 0; k < 3; ++k) {
    for (size_t i = 0; i < v.size(); ++i) c[i] = v[i][k];
    m[k] = pairwise_sum(c.data(), c.size()) / static_cast<double>(v.size());
  }
  return m;
}

Alignment umeyama(const std::vector<Vec3>& x, const std::vector<Vec3>& y, bool with_scale) {
  check_sizes(x, y);
  const double n = static_cast<double>(x.size());
  const Vec3 mean_x = mean_of(x);
  const Vec3 mean_y = mean_of(y);
  double sigma_x = 0.0;  // (1/n) * ||x - mean_x||_F^2
  Mat3 outer = Mat3::Zero();
  for (size_t i = 0; i < x.size(); ++i) {
    const Vec3 dx = x[i] - mean_x;
    sigma_x += dx.squaredNorm();
    outer += (y[i] - mean_y) * dx.transpose();
  }
  sigma_x /= n;
  const Mat3 cov = outer / n;
  Eigen::JacobiSVD<Mat3> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 d = svd.singularValues();
  int rank = 0;
  for (int k = 0; k < 3; ++k) rank += d[k] > std::numeric_limits<double>::epsilon() ? 1 : 0;
  require(rank >= 2, "degenerate covariance rank " + std::to_string(rank) +
                         ": Umeyama alignment is not possible (points are collinear or identical)");
  const Mat3 U = svd.matrixU();
  const Mat3 V = svd.matrixV();
  Mat3 S = Mat3::Identity();
  if (U.determinant() * V.determinant() < 0.0) S(2, 2) = -1.0;  // keep a proper rotation
  Alignment a;
  a.mode = with_scale ? AlignMode::kSim3 : AlignMode::kSE3;
  a.R = U * S * V.transpose();
  a.scale = with_scale ? (d.asDiagonal() * S).trace() / sigma_x : 1.0;
  a.t = mean_y - a.scale * (a.R * mean_x);
  return a;
}

Alignment align_position_yaw(const std::vector<Vec3>& x, const std::vector<Vec3>& y) {
  check_sizes(x, y);
  const Vec3 mean_x = mean_of(x);
  const Vec3 mean_y = mean_of(y);
  // Minimising sum |y_i - Rz(a) x_i - t|^2 over centred points: d/da = 0 gives
  // tan(a) = sum (x_i cross y_i)_z / sum (x_i . y_i)_xy.
  double s_cross = 0.0, s_dot = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const Vec3 dx = x[i] - mean_x, dy = y[i] - mean_y;
    s_cross += dx.x() * dy.y() - dx.y() * dy.x();
    s_dot += dx.x() * dy.x() + dx.y() * dy.y();
  }
  const double yaw = std::atan2(s_cross, s_dot);
  Alignment a;
  a.mode = AlignMode::kPosYaw;
  a.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  a.t = mean_y - a.R * mean_x;
  return a;
}

Alignment compute_alignment(AlignMode mode, const std::vector<Vec3>& x, const std::vector<Vec3>& y) {
  switch (mode) {
    case AlignMode::kSE3: return umeyama(x, y, false);
    case AlignMode::kSim3: return umeyama(x, y, true);
    case AlignMode::kPosYaw: return align_position_yaw(x, y);
    case AlignMode::kNone: break;
  }
  check_sizes(x, y);
  return Alignment{};
}

void apply_alignment(const Alignment& a, TrajectoryData* traj) {
  for (auto& p : traj->poses) {
    const Vec3 t_scaled = a.scale * p.t;
    p.R = a.R * p.R;
    p.t = a.R * t_scaled + a.t;
  }
}

}  // namespace vti::eval
