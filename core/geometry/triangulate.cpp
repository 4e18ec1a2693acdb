#include "core/geometry/triangulate.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace vti {

bool triangulate_dlt(const Vec3& ray_a, const Vec3& ray_b, const SE3& T_a_b, Vec3* p_a) {
  // Each view gives two rows of A X = 0 from x cross (P X) = 0, with the rays normalised to z = 1
  // (homogeneous normalised image coordinates) so the rows are equally scaled.
  if (ray_a.z() <= 1e-12 || ray_b.z() <= 1e-12) return false;
  const Vec3 xa = ray_a / ray_a.z(), xb = ray_b / ray_b.z();
  const Eigen::Matrix<double, 3, 4> Pa = Eigen::Matrix<double, 3, 4>::Identity();
  const Eigen::Matrix<double, 3, 4> Pb = T_a_b.inverse().matrix3x4();
  Eigen::Matrix4d A;
  A.row(0) = xa.x() * Pa.row(2) - Pa.row(0);
  A.row(1) = xa.y() * Pa.row(2) - Pa.row(1);
  A.row(2) = xb.x() * Pb.row(2) - Pb.row(0);
  A.row(3) = xb.y() * Pb.row(2) - Pb.row(1);
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X[3]) < 1e-12) return false;  // point at infinity
  *p_a = X.head<3>() / X[3];
  return p_a->allFinite();
}

Triangulation triangulate(const CameraModel& cam_a, const Vec2& uv_a, const CameraModel& cam_b, const Vec2& uv_b,
                          const SE3& T_a_b, double sigma_px, const TriangulationOptions& options) {
  Triangulation out;
  Vec3 ray_a, ray_b;
  if (!cam_a.unproject(uv_a, &ray_a) || !cam_b.unproject(uv_b, &ray_b)) return out;
  const Vec3 dir_a = ray_a.normalized();
  const Vec3 dir_b_in_a = (T_a_b.so3() * ray_b).normalized();
  out.parallax_deg = std::acos(std::clamp(dir_a.dot(dir_b_in_a), -1.0, 1.0)) * 180.0 / M_PI;
  if (out.parallax_deg < options.min_parallax_deg) return out;

  Vec3 p;
  if (!triangulate_dlt(ray_a, ray_b, T_a_b, &p)) return out;
  const SE3 T_b_a = T_a_b.inverse();

  // Gauss-Newton on r = [proj_a(p) - uv_a; proj_b(T_b_a p) - uv_b], the maximum-likelihood point
  // under isotropic pixel noise; the DLT minimises an algebraic error instead.
  Eigen::Matrix<double, 4, 3> J;
  Eigen::Vector4d r;
  auto evaluate = [&](const Vec3& x) {
    Vec2 pa, pb;
    Mat23 Ja, Jb;
    if (!cam_a.project(x, &pa, &Ja) || !cam_b.project(T_b_a * x, &pb, &Jb)) return false;
    r.head<2>() = pa - uv_a;
    r.tail<2>() = pb - uv_b;
    J.topRows<2>() = Ja;
    J.bottomRows<2>() = Jb * T_b_a.rotation();
    return true;
  };
  if (!evaluate(p)) return out;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Vec3 step = (J.transpose() * J).ldlt().solve(-J.transpose() * r);
    if (!step.allFinite()) break;
    const Vec3 cand = p + step;
    const double cost = r.squaredNorm();
    if (!evaluate(cand) || r.squaredNorm() > cost) {
      evaluate(p);  // restore J and r at the accepted point
      break;
    }
    p = cand;
    if (step.norm() < 1e-12 * std::max(1.0, p.norm())) break;
  }

  out.reprojection_px = std::max(r.head<2>().norm(), r.tail<2>().norm());
  if (p.z() <= 0 || (T_b_a * p).z() <= 0 || out.reprojection_px > options.max_reprojection_px) return out;

  // First-order propagation: cov(p) = sigma^2 (J^T J)^-1; rho = 1/z, d rho / d p = (0, 0, -1/z^2).
  const Mat3 H = J.transpose() * J;
  Eigen::FullPivLU<Mat3> lu(H);
  if (!lu.isInvertible()) return out;
  out.cov_p_a = sigma_px * sigma_px * lu.inverse();
  out.p_a = p;
  out.depth = p.z();
  out.inv_depth = 1.0 / p.z();
  out.depth_sigma = std::sqrt(std::max(0.0, out.cov_p_a(2, 2)));
  out.inv_depth_sigma = out.depth_sigma / (p.z() * p.z());
  out.ok = true;
  return out;
}

}  // namespace vti
