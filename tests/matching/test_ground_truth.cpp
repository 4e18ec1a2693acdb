// End-to-end geometry of the matching evaluation on a generated sequence (the real rig: diagonal
// cam0-cam3 baseline, TIR focal 763 px against RGB 458 px, equidistant TIR lenses):
//  - the calibration read back from the sequence is the rig the renderer used;
//  - the depth maps are Z-depth in their own camera: cam0's depth, back-projected and moved
//    into cam2, agrees with cam2's own depth map;
//  - exact correspondences (cam0 GT depth projected into cam3) go through the matcher's
//    rectification, search range, triangulation and the evaluation's scoring, and must all come
//    out as priors with inverse depth equal to the ground truth (inlier rate ~100%).
// A failure here is a geometric bug, not a weak matching cost.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/log.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "eval/matching/match_eval.hpp"
#include "core/matching/matching_options.hpp"
#include "core/matching/cpu_matcher.hpp"
#include "core/matching/matcher.hpp"
#include "eval/matching/prior_scoring.hpp"
#include "core/matching/request_images.hpp"
#include "core/matching/triangulation.hpp"
#include "sequences/generate.hpp"
#include "sequences/rig.hpp"
#include "tests/support/test_support.hpp"

namespace vti::matching {
namespace {

constexpr double kScale = 0.25;  // 160x128: the geometry is scale-free, the test stays fast

// A short DAY-OUT at quarter resolution, generated once per test process.
const io::Dataset& tiny_sequence() {
  static const io::Dataset ds = [] {
    sequences::Profile p;
    p.name = "test";
    p.image_scale = kScale;
    p.target_length_m = 3.0;
    p.turn_scale = 0.3;
    p.static_s = 0.2;
    p.ramp_s = 0.5;
    p.max_duration_s = 1.2;
    p.depth_every = 10;
    p.supersample = false;
    p.nuc_startup_s = {5.0, 6.0};
    p.nuc_period_s = 1e9;
    p.nuc_in_fast_turn = false;
    p.contact_sheet_times = 1;
    const auto r = sequences::generate(sequences::sequence_spec("DAY-OUT"), p, test::process_temp_dir("match_gt_seq"), 7,
                                       Logger::silent(), true);
    return io::Dataset::open(r.path);
  }();
  return ds;
}

Vec3 back_project(const CameraModel& cam, const Vec2& uv, double z) {
  Vec3 ray;
  EXPECT_TRUE(cam.unproject(uv, &ray));
  return ray * (z / ray.z());  // Z-depth: scale the ray to z, not to length z
}

TEST(MatchGroundTruth, CalibrationReadBackIsTheRenderedRig) {
  const Calibration& c = tiny_sequence().calibration();
  const Calibration rig = sequences::make_rig(kScale);
  for (const char* label : {"cam0", "cam2", "cam3"}) {
    SCOPED_TRACE(label);
    const CameraCalibration& a = c.camera(label);
    const CameraCalibration* b = nullptr;
    for (const auto& cam : rig.cameras)
      if (cam.label == label) b = &cam;
    ASSERT_NE(b, nullptr);
    EXPECT_NEAR(a.model.fx, b->model.fx, 1e-6);
    EXPECT_NEAR(a.model.cx, b->model.cx, 1e-6);
    EXPECT_NEAR(a.model.cy, b->model.cy, 1e-6);
    EXPECT_EQ(a.model.distortion, b->model.distortion);
    EXPECT_LT((a.T_b_c.translation() - b->T_b_c.translation()).norm(), 1e-6);
    EXPECT_LT((a.T_b_c.rotation() - b->T_b_c.rotation()).norm(), 1e-6);
  }
}

TEST(MatchGroundTruth, DepthMapsAreZDepthOfOneConsistentRig) {
  const io::Dataset& ds = tiny_sequence();
  const auto d0 = ds.depth_frames("cam0"), d2 = ds.depth_frames("cam2");
  ASSERT_FALSE(d0.empty());
  ASSERT_EQ(d0.size(), d2.size());
  const CameraCalibration& c0 = ds.calibration().camera("cam0");
  const CameraCalibration& c2 = ds.calibration().camera("cam2");
  const SE3 T_c2_c0 = c2.T_b_c.inverse() * c0.T_b_c;
  const cv::Mat z0 = io::read_exr_depth(d0.back().path), z2 = io::read_exr_depth(d2.back().path);
  int tested = 0, agree = 0;
  for (int v = 0; v < z0.rows; v += 2)
    for (int u = 0; u < z0.cols; u += 2) {
      const float z = z0.at<float>(v, u);
      // Away from depth edges and grazing far ground, where a pixel's depth is ill-defined.
      if (!(z > 0) || z > 40.f || on_depth_edge(z0, Vec2(u, v), 0.02)) continue;
      const Vec3 X = T_c2_c0 * back_project(c0.model, Vec2(u, v), z);
      Vec2 uv2;
      if (!c2.model.project(X, &uv2) || !c2.model.in_image(uv2, 2.0)) continue;
      const double zg = gt_depth_at(z2, uv2);
      if (zg <= 0 || on_depth_edge(z2, uv2, 0.02)) continue;
      ++tested;
      if (std::abs(X.z() - zg) < 0.01 * zg) ++agree;  // occlusions between the views disagree
    }
  ASSERT_GT(tested, 500);
  EXPECT_GT(agree, 0.97 * tested) << agree << " of " << tested;
}

// The matcher's cameras come from the options: cam0/cam3 of the generated rig is a 0.30 m
// baseline, and a camera the calibration lacks is an error naming the field.
TEST(MatchGroundTruth, TheMatchersCamerasAreConfigured) {
  const Calibration rig = sequences::make_rig(1.0);
  const MatchingOptions mo;
  const PairGeometry g = make_pair_geometry(rig, mo);
  EXPECT_NEAR(g.rectifier.baseline_m(), 0.30, 0.005);
  MatchingOptions bad = mo;
  bad.tir_camera = "cam9";
  try {
    make_pair_geometry(rig, bad);
    ADD_FAILURE() << "tir_camera: no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tir_camera"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cam9"), std::string::npos) << e.what();
  }
}

// match-eval and bench_matcher read each camera's frame into the matcher's 8-bit input alike:
// RGB as grey (16-bit files scaled to 8 bits), thermal counts through Fieldscale.
TEST(RequestImages, RgbIsReadGreyAndThermalThroughFieldscale) {
  const std::string dir = test::temp_dir("request_images");
  cv::Mat bgr(48, 64, CV_8UC3), grey16(48, 64, CV_16U), raw(48, 64, CV_16U);
  cv::randu(bgr, 0, 256);
  cv::randu(grey16, 0, 65536);
  cv::randu(raw, 7000, 9000);
  io::write_png(dir + "/bgr.png", bgr);
  io::write_png(dir + "/grey16.png", grey16);
  io::write_png(dir + "/raw.png", raw);
  cv::Mat grey, grey8;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey16.convertTo(grey8, CV_8U, 1.0 / 256.0);
  thermal::Fieldscale fs, fs_ref;
  const cv::Mat a = read_matcher_image(dir + "/bgr.png", Modality::kRgb, fs);
  ASSERT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(a, grey, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(read_grey_8u(dir + "/grey16.png"), grey8, cv::NORM_INF), 0.0);
  const cv::Mat t = read_matcher_image(dir + "/raw.png", Modality::kThermal, fs);
  ASSERT_EQ(t.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(t, fs_ref.process(raw), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(t, grey8(cv::Rect(0, 0, 64, 48)), cv::NORM_INF), 0.0);
}

TEST(MatchGroundTruth, ExactCorrespondencesBecomeInlierPriors) {
  const io::Dataset& ds = tiny_sequence();
  const auto d0 = ds.depth_frames("cam0");
  ASSERT_FALSE(d0.empty());
  const PairGeometry g(ds.calibration().camera("cam0"), ds.calibration().camera("cam3"));
  const StereoRectifier& rect = g.rectifier;
  const CameraModel& cam0 = rect.left().model;
  const SE3 T_c3_c0 = rect.T_l_r().inverse();
  const cv::Mat z0 = io::read_exr_depth(d0.front().path);
  TriangulationOptions tri;
  tri.min_disparity_px = 0.1;  // at quarter resolution f*B is 34 px: 1 px would cut at 34 m
  tri.max_rel_sigma = 0;       // the precision gate would cut most points at this resolution
  // The matcher's disparity search range (cpu_matcher.cpp) must contain every true disparity.
  const double d_lo = std::max(0.0, rect.fb() / tri.max_depth_m - 1.0), d_hi = rect.fb() / tri.min_depth_m + 1.0;

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> frac(-0.5, 0.5);
  MatchSet set;
  for (int v = 1; v < z0.rows - 1; v += 2)
    for (int u = 1; u < z0.cols - 1; u += 2) {
      // Sub-pixel host positions, like the matcher's; GT depth as the evaluation reads it.
      const Vec2 uv(u + frac(rng), v + frac(rng));
      const double z = gt_depth_at(z0, uv);
      if (z < tri.min_depth_m || z > tri.max_depth_m) continue;
      Correspondence c;
      c.uv_rgb = uv;
      if (!rect.right().model.project(T_c3_c0 * back_project(cam0, uv, z), &c.uv_tir)) continue;
      if (!rect.right().model.in_image(c.uv_tir)) continue;
      set.matches.push_back(c);
    }
  ASSERT_GT(set.matches.size(), 300u);

  std::vector<MatchPoint> priors, seeds;
  triangulate_matches(set, rect, tri, &priors, &seeds);
  EXPECT_EQ(seeds.size(), 0u) << (seeds.empty() ? "" : reject_reason_name(seeds[0].reason));
  for (const auto& p : priors) {
    EXPECT_LT(p.epipolar_error_px, 1e-4);
    EXPECT_LT(p.reprojection_error_px, 1e-3);
    EXPECT_GT(p.disparity_px, d_lo);
    EXPECT_LT(p.disparity_px, d_hi);
  }
  const PriorScore s = score_priors(priors, z0, cam0, PriorScoringOptions{});
  ASSERT_EQ(s.with_gt, priors.size());
  EXPECT_EQ(s.inliers, s.with_gt);
  for (double e : s.rel) EXPECT_LT(e, 1e-4);
  for (double e : s.disparity_error_px) EXPECT_LT(std::abs(e), 1e-3);

  // A disparity 5% too large (a systematic bias) must show up as outliers: the scoring can fail.
  std::vector<MatchPoint> biased = priors;
  for (auto& p : biased) {
    p.rho_hat *= 1.06;
    p.disparity_px *= 1.06;
  }
  const PriorScore b = score_priors(biased, z0, cam0, PriorScoringOptions{});
  EXPECT_EQ(b.inliers, 0u);
  for (double e : b.disparity_error_px) EXPECT_GT(e, 0.0);

  // The TIR side's share is counted with the same inlier rule: exact priors marked as found by
  // the TIR-side search are inliers, biased ones are not.
  std::vector<MatchPoint> mixed = priors;
  size_t marked = 0;
  for (size_t i = 0; i < mixed.size(); i += 2, ++marked) {
    if (i % 4 == 0) mixed[i] = biased[i];  // every other marked prior is wrong
    mixed[i].tir_side = true;
  }
  const PriorScore m = score_priors(mixed, z0, cam0, PriorScoringOptions{});
  EXPECT_EQ(m.tir_side, marked);
  EXPECT_EQ(m.tir_side_with_gt, marked);
  EXPECT_EQ(m.tir_side_inliers, marked / 2);
}

TEST(MatchEval, WritesTheIssuesKeysAPerPairRecordAndTheFigure) {
  // `vti match-eval` on the tiny sequence: the top-level keys and per-pair fields the issue
  // names, one record per evaluated pair, the per-prior CSV and the PNG.
  const io::Dataset& ds = tiny_sequence();
  const std::string out = test::process_temp_dir("match_eval_out");
  MatchEvalOptions eval;
  eval.quiet = true;
  const nlohmann::json j = run_match_eval(ds.root(), out, MatchingOptions{}, eval, Logger::silent());
  for (const char* key : {"priors_per_pair_median", "prior_inlier_rate", "median_rel_depth_error", "latency_ms_median", "pairs"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j["pairs"].is_array());
  ASSERT_GT(j["pairs"].size(), 0u);
  EXPECT_EQ(j["pairs"].size(), j["pairs_evaluated"].get<size_t>());
  int candidates = 0;
  size_t tir_side_priors = 0;
  for (const auto& p : j["pairs"]) {
    candidates += p["candidates"].get<int>();
    for (const char* key : {"n_priors", "n_seeds", "inlier_rate", "median_rel_depth_error", "latency_ms"})
      EXPECT_TRUE(p.contains(key)) << key;
    EXPECT_GT(p["latency_ms"].get<double>(), 0.0);
    // The matcher's rejection histogram covers every candidate it tried (both sides).
    int fates = 0, tir_fates = 0;
    for (const auto& [name, n] : p["candidate_fates"].items()) fates += n.get<int>();
    EXPECT_EQ(fates, p["candidates"].get<int>());
    // The TIR side's share: part of every fate count, its priors part of the pair's.
    for (const auto& [name, n] : p["tir_side_candidate_fates"].items()) {
      tir_fates += n.get<int>();
      EXPECT_LE(n.get<int>(), p["candidate_fates"][name].get<int>()) << name;
    }
    EXPECT_GT(tir_fates, 0) << "the defaults search TIR-side candidates";
    EXPECT_LT(tir_fates, fates);
    EXPECT_LE(p["n_priors_tir_side"].get<size_t>(), p["n_priors"].get<size_t>());
    tir_side_priors += p["n_priors_tir_side"].get<size_t>();
  }
  EXPECT_EQ(j["tir_side_priors"].get<size_t>(), tir_side_priors);
  // The per-prior CSV marks the same priors.
  std::ifstream csv(out + "/match_priors.csv");
  std::string line;
  std::getline(csv, line);
  // The last two columns: tir_side, grown.
  auto last_two = [](const std::string& l) {
    const size_t b = l.rfind(','), a = l.rfind(',', b - 1);
    return std::make_pair(l.substr(a + 1, b - a - 1), l.substr(b + 1));
  };
  EXPECT_EQ(last_two(line), std::make_pair(std::string("tir_side"), std::string("grown")));
  size_t rows = 0, tir_rows = 0, grown_rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    tir_rows += last_two(line).first == "1";
    grown_rows += last_two(line).second == "1";
  }
  EXPECT_EQ(grown_rows, j["grown_priors"].get<size_t>());
  EXPECT_EQ(tir_rows, tir_side_priors);
  EXPECT_GE(rows, tir_rows);
  EXPECT_GT(candidates, 0);
  EXPECT_EQ(j["matcher"], "cpu-ngf2");
  for (const char* file : {"match_eval.json", "match_eval.png", "match_eval_pairs.png", "match_priors.csv"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
}

// --first-pair / --max-pairs pick a stretch of a route: the pair they name and no other.
TEST(MatchEval, FirstPairStartsTheStretch) {
  const io::Dataset& ds = tiny_sequence();
  MatchEvalOptions eval;
  eval.quiet = true;
  eval.max_pairs = 1;
  const nlohmann::json first = run_match_eval(ds.root(), test::process_temp_dir("match_eval_first0"), MatchingOptions{}, eval, Logger::silent());
  eval.first_pair = 1;
  const nlohmann::json second = run_match_eval(ds.root(), test::process_temp_dir("match_eval_first1"), MatchingOptions{}, eval, Logger::silent());
  ASSERT_EQ(first["pairs"].size(), 1u);
  ASSERT_EQ(second["pairs"].size(), 1u);
  EXPECT_EQ(second["first_pair"], 1);
  EXPECT_GT(second["pairs"][0]["t_ns"].get<int64_t>(), first["pairs"][0]["t_ns"].get<int64_t>());
  eval.first_pair = 100000;
  EXPECT_THROW(run_match_eval(ds.root(), test::process_temp_dir("match_eval_first_past"), MatchingOptions{}, eval, Logger::silent()), Error);
}

}  // namespace
}  // namespace vti::matching
