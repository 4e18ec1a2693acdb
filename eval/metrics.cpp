#include "eval/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace vti::eval {

DeltaUnit parse_delta_unit(const std::string& name, const std::string& field) {
  if (name == "f" || name == "frames") return DeltaUnit::kFrames;
  if (name == "m" || name == "meters" || name == "metres") return DeltaUnit::kMeters;
  throw Error("unknown delta unit '" + name + "' (expected m or f)", {"", 0, field});
}

std::string delta_unit_name(DeltaUnit unit) { return unit == DeltaUnit::kFrames ? "f" : "m"; }

double rotation_angle_rad(const Mat3& R) {
  Quat q(R);
  q.normalize();
  const double w = std::abs(q.w());
  return 2.0 * std::atan2(q.vec().norm(), w);
}

IdPairs pairs_by_frames(size_t n, size_t delta, bool all_pairs) {
  require(delta >= 1, "RPE delta in frames must be at least 1", {"", 0, "delta"});
  IdPairs out;
  if (all_pairs) {
    for (size_t i = 0; i + delta < n; ++i) out.emplace_back(i, i + delta);
  } else {
    for (size_t i = 0; i + delta < n; i += delta) out.emplace_back(i, i + delta);
  }
  return out;
}

IdPairs pairs_by_path(const std::vector<Vec3>& p, double delta, double tol, bool all_pairs) {
  require(delta > 0.0, "RPE delta in metres must be positive", {"", 0, "delta"});
  IdPairs out;
  if (p.empty()) return out;
  if (all_pairs) {
    // evo: accumulated_distances (a cumulative sum, left to right), then per i the argmin of
    // |(d[j] - d[i]) - delta| over j > i.
    std::vector<double> dist(p.size(), 0.0);
    for (size_t k = 1; k < p.size(); ++k) dist[k] = dist[k - 1] + (p[k - 1] - p[k]).norm();
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      size_t best = i + 1;
      double best_err = std::abs((dist[i + 1] - dist[i]) - delta);
      for (size_t j = i + 2; j < p.size(); ++j) {
        const double err = std::abs((dist[j] - dist[i]) - delta);
        if (err < best_err) {
          best_err = err;
          best = j;
        }
        // Path length only grows: once past delta by more than the best error, stop.
        if (dist[j] - dist[i] - delta > best_err) break;
      }
      if (best_err > tol) continue;
      out.emplace_back(i, best);
    }
    return out;
  }
  std::vector<size_t> ids;
  double path = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (i > 0) path += (p[i] - p[i - 1]).norm();
    if (path >= delta) {
      ids.push_back(i);
      path = 0.0;
    }
  }
  for (size_t k = 0; k + 1 < ids.size(); ++k) out.emplace_back(ids[k], ids[k + 1]);
  return out;
}

static void check_aligned(const TrajectoryData& gt, const TrajectoryData& est) {
  require(gt.size() == est.size(), "trajectories must have the same number of poses after association (" +
                                       std::to_string(gt.size()) + " vs " + std::to_string(est.size()) + ")");
}

std::vector<double> ape_translation(const TrajectoryData& gt, const TrajectoryData& est) {
  check_aligned(gt, est);
  std::vector<double> e(gt.size());
  for (size_t i = 0; i < gt.size(); ++i) e[i] = (est.poses[i].t - gt.poses[i].t).norm();
  return e;
}

static constexpr double kRadToDeg = 180.0 / M_PI;

std::vector<double> ape_rotation_deg(const TrajectoryData& gt, const TrajectoryData& est) {
  check_aligned(gt, est);
  std::vector<double> e(gt.size());
  for (size_t i = 0; i < gt.size(); ++i) e[i] = rotation_angle_rad(est.poses[i].R.transpose() * gt.poses[i].R) * kRadToDeg;
  return e;
}

/// a^-1 * b for rigid transforms.
static PoseRt relative(const PoseRt& a, const PoseRt& b) {
  const Mat3 Rt = a.R.transpose();
  return {Rt * b.R, Rt * b.t - Rt * a.t};
}

RelativeErrors rpe(const TrajectoryData& gt, const TrajectoryData& est, const IdPairs& pairs) {
  check_aligned(gt, est);
  RelativeErrors out;
  out.trans_m.reserve(pairs.size());
  out.rot_deg.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    require(i < gt.size() && j < gt.size(), "RPE pair index out of range");
    const PoseRt Q_rel = relative(gt.poses[i], gt.poses[j]);
    const PoseRt P_rel = relative(est.poses[i], est.poses[j]);
    const PoseRt E = relative(Q_rel, P_rel);
    out.trans_m.push_back(E.t.norm());
    out.rot_deg.push_back(rotation_angle_rad(E.R) * kRadToDeg);
  }
  return out;
}

}  // namespace vti::eval
