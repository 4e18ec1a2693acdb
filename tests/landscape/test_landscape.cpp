// Residual-landscape math on a synthetic pair with exact poses and depth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/config/config.hpp"
#include "eval/landscape/landscape.hpp"
#include "eval/landscape/landscape_dataset.hpp"
#include "eval/landscape/landscape_output.hpp"
#include "eval/landscape/synthetic_pair.hpp"
#include "tests/support/test_support.hpp"

namespace vti::landscape {
namespace {

LandscapeOptions sweep_options() {
  LandscapeOptions o;
  o.yaw_range_deg = 3.0;
  o.steps = 25;  // 0.25 deg steps
  return o;
}

TEST(Landscape, ArgminIsAtZeroWithinOneStepForEveryCurve) {
  const LandscapeOptions opt = sweep_options();
  const double step = 2 * opt.yaw_range_deg / (opt.steps - 1);
  for (uint32_t seed : {1u, 2u}) {
    SyntheticPairOptions so;
    so.seed = seed;
    const Curves c = sweep({make_synthetic_pair(so)}, opt);
    EXPECT_GT(c.rgb_points, 200);
    EXPECT_GT(c.tir_points, 200);
    for (const auto& name : curve_names()) {
      const CurveStats s = analyse_curve(c.yaw_deg, curve(c, name));
      EXPECT_LE(std::abs(s.argmin_deg), step + 1e-9) << name << " seed " << seed;
      EXPECT_GT(s.max, 1.5 * s.min) << name << ": the curve has a real basin";
      EXPECT_GT(s.curvature, 0.0) << name;
      EXPECT_TRUE(s.bounded) << name;
    }
  }
}

TEST(Landscape, WrongGroundTruthMovesTheMinimum) {
  // The same pair with the target yaw misreported by 1.5 deg: every minimum moves to -1.5 deg.
  // This checks the sign convention of the perturbation and that the sweep can fail.
  const LandscapeOptions opt = sweep_options();
  PairInput pair = make_synthetic_pair({});
  pair.T_w_bt = perturb_yaw(pair.T_w_bt, 1.5 * M_PI / 180.0);
  const Curves c = sweep({pair}, opt);
  for (const auto& name : curve_names())
    EXPECT_NEAR(analyse_curve(c.yaw_deg, curve(c, name)).argmin_deg, -1.5, 0.25 + 1e-9) << name;
}

TEST(Landscape, NoiseOnlyTirKeepsSrwSharpWhileNaiveFlattens) {
  const LandscapeOptions opt = sweep_options();
  SyntheticPairOptions noisy;
  noisy.tir_noise_only = true;
  const Curves clean = sweep({make_synthetic_pair({})}, opt);
  const Curves noise = sweep({make_synthetic_pair(noisy)}, opt);
  const auto st = [&](const Curves& c, const char* n) { return analyse_curve(c.yaw_deg, curve(c, n)); };
  // Pure noise has no basin: the TIR-only curve is flat to a few percent.
  EXPECT_LT(st(noise, "tir").depth, 0.1 * st(clean, "tir").depth);
  // Naive fusion inherits the flat TIR energy: its basin loses much of its depth and curvature.
  EXPECT_LT(st(noise, "naive").depth, 0.7 * st(clean, "naive").depth);
  EXPECT_LT(st(noise, "naive").curvature, 0.8 * st(clean, "naive").curvature);
  // SRW gives the noise frames (low HNR, entropy penalty) almost no weight: the curve stays as
  // deep and as sharp as RGB alone, and clearly sharper than naive fusion on the same data.
  EXPECT_LT(noise.tir_weight, 0.05 * noise.rgb_weight);
  EXPECT_GT(st(noise, "srw").depth, 0.95 * st(noise, "rgb").depth);
  EXPECT_GT(st(noise, "srw").curvature, 0.8 * st(noise, "rgb").curvature);
  EXPECT_GT(st(noise, "srw").curvature, 1.5 * st(noise, "naive").curvature);
  EXPECT_GT(st(noise, "srw").depth, 1.5 * st(noise, "naive").depth);
  EXPECT_LE(std::abs(st(noise, "srw").argmin_deg), 0.25 + 1e-9);
  std::printf("depth clean rgb %.4f tir %.4f naive %.4f srw %.4f | noise rgb %.4f tir %.4f naive %.4f srw %.4f\n",
              st(clean, "rgb").depth, st(clean, "tir").depth, st(clean, "naive").depth, st(clean, "srw").depth,
              st(noise, "rgb").depth, st(noise, "tir").depth, st(noise, "naive").depth, st(noise, "srw").depth);
  std::printf("curvature clean rgb %.4f tir %.4f naive %.4f srw %.4f | noise rgb %.4f tir %.4f naive %.4f srw %.4f\n",
              st(clean, "rgb").curvature, st(clean, "tir").curvature, st(clean, "naive").curvature,
              st(clean, "srw").curvature, st(noise, "rgb").curvature, st(noise, "tir").curvature,
              st(noise, "naive").curvature, st(noise, "srw").curvature);
}

TEST(Landscape, CurveStatisticsOnAnAnalyticParabola) {
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i) {
    x.push_back(-2.0 + 0.1 * i);
    y.push_back(1.0 + std::pow(x.back() - 0.5, 2));
  }
  const CurveStats s = analyse_curve(x, y);
  EXPECT_NEAR(s.argmin_deg, 0.5, 1e-9);
  EXPECT_NEAR(s.min, 1.0, 1e-12);
  EXPECT_NEAR(s.max, 1.0 + 2.5 * 2.5, 1e-9);
  EXPECT_NEAR(s.curvature, 2.0 / s.max, 1e-6);
  // Half height 1 + 3.125: crossing at 0.5 - sqrt(3.125) on the left; the right side ends at 2.0
  // below that height, so the width runs to the sweep's end and is flagged unbounded.
  EXPECT_FALSE(s.bounded);
  EXPECT_NEAR(s.half_width_deg, 2.0 - (0.5 - std::sqrt(3.125)), 0.01);
  std::vector<double> sym;
  for (double xi : x) sym.push_back(xi * xi);
  const CurveStats t = analyse_curve(x, sym);
  EXPECT_TRUE(t.bounded);
  EXPECT_NEAR(t.half_width_deg, 2 * std::sqrt(2.0), 0.01);
}

TEST(Landscape, YawPerturbationRotatesAboutWorldZ) {
  const SE3 T(Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())), Vec3(1, -2, 0.5));
  const SE3 P = perturb_yaw(T, 0.1);
  EXPECT_LT((P.translation() - T.translation()).norm(), 1e-12);
  const Mat3 dR = P.rotation() * T.rotation().transpose();
  EXPECT_NEAR(so3::angle(dR), 0.1, 1e-12);
  EXPECT_LT((so3::log(dR).normalized() - Vec3::UnitZ()).norm(), 1e-9);
}

TEST(Landscape, GroundTruthInterpolation) {
  std::vector<GroundTruthState> gt(2);
  gt[0].t_ns = 0;
  gt[1].t_ns = 100;
  gt[1].T_w_b = SE3(Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ())), Vec3(1, 0, 0));
  const SE3 m = interpolate_groundtruth(gt, 50);
  EXPECT_NEAR(m.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(so3::angle(m.rotation()), 0.1, 1e-12);
  EXPECT_THROW(interpolate_groundtruth(gt, 101), Error);
}

TEST(Landscape, WritesCsvJsonAndPlot) {
  LandscapeOptions opt = sweep_options();
  opt.steps = 13;
  const Curves c = sweep({make_synthetic_pair({})}, opt);
  const std::string dir = test::temp_dir("landscape_out");
  const nlohmann::json j = write_landscape(c, dir, "synthetic", {{"pairs", 1}});
  std::ifstream csv(dir + "/landscape.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "yaw_deg,rgb,tir,naive,srw");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 13);
  const nlohmann::json back = config::read_json_file(dir + "/landscape.json");
  for (const auto& n : curve_names()) {
    EXPECT_TRUE(back["curves"][n].contains("argmin_deg")) << n;
    EXPECT_TRUE(back["curves"][n].contains("curvature")) << n;
    EXPECT_TRUE(back["curves"][n].contains("half_width_deg")) << n;
  }
  EXPECT_GT(std::filesystem::file_size(dir + "/landscape.png"), 5000u);
}

}  // namespace
}  // namespace vti::landscape
