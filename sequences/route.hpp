#pragma once
// The route on the ground plane: straight stretches and constant-curvature arcs, one per
// segment, sampled densely by arc length. The scene is built along it and the trajectory follows it.
#include <vector>

#include "core/geometry/lie.hpp"
#include "sequences/spec.hpp"

namespace vti::sequences {

struct RoutePoint {
  double s = 0;        ///< arc length [m]
  Vec2 xy = Vec2::Zero();
  double heading = 0;  ///< yaw of the tangent [rad], unwrapped
  int segment = 0;
};

class Route {
 public:
  /// `lead_out_m` of straight route is appended after the last segment, so that the scene
  /// continues in front of the cameras when the platform stops.
  static Route build(const SequenceSpec& spec, double lead_out_m = 25.0, double ds = 0.05);

  double length() const { return length_; }  ///< length of the segments (without the lead-out)
  double total_length() const { return points_.back().s; }
  /// Linear interpolation by arc length, clamped to [0, total_length()].
  RoutePoint at(double s) const;
  /// Arc length where segment i starts / ends.
  double segment_start(int i) const { return seg_start_[i]; }
  double segment_end(int i) const { return seg_start_[i + 1]; }
  int segment_count() const { return static_cast<int>(seg_start_.size()) - 1; }
  /// Minimum distance from p to the route polyline (sampled every ~0.5 m).
  double distance_to(const Vec2& p) const;
  const std::vector<RoutePoint>& points() const { return points_; }

 private:
  std::vector<RoutePoint> points_;
  std::vector<double> seg_start_;
  double length_ = 0;
  double ds_ = 0.05;
};

}  // namespace vti::sequences
