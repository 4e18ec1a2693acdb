#include "eval/calib/bias.hpp"

#include <cmath>

namespace vti::calib {

std::vector<Vec2> centre_bias(const CameraModel& model, const SE3& T_c_board, const io::CircleGridTarget& t) {
  constexpr int kRim = 128;
  const double R = 0.5 * t.diameter_m;
  std::vector<Vec2> out(t.size(), Vec2::Zero());
  std::vector<Vec2> rim(kRim);
  for (int i = 0; i < t.size(); ++i) {
    const Vec3 X = t.point(i);
    Vec2 centre;
    if (!model.project(T_c_board * X, &centre)) continue;
    bool ok = true;
    for (int k = 0; k < kRim && ok; ++k) {
      const double a = 2 * M_PI * k / kRim;
      ok = model.project(T_c_board * (X + Vec3(R * std::cos(a), R * std::sin(a), 0)), &rim[k]);
    }
    if (!ok) continue;
    // Centroid of the polygon's area (shoelace), relative to the centre for precision.
    double area = 0;
    Vec2 c = Vec2::Zero();
    for (int k = 0; k < kRim; ++k) {
      const Vec2 p = rim[k] - centre, q = rim[(k + 1) % kRim] - centre;
      const double cr = p.x() * q.y() - q.x() * p.y();
      area += cr;
      c += cr * (p + q);
    }
    if (std::abs(area) < 1e-12) continue;
    out[i] = c / (3.0 * area);
  }
  return out;
}

}  // namespace vti::calib
