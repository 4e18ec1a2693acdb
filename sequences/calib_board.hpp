#pragma once
// The heated circle-grid calibration board, rendered analytically for one camera: rays from the
// camera model's own unproject, intersected with the board plane, n x n samples per pixel.
// RGB: dark copper circles on a light print. TIR: the circles are heated; the heat spreads into
// the board, so the apparent temperature falls off across the rim as an erfc profile instead of
// a step (the blurred thermal edge), on a board slightly above the room's temperature.
#include <opencv2/core.hpp>
#include <vector>

#include "core/geometry/calibration.hpp"
#include "core/io/calib_target.hpp"

namespace vti::sequences {

struct BoardAppearance {
  double illumination = 0.1;          ///< scene radiance of a white surface (RgbSensor units)
  Vec3 print_rgb{0.80, 0.78, 0.74};   ///< reflectance of the light print
  Vec3 circle_rgb{0.06, 0.05, 0.045}; ///< reflectance of the dark circles
  Vec3 wall_rgb{0.36, 0.34, 0.31};    ///< the wall behind the board
  double margin_m = 0.04;             ///< print around the outer circle centres
  double board_k = 297.0;             ///< board temperature [K]
  double circle_k = 312.0;            ///< heated circles [K]
  double wall_k = 294.5;              ///< background [K]
  double heat_spread_m = 0.0015;      ///< sigma of the erfc rim profile on the board
};

class BoardRenderer {
 public:
  /// `samples`: n x n samples per pixel (box filter of the pixel's area).
  BoardRenderer(const CameraCalibration& cam, int samples);
  /// T_c_board: the board in this camera's frame. Returns CV_32FC3 linear RGB radiance (RGB
  /// cameras) or CV_32F radiometric signal (TIR).
  cv::Mat render(const io::CircleGridTarget& target, const BoardAppearance& look, const SE3& T_c_board) const;

 private:
  Vec2 ray_at(double u, double v) const;  // bilinear in the per-pixel table, extrapolated at the border

  CameraCalibration cam_;
  int samples_;
  int w_, h_;
  std::vector<Vec2> rays_;  // normalised ray (z = 1) at each pixel centre
};

/// Distance on the board from (x, y) to the nearest circle centre.
double nearest_circle_distance(const io::CircleGridTarget& target, double x, double y);

}  // namespace vti::sequences
