// The joint adjustment on projected (not rendered) observations: it recovers the rig, and a
// corrupted view is dropped with its reason.
#include <gtest/gtest.h>

#include <random>

#include "eval/calib/adjust.hpp"
#include "sequences/rig.hpp"

namespace vti::calib {
namespace {

std::vector<CameraData> projected_views(const Calibration& rig, int views, double noise_px, int corrupt_view) {
  const io::CircleGridTarget t;
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<CameraData> cams;
  for (int c : {0, 2}) {
    CameraData cam;
    cam.label = rig.cameras[c].label;
    cam.modality = rig.cameras[c].modality;
    cam.model = rig.cameras[c].model.distortion;
    cam.estimate.width = rig.cameras[c].model.width, cam.estimate.height = rig.cameras[c].model.height;
    cam.frames = views;
    cams.push_back(cam);
  }
  for (int k = 0; k < views; ++k) {
    const double a = 0.6 * std::sin(1.3 * k), b = 0.5 * std::cos(0.7 * k);
    const Mat3 R = (Eigen::AngleAxisd(a, Vec3::UnitX()) * Eigen::AngleAxisd(b, Vec3::UnitY())).toRotationMatrix();
    const SE3 T_c0_board(R, Vec3(-0.05 + 0.02 * (k % 3), -0.45, 1.0 + 0.1 * (k % 4)) - R * Vec3(0.1, 0.25, 0) + Vec3(-0.1, 0.2, 0));
    for (size_t ci = 0; ci < cams.size(); ++ci) {
      const CameraCalibration& cal = rig.camera(cams[ci].label);
      const SE3 T_c_board = cal.T_b_c.inverse() * rig.cameras[0].T_b_c * T_c0_board;
      View v;
      v.frame = k, v.t_ns = k;
      for (int i = 0; i < t.size(); ++i) {
        Vec2 uv;
        EXPECT_TRUE(cal.model.project(T_c_board * t.point(i), &uv));
        EXPECT_TRUE(cal.model.in_image(uv)) << cams[ci].label << " view " << k;
        const double s = (k == corrupt_view && ci == 1) ? 3.0 : noise_px;
        v.measured.push_back(uv + s * Vec2(n(rng), n(rng)));
      }
      v.obs = v.measured;
      cams[ci].views.push_back(v);
    }
  }
  return cams;
}

TEST(CalibAdjust, RecoversTheRigAndDropsACorruptedView) {
  const Calibration rig = sequences::make_rig(1.0);
  const io::CircleGridTarget t;
  std::vector<CameraData> cams = projected_views(rig, 14, 0.05, 6);
  const CalibOptions o;
  for (auto& c : cams) calibrate_camera(c, t, o);
  BoardPoses boards = init_rig(cams);
  solve_joint(cams, boards, t, o);
  EXPECT_EQ(drop_outlier_views(cams, o), 1);
  EXPECT_FALSE(cams[1].views[6].used);
  EXPECT_NE(cams[1].views[6].dropped.find("reprojection RMS"), std::string::npos) << cams[1].views[6].dropped;
  solve_joint(cams, boards, t, o);
  EXPECT_EQ(drop_outlier_views(cams, o), 0);
  const SE3 T_true = rig.camera("cam2").T_b_c.inverse() * rig.cameras[0].T_b_c;
  EXPECT_LT((cams[1].T_c_ref.translation() - T_true.translation()).norm(), 0.003);
  EXPECT_NEAR(cams[1].estimate.fx / rig.camera("cam2").model.fx, 1.0, 0.002);
  EXPECT_NEAR(cams[0].estimate.cx, rig.cameras[0].model.cx, 1.0);
  EXPECT_LT(cams[1].rms_px, 0.1);
}

}  // namespace
}  // namespace vti::calib
