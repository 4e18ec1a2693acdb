#pragma once
// Calibration target file calib/target.yaml, in Kalibr's circle-grid form (target_type
// 'circlegrid', targetCols, targetRows, spacingMeters, asymmetricGrid) plus our
// circleDiameterMeters. Point (row r, column c) lies on the board at
//   asymmetric: x = (2 c + r % 2) * spacing, y = r * spacing;   symmetric: x = c * spacing, y = r * spacing
// (OpenCV's object-point layout for findCirclesGrid), z = 0; the board's z axis points away from
// its printed face, so a camera looking at the face along its own +z sees the board at rotation ~I.
#include <string>
#include <vector>

#include "core/geometry/lie.hpp"

namespace vti::io {

struct CircleGridTarget {
  int cols = 4;              ///< circles per row (OpenCV's pattern width)
  int rows = 11;             ///< rows (OpenCV's pattern height)
  double spacing_m = 0.04;   ///< row pitch; circles in one row are 2 * spacing apart (asymmetric)
  double diameter_m = 0.032;
  bool asymmetric = true;

  int size() const { return cols * rows; }
  /// Board coordinates of point i = r * cols + c (z = 0).
  Vec3 point(int i) const;
  std::vector<Vec3> points() const;
  /// Board extent of the circle centres: max x and max y.
  double width() const;
  double height() const;
};

CircleGridTarget read_circle_grid_target(const std::string& path);
void write_circle_grid_target(const std::string& path, const CircleGridTarget& target);

}  // namespace vti::io
