// The backend's side of the map export: gathers the window's exported points (window_export.cpp).
#include "core/estimator/backend.hpp"

namespace vti::estimator {

void Backend::collect_exported_points() {
  auto pts = window_.take_exported_points();
  // Mono before its IMU initialisation: the window is up to scale and in a visual frame.
  if (!metric()) return;
  points_.insert(points_.end(), pts.begin(), pts.end());
}

std::vector<io::MapPointRecord> Backend::take_points() {
  window_.export_remaining();
  collect_exported_points();
  return std::move(points_);
}

}  // namespace vti::estimator
