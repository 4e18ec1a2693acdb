// Numeric-vs-analytic Jacobians of the photometric and static-stereo cost functions.
#include <gtest/gtest.h>

#include "core/photometric/affine.hpp"
#include "core/photometric/affine_prior_cost.hpp"
#include "core/photometric/image_pyramid.hpp"
#include "core/photometric/photometric_cost.hpp"
#include "synthetic_images.hpp"
#include "tests/support/test_support.hpp"

namespace vti::photometric {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

CameraModel pinhole(int w, int h) {
  CameraModel c;
  c.width = w;
  c.height = h;
  c.fx = 150;
  c.fy = 150;
  c.cx = w / 2.0 - 0.5;
  c.cy = h / 2.0 - 0.5;
  return c;
}

VectorXd pose_vec(const SE3& T) {
  VectorXd v(7);
  v.head<3>() = T.translation();
  v.tail<4>() = T.so3().coeffs();
  return v;
}
VectorXd pose_plus(const VectorXd& x, const VectorXd& d) {
  const SE3 T(Quat(x[6], x[3], x[4], x[5]), Vec3(x.head<3>()));
  return pose_vec(T * SE3::exp(Vec6(d)));
}
// PlusJacobian, numerically: independent of the lift code under test.
MatrixXd plus_jacobian(const VectorXd& x) {
  return vti::test::numeric_jacobian([&](const VectorXd& d) { return pose_plus(x, d); }, VectorXd::Zero(6), 1e-7);
}

struct Fixture {
  cv::Mat target_img = vti::test::render_texture(200, 160, 1);
  cv::Mat host_img = vti::test::render_texture(200, 160, 2);
  GradientImage target = make_gradient_image(target_img);
  GradientImage host = make_gradient_image(host_img);
  IntensityImage target_view = IntensityImage::of(target_img);
  CameraModel K = pinhole(200, 160);
  PhotometricResidualSettings s;
  Fixture() {
    s.exact_gradient = true;  // makes the chain rule checkable to 1e-5
    s.huber = 9.0;
  }
};

// One host/target pair with a camera offset, the pattern mostly inside the target, and the
// parameter vectors [T_w_bh, T_w_bt, rho, ab_host, ab_target].
struct PoseCase {
  explicit PoseCase(const Fixture& f)
      : cost(make_host_patch(f.host, Vec2(93.3, 77.6), 50.0), f.K, f.K, f.target_view, T_b_c(), T_b_c(), f.s) {
    const SE3 T_w_bh(so3::exp(Vec3(0.1, 0.2, -0.1)), Vec3(1, 2, 0.5));
    const SE3 T_w_bt = T_w_bh * SE3(so3::exp(Vec3(0.02, -0.03, 0.01)), Vec3(0.1, -0.05, 0.08));
    x = {pose_vec(T_w_bh), pose_vec(T_w_bt), VectorXd::Constant(1, 0.4), (VectorXd(2) << 0.1, 3.0).finished(),
         (VectorXd(2) << -0.05, -2.0).finished()};
  }
  static SE3 T_b_c() { return SE3(so3::exp(Vec3(0.01, -0.02, 0.015)), Vec3(0.05, 0.01, -0.02)); }
  PhotometricCost cost;
  std::vector<VectorXd> x;
};

TEST(PhotometricCost, JacobiansMatchNumeric) {
  Fixture f;
  PoseCase pc(f);
  const PhotometricCost& cost = pc.cost;
  std::vector<VectorXd> x = pc.x;
  auto eval = [&](const std::vector<VectorXd>& xs, std::vector<MatrixXd>* J) {
    const double* p[5] = {xs[0].data(), xs[1].data(), xs[2].data(), xs[3].data(), xs[4].data()};
    VectorXd r(8);
    const int sizes[5] = {7, 7, 1, 2, 2};
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jr(5);
    double* jp[5];
    for (int i = 0; i < 5; ++i) {
      Jr[i].resize(8, sizes[i]);
      jp[i] = Jr[i].data();
    }
    EXPECT_TRUE(cost.Evaluate(p, r.data(), J ? jp : nullptr));
    if (J)
      for (int i = 0; i < 5; ++i) J->push_back(Jr[i]);
    return r;
  };
  std::vector<MatrixXd> J;
  const VectorXd r0 = eval(x, &J);
  int nonzero = 0;
  for (int k = 0; k < 8; ++k) nonzero += std::abs(r0[k]) > 1e-9;
  ASSERT_GE(nonzero, 6) << "the pattern should mostly land inside the target";

  for (int b = 0; b < 5; ++b) {
    const bool is_pose = b < 2;
    auto f_b = [&](const VectorXd& xb) {
      auto xs = x;
      xs[b] = xb;
      return eval(xs, nullptr);
    };
    MatrixXd numeric, analytic;
    if (is_pose) {
      numeric = vti::test::numeric_jacobian(f_b, x[b], 1e-7, pose_plus, 6);
      analytic = J[b] * plus_jacobian(x[b]);
    } else {
      numeric = vti::test::numeric_jacobian(f_b, x[b], 1e-7);
      analytic = J[b];
    }
    EXPECT_TRUE(vti::test::jacobians_match(analytic, numeric, 1e-4, 1e-4)) << "block " << b;
    EXPECT_GT(analytic.norm(), 1e-3) << "block " << b << " Jacobian should not vanish";
  }
}

// A reliability weight w_k on pattern pixel k (the estimator's SRW) scales its sqrt gradient
// weight: the residual inside the Huber threshold becomes sqrt(w_k) * r_k, and the Jacobians stay
// exact.
TEST(PhotometricCost, WeightedPatchScalesResidualsAndKeepsExactJacobians) {
  Fixture f;
  f.s.huber = 1e6;  // inside the Huber threshold: the weight is a pure sqrt(w) factor
  const HostPatch plain = make_host_patch(f.host, Vec2(93.3, 77.6), 50.0);
  HostPatch weighted = plain;
  const std::array<double, kPatternSize> w{0.2, 1.0, 3.5, 0.0, 0.7, 2.0, 1.3, 0.05};
  for (int k = 0; k < kPatternSize; ++k) weighted.sqrt_weight[k] *= std::sqrt(w[k]);
  const PhotometricCost a(plain, f.K, f.K, f.target_view, PoseCase::T_b_c(), PoseCase::T_b_c(), f.s);
  const PhotometricCost b(weighted, f.K, f.K, f.target_view, PoseCase::T_b_c(), PoseCase::T_b_c(), f.s);
  PoseCase pc(f);
  const double* p[5] = {pc.x[0].data(), pc.x[1].data(), pc.x[2].data(), pc.x[3].data(), pc.x[4].data()};
  double ra[8], rb[8];
  ASSERT_TRUE(a.Evaluate(p, ra, nullptr));
  ASSERT_TRUE(b.Evaluate(p, rb, nullptr));
  int nonzero = 0;
  for (int k = 0; k < kPatternSize; ++k) {
    EXPECT_NEAR(rb[k], std::sqrt(w[k]) * ra[k], 1e-9 * (1 + std::abs(ra[k]))) << k;
    nonzero += std::abs(ra[k]) > 1e-6;
  }
  ASSERT_GE(nonzero, 6);
  // Jacobians of the weighted cost: rho and both affine blocks, numerically.
  for (int blk : {2, 3, 4}) {
    const int size = blk == 2 ? 1 : 2;
    auto f_b = [&](const VectorXd& xb) {
      auto xs = pc.x;
      xs[blk] = xb;
      const double* q[5] = {xs[0].data(), xs[1].data(), xs[2].data(), xs[3].data(), xs[4].data()};
      VectorXd r(8);
      b.Evaluate(q, r.data(), nullptr);
      return r;
    };
    Eigen::Matrix<double, 8, Eigen::Dynamic, Eigen::RowMajor> J(8, size);
    std::vector<Eigen::Matrix<double, 8, 7, Eigen::RowMajor>> Jp(2);
    Eigen::Matrix<double, 8, 2, Eigen::RowMajor> Jh, Jt;
    Eigen::Matrix<double, 8, 1> Jr;
    double* jac[5] = {Jp[0].data(), Jp[1].data(), Jr.data(), Jh.data(), Jt.data()};
    double r[8];
    ASSERT_TRUE(b.Evaluate(p, r, jac));
    const MatrixXd analytic = blk == 2 ? MatrixXd(Jr) : blk == 3 ? MatrixXd(Jh) : MatrixXd(Jt);
    const MatrixXd numeric = vti::test::numeric_jacobian(f_b, pc.x[blk], 1e-7);
    EXPECT_TRUE(vti::test::jacobians_match(analytic, numeric, 1e-4, 1e-4)) << "block " << blk;
    EXPECT_NEAR(analytic(3, 0), 0.0, 1e-12) << "a zero weight removes the pixel";
  }
}

TEST(PhotometricCost, TangentJacobiansMatchNumeric) {
  // EvaluateTangent (the window solver's path) against numeric tangent derivatives, and its
  // residuals and non-pose Jacobians against Evaluate.
  Fixture f;
  PoseCase pc(f);
  const PhotometricCost& cost = pc.cost;
  std::vector<VectorXd> x = pc.x;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  auto eval = [&](const std::vector<VectorXd>& xs, bool tangent, std::vector<RowMat>* J) {
    const double* p[5] = {xs[0].data(), xs[1].data(), xs[2].data(), xs[3].data(), xs[4].data()};
    const int sizes[5] = {tangent ? 6 : 7, tangent ? 6 : 7, 1, 2, 2};
    J->resize(5);
    double* jp[5];
    for (int i = 0; i < 5; ++i) {
      (*J)[i].resize(8, sizes[i]);
      jp[i] = (*J)[i].data();
    }
    VectorXd r(8);
    EXPECT_TRUE(tangent ? cost.EvaluateTangent(p, r.data(), jp) : cost.Evaluate(p, r.data(), jp));
    return r;
  };
  std::vector<RowMat> Jt, Ja;
  const VectorXd rt = eval(x, true, &Jt), ra = eval(x, false, &Ja);
  EXPECT_EQ(rt, ra);
  for (int b = 2; b < 5; ++b) EXPECT_EQ(Jt[b], Ja[b]) << "block " << b;
  for (int b = 0; b < 2; ++b) {
    auto f_b = [&](const VectorXd& xb) {
      auto xs = x;
      xs[b] = xb;
      std::vector<RowMat> unused;
      return eval(xs, false, &unused);
    };
    const MatrixXd numeric = vti::test::numeric_jacobian(f_b, x[b], 1e-7, pose_plus, 6);
    EXPECT_TRUE(vti::test::jacobians_match(MatrixXd(Jt[b]), numeric, 1e-4, 1e-4)) << "block " << b;
    EXPECT_GT(Jt[b].norm(), 1e-3);
  }
}

// The solver's per-pose-pair path rests on d r / d target = (d r / d host) M with M from the two
// poses alone; and asking for the host block only must give the same host Jacobian.
TEST(PhotometricCost, TargetPoseJacobianIsTheHostsTimesTheRelativePoseMap) {
  Fixture f;
  PoseCase pc(f);
  const auto& x = pc.x;
  const double* p[5] = {x[0].data(), x[1].data(), x[2].data(), x[3].data(), x[4].data()};
  using J86 = Eigen::Matrix<double, 8, 6, Eigen::RowMajor>;
  J86 Jh, Jt, Jh_only;
  double r[8], r_only[8];
  double* both[5] = {Jh.data(), Jt.data(), nullptr, nullptr, nullptr};
  double* host_only[5] = {Jh_only.data(), nullptr, nullptr, nullptr, nullptr};
  ASSERT_TRUE(pc.cost.EvaluateTangent(p, r, both));
  ASSERT_TRUE(pc.cost.EvaluateTangent(p, r_only, host_only));
  EXPECT_EQ(Jh, Jh_only);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(r[k], r_only[k]);
  ASSERT_TRUE(pc.cost.HasRelativePoseMap());
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> M;
  pc.cost.RelativePoseMap(x[0].data(), x[1].data(), M.data());
  const J86 predicted = Jh * M;
  EXPECT_GT(Jt.norm(), 1e-3);
  EXPECT_LT((predicted - Jt).norm(), 1e-9 * Jt.norm()) << "\n" << predicted << "\n\n" << Jt;
}

TEST(PhotometricCost, HuberTransformIsExactHuber) {
  // 0.5 * r'^2 must equal the Huber loss on both sides of the threshold.
  for (double r : {-30.0, -9.5, -3.0, 0.0, 2.0, 9.0, 15.0, 100.0}) {
    double d = 0;
    const double t = vti::photometric::huber_residual(r, 9.0, &d);
    const double huber = std::abs(r) <= 9 ? 0.5 * r * r : 9 * std::abs(r) - 40.5;
    EXPECT_NEAR(0.5 * t * t, huber, 1e-9) << r;
    double dn = (vti::photometric::huber_residual(r + 1e-6, 9.0, &d) - vti::photometric::huber_residual(r - 1e-6, 9.0, &d)) / 2e-6;
    vti::photometric::huber_residual(r, 9.0, &d);
    EXPECT_NEAR(d, dn, 1e-5) << r;
  }
}

TEST(StaticStereoCost, JacobiansMatchNumeric) {
  Fixture f;
  const SE3 T_cr_cl(so3::exp(Vec3(0.005, 0.01, -0.004)), Vec3(-0.3, 0.002, 0.001));
  const HostPatch patch = make_host_patch(f.host, Vec2(120.4, 60.2), 50.0);
  StaticStereoCost cost(patch, f.K, f.K, f.target_view, T_cr_cl, f.s);
  std::vector<VectorXd> x = {VectorXd::Constant(1, 0.25), (VectorXd(2) << 0.02, 1.0).finished(),
                             (VectorXd(2) << 0.1, -4.0).finished()};
  auto eval = [&](const std::vector<VectorXd>& xs, std::vector<MatrixXd>* J) {
    const double* p[3] = {xs[0].data(), xs[1].data(), xs[2].data()};
    VectorXd r(8);
    Eigen::Matrix<double, 8, 1> J0;
    Eigen::Matrix<double, 8, 2, Eigen::RowMajor> J1, J2;
    double* jp[3] = {J0.data(), J1.data(), J2.data()};
    EXPECT_TRUE(cost.Evaluate(p, r.data(), J ? jp : nullptr));
    if (J) *J = {J0, J1, J2};
    return r;
  };
  std::vector<MatrixXd> J;
  eval(x, &J);
  for (int b = 0; b < 3; ++b) {
    auto f_b = [&](const VectorXd& xb) {
      auto xs = x;
      xs[b] = xb;
      return eval(xs, nullptr);
    };
    const MatrixXd numeric = vti::test::numeric_jacobian(f_b, x[b], 1e-7);
    EXPECT_TRUE(vti::test::jacobians_match(J[b], numeric, 1e-4, 1e-4)) << "block " << b;
    EXPECT_GT(J[b].norm(), 1e-3);
  }
}

TEST(PhotometricCost, ZeroResidualAtTruth) {
  // A target rendered from the host by the exact warp of a fronto-parallel plane gives ~0 residual
  // at the true pose and inverse depth, and a clearly larger one at a wrong depth.
  const int w = 200, h = 160;
  CameraModel K = pinhole(w, h);
  const double depth = 4.0;
  const SE3 T_t_h(so3::exp(Vec3(0.0, 0.01, 0.0)), Vec3(0.2, 0.0, 0.0));
  cv::Mat host_img(h, w, CV_32FC1), target_img(h, w, CV_32FC1);
  // Texture painted on the plane z = depth in host coordinates, indexed by metric (X, Y).
  auto plane_tex = [&](double X, double Y) { return vti::test::texture_value(X * 40, Y * 40, 3); };
  const SE3 T_h_t = T_t_h.inverse();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 ray((x - K.cx) / K.fx, (y - K.cy) / K.fy, 1);
      host_img.at<float>(y, x) = plane_tex(ray.x() * depth, ray.y() * depth);
      // Intersect the target ray with the plane in host coordinates.
      const Vec3 o = T_h_t.translation(), d = T_h_t.rotation() * ray;
      const double s = (depth - o.z()) / d.z();
      const Vec3 P = o + s * d;
      target_img.at<float>(y, x) = plane_tex(P.x(), P.y());
    }
  const GradientImage host = make_gradient_image(host_img), target = make_gradient_image(target_img);
  PhotometricResidualSettings s;
  const double ab0[2] = {0, 0};
  double res_true[8], res_wrong[8];
  const HostPatch patch = make_host_patch(host, Vec2(100, 80), 50.0);
  evaluate_pattern(patch, K, K, target, T_t_h, 1.0 / depth, ab0, ab0, s, res_true, nullptr, nullptr, nullptr, nullptr);
  evaluate_pattern(patch, K, K, target, T_t_h, 1.0 / (0.6 * depth), ab0, ab0, s, res_wrong, nullptr, nullptr, nullptr,
                   nullptr);
  double e_true = 0, e_wrong = 0;
  for (int k = 0; k < 8; ++k) {
    e_true += res_true[k] * res_true[k];
    e_wrong += res_wrong[k] * res_wrong[k];
  }
  EXPECT_LT(e_true, 1.0);
  EXPECT_GT(e_wrong, 20.0 * (e_true + 1e-3));
}

}  // namespace
}  // namespace vti::photometric

namespace vti::photometric {
namespace {

TEST(AffinePriorCost, JacobianMatchesNumeric) {
  AffinePriorCost cost(0.1, -2.0, 0.5, 20.0);
  Eigen::VectorXd x(2);
  x << 0.3, 5.0;
  auto f = [&](const Eigen::VectorXd& v) {
    const double* p[1] = {v.data()};
    Eigen::VectorXd r(2);
    cost.Evaluate(p, r.data(), nullptr);
    return r;
  };
  const double* p[1] = {x.data()};
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 2, Eigen::RowMajor> J;
  double* jp[1] = {J.data()};
  ASSERT_TRUE(cost.Evaluate(p, r.data(), jp));
  EXPECT_NEAR(r[0], 0.4, 1e-12);
  EXPECT_NEAR(r[1], 0.35, 1e-12);
  EXPECT_TRUE(vti::test::jacobians_match(J, vti::test::numeric_jacobian(f, x), 1e-8, 1e-6));
}

}  // namespace
}  // namespace vti::photometric

namespace vti::photometric {
namespace {

// Clipped pixels carry no brightness information: with a saturation level, pattern pixels whose
// target (or host) value reaches it are dropped (zero residual and Jacobian rows, not counted).
TEST(PhotometricPattern, SaturatedPixelsAreDropped) {
  const int w = 200, h = 160;
  const CameraModel K = pinhole(w, h);
  cv::Mat host_img = vti::test::render_texture(w, h, 2);
  cv::Mat target_img = vti::test::render_texture(w, h, 1);
  // The right half of the target is clipped at 255; the pattern straddles the boundary.
  target_img(cv::Rect(101, 0, w - 101, h)).setTo(255.0f);
  const GradientImage host = make_gradient_image(host_img), target = make_gradient_image(target_img);
  const HostPatch patch = make_host_patch(host, Vec2(100.0, 80.0), 50.0);
  const double ab0[2] = {0, 0};
  PhotometricResidualSettings off, on;
  on.saturation = 250.0;
  double res_off[8], res_on[8], jr_on[8];
  Eigen::Matrix<double, 8, 3, Eigen::RowMajor> Jp_on;
  const int n_off = evaluate_pattern(patch, K, K, target, SE3(), 0.25, ab0, ab0, off, res_off, nullptr, nullptr,
                                     nullptr, nullptr);
  const int n_on = evaluate_pattern(patch, K, K, target, SE3(), 0.25, ab0, ab0, on, res_on, &Jp_on, jr_on, nullptr,
                                    nullptr);
  EXPECT_EQ(n_off, 8);
  int dropped = 0;
  for (int k = 0; k < kPatternSize; ++k) {
    const double u = 100.0 + kPattern[k][0];
    // Bilinear interpolation reaches 255 only from x = 101 on (x = 100 mixes in pixel 100).
    if (u >= 101.0) {
      ++dropped;
      EXPECT_EQ(res_on[k], 0.0) << k;
      EXPECT_EQ(jr_on[k], 0.0) << k;
      EXPECT_TRUE(Jp_on.row(k).isZero()) << k;
      EXPECT_NE(res_off[k], 0.0) << k;
    } else {
      EXPECT_EQ(res_on[k], res_off[k]) << k;
    }
  }
  EXPECT_GT(dropped, 0);
  EXPECT_LT(dropped, 8);
  EXPECT_EQ(n_on, 8 - dropped);
}

}  // namespace
}  // namespace vti::photometric

namespace vti::photometric {
namespace {

// The prefetch hint: each evaluation records where the pattern centre projected (here checked
// against the projection computed independently), and prefetching never changes a result.
TEST(PhotometricCost, PrefetchRecordsTheCentreAndChangesNothing) {
  Fixture f;
  PoseCase pc(f);
  const auto& x = pc.x;
  const double* p[5] = {x[0].data(), x[1].data(), x[2].data(), x[3].data(), x[4].data()};
  EXPECT_EQ(pc.cost.prefetcher().last_centre(), Vec2(-1, -1));
  pc.cost.Prefetch();  // nothing recorded yet: a no-op
  double r1[8], r2[8];
  ASSERT_TRUE(pc.cost.Evaluate(p, r1, nullptr));
  const SE3 T_w_bh(Quat(x[0][6], x[0][3], x[0][4], x[0][5]), Vec3(x[0].head<3>()));
  const SE3 T_w_bt(Quat(x[1][6], x[1][3], x[1][4], x[1][5]), Vec3(x[1].head<3>()));
  const SE3 T_b_c = PoseCase::T_b_c();
  const Vec3 ray((93.3 - f.K.cx) / f.K.fx, (77.6 - f.K.cy) / f.K.fy, 1.0);
  const Vec3 P = (T_b_c.inverse() * T_w_bt.inverse() * T_w_bh * T_b_c) * (ray / x[2][0]);
  const Vec2 expected(f.K.fx * P.x() / P.z() + f.K.cx, f.K.fy * P.y() / P.z() + f.K.cy);
  EXPECT_NEAR((pc.cost.prefetcher().last_centre() - expected).norm(), 0.0, 1e-3);
  pc.cost.Prefetch();
  ASSERT_TRUE(pc.cost.Evaluate(p, r2, nullptr));
  for (int k = 0; k < 8; ++k) EXPECT_EQ(r1[k], r2[k]) << k;
}

TEST(PhotometricCost, SharedCameraPairGivesTheSameResultInFourCacheLines) {
  Fixture f;
  PoseCase pc(f);
  const auto pair = PhotometricCameraPair::make(f.K, f.K, PoseCase::T_b_c(), PoseCase::T_b_c(), f.s);
  const PhotometricCost shared(make_host_patch(f.host, Vec2(93.3, 77.6), 50.0), pair, f.target_view);
  const auto& x = pc.x;
  const double* p[5] = {x[0].data(), x[1].data(), x[2].data(), x[3].data(), x[4].data()};
  double r1[8], r2[8], J1[8 * 7], J2[8 * 7];
  double* j1[5] = {J1, nullptr, nullptr, nullptr, nullptr};
  double* j2[5] = {J2, nullptr, nullptr, nullptr, nullptr};
  ASSERT_TRUE(pc.cost.Evaluate(p, r1, j1));
  ASSERT_TRUE(shared.Evaluate(p, r2, j2));
  for (int k = 0; k < 8; ++k) EXPECT_EQ(r1[k], r2[k]) << k;
  for (int k = 0; k < 8 * 7; ++k) EXPECT_EQ(J1[k], J2[k]) << k;
  // What the solver prefetches per residual: the object, which must stay small (a regression to
  // per-residual intrinsics and extrinsics would more than double it).
  EXPECT_EQ(shared.FootprintBytes(), static_cast<int>(sizeof(PhotometricCost)));
  EXPECT_LE(sizeof(PhotometricCost), 256u);
  EXPECT_LE(sizeof(StaticStereoCost), 256u);
}

}  // namespace
}  // namespace vti::photometric
