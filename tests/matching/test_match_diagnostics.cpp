// What match-eval and bench_matcher measure with: the shared RGB/TIR region the spread grid
// covers, the per-candidate trace (rejection histogram) and the two gate variants it was used
// to compare (relative half-window tolerance, multi-level coarse check).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "core/matching/async_matcher.hpp"
#include "core/matching/cpu_matcher.hpp"
#include "eval/matching/mutual_information.hpp"
#include "eval/matching/prior_scoring.hpp"
#include "eval/matching/rectified_gt.hpp"
#include "eval/matching/shared_region.hpp"
#include "synthetic_rig.hpp"

namespace vti::matching {
namespace {

cv::Mat blobs(int w, int h, uint32_t seed) {
  cv::Mat img(h, w, CV_32F, cv::Scalar(128));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0, w), uy(0, h), ur(4, 22), ui(0, 255);
  for (int i = 0; i < 900; ++i) {
    const cv::Point c(static_cast<int>(ux(rng)), static_cast<int>(uy(rng)));
    cv::circle(img, c, static_cast<int>(ur(rng)), cv::Scalar(ui(rng)), -1, cv::LINE_AA);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
  return img;
}

// Inverted polarity plus noise: a cross-modal copy.
cv::Mat invert_noisy(const cv::Mat& f, uint32_t seed) {
  // A generator of its own: OpenCV's global one would make the noise depend on the tests run before.
  cv::Mat n(f.size(), CV_32F), out;
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0, 3);
  cv::Mat g = 255.0 - f + n;
  g.convertTo(out, CV_8U);
  return out;
}

TEST(SharedRegion, NarrowTirCoversTheMiddleOfTheRgbImage) {
  // Same centre, the TIR's focal length twice the RGB's: it sees the middle half in each axis.
  const CameraCalibration rgb = test::make_pinhole("cam0", 640, 512, 400, 0.0);
  CameraCalibration tir = test::make_pinhole("cam3", 640, 512, 800, 0.0);
  const cv::Rect2d r = shared_region_rgb(rgb, tir, 10.0, 1);
  EXPECT_NEAR(r.x, 160, 2);
  EXPECT_NEAR(r.width, 320, 3);
  EXPECT_NEAR(r.y, 128, 2);
  EXPECT_NEAR(r.height, 256, 3);
  // A baseline along x moves the box by the disparity f_rgb * B / z (here 400 * 0.3 / 2 = 60 px).
  tir.T_b_c = SE3(Quat::Identity(), Vec3(0.3, 0, 0));
  const cv::Rect2d s = shared_region_rgb(rgb, tir, 2.0, 1);
  EXPECT_NEAR(s.x - r.x, 60, 2);
  EXPECT_NEAR(s.width, 320, 3);
  // Nothing in common: the TIR looks the other way.
  tir.T_b_c = SE3(so3::exp(Vec3(0, M_PI, 0)), Vec3::Zero());
  EXPECT_LE(shared_region_rgb(rgb, tir, 10.0).area(), 0.0);
}

TEST(SharedRegion, SpreadIsMeasuredOverTheRegionNotTheImage) {
  const CameraModel cam = test::make_pinhole("cam0", 640, 512, 400, 0.0).model;
  const cv::Rect2d region(160, 128, 320, 256);
  EXPECT_EQ(spread_cell(Vec2(161, 129), region, 640, 512, 4), 0);
  EXPECT_EQ(spread_cell(Vec2(479, 383), region, 640, 512, 4), 15);
  EXPECT_EQ(spread_cell(Vec2(0, 0), region, 640, 512, 4), 0);        // outside: nearest border cell
  EXPECT_EQ(spread_cell(Vec2(639, 511), region, 640, 512, 4), 15);
  EXPECT_EQ(spread_cell(Vec2(161, 129), cv::Rect2d(), 640, 512, 4), 5);  // whole image
  // Priors on an even 8x8 lattice over the region: 4 per cell of the region's 4x4 grid.
  std::vector<MatchPoint> priors;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      MatchPoint p;
      p.uv_rgb = Vec2(region.x + (i + 0.5) * region.width / 8, region.y + (j + 0.5) * region.height / 8);
      p.rho_hat = 0.1;
      priors.push_back(p);
    }
  const cv::Mat depth(512, 640, CV_32F, cv::Scalar(10.0f));
  PriorScoringOptions o;
  o.spread_region = region;
  const PriorScore s = score_priors(priors, depth, cam, o);
  EXPECT_DOUBLE_EQ(s.spread_max_cell_fraction, 1.0 / 16);
  EXPECT_DOUBLE_EQ(s.spread_max_cell_fraction_image, 0.25);  // the middle 4 image cells hold all
  EXPECT_EQ(s.inliers, priors.size());
}

struct Pair {
  cv::Mat left, right;
};
Pair shifted_pair(int d_true, uint32_t seed) {
  const int W = 320, H = 240;
  const cv::Mat tex = blobs(W + d_true, H, seed);
  Pair p;
  tex(cv::Rect(0, 0, W, H)).convertTo(p.left, CV_8U);
  p.right = invert_noisy(tex(cv::Rect(d_true, 0, W, H)).clone(), seed + 1);
  return p;
}

TEST(CandidateTrace, EveryCandidateHasOneFateAndAcceptedOnesAreTheMatches) {
  const Pair p = shifted_pair(15, 11);
  CpuMatcherOptions o;
  int candidates = 0;
  std::vector<CandidateTrace> trace;
  const auto m = match_rectified(p.left, p.right, 2, 60, o, &candidates, cv::Mat(), cv::Mat(), &trace);
  ASSERT_GT(m.size(), 30u);
  ASSERT_EQ(static_cast<int>(trace.size()), candidates);
  std::vector<int> n(static_cast<int>(CandidateFate::kCount), 0);
  for (const auto& t : trace) ++n[static_cast<int>(t.fate)];
  EXPECT_EQ(n[static_cast<int>(CandidateFate::kAccepted)], static_cast<int>(m.size()));
  // The accepted ones carry the match's disparity and their check values.
  size_t k = 0;
  for (const auto& t : trace) {
    if (t.fate != CandidateFate::kAccepted) continue;
    ASSERT_LT(k, m.size());
    EXPECT_EQ(t.left, m[k].left);
    EXPECT_DOUBLE_EQ(t.disparity, m[k].disparity);
    EXPECT_GE(t.support, o.min_support);
    EXPECT_LE(t.coarse_diff, o.coarse_tolerance_px);
    EXPECT_LE(t.split_dev, o.split_tolerance_px);
    ++k;
  }
  // The same matches with and without a trace.
  EXPECT_EQ(match_rectified(p.left, p.right, 2, 60, o).size(), m.size());
  EXPECT_STREQ(candidate_fate_name(CandidateFate::kSplit), "split");
}

TEST(CandidateTrace, RecordsTheSearchsStrongestMinimaBestFirst) {
  // A texture repeating every 24 px: most candidates stop at the uniqueness check, each with
  // rival minima 24 px from its best.
  const int d_true = 15;
  cv::Mat tex, left, right;
  cv::repeat(blobs(24, 240, 11), 1, 15, tex);
  tex(cv::Rect(0, 0, 320, 240)).convertTo(left, CV_8U);
  right = invert_noisy(tex(cv::Rect(d_true, 0, 320, 240)).clone(), 12);
  std::vector<CandidateTrace> trace;
  match_rectified(left, right, 2, 60, CpuMatcherOptions{}, nullptr, cv::Mat(), cv::Mat(), &trace);
  int checked = 0, with_rivals = 0, at_uniqueness = 0, period_rivals = 0;
  for (const auto& t : trace) {
    if (!std::isfinite(t.score)) continue;  // stopped before the uniqueness check
    // The search's best (integer until refined) is the first minimum, at the reported similarity.
    EXPECT_NEAR(t.minima_d[0], t.fate == CandidateFate::kUniqueness ? t.disparity : std::round(t.disparity), 1.0);
    if (t.fate == CandidateFate::kUniqueness) {
      ++at_uniqueness;
      EXPECT_EQ(t.minima_d[0], t.disparity);
      for (int k = 1; k < CandidateTrace::kTraceMinima; ++k)
        if (std::abs(std::abs(t.minima_d[k] - t.minima_d[0]) - 24) <= 1) {
          ++period_rivals;
          break;
        }
      EXPECT_FLOAT_EQ(static_cast<float>(t.minima_score[0]), static_cast<float>(t.score));
    }
    for (int k = 1; k < CandidateTrace::kTraceMinima && std::isfinite(t.minima_d[k]); ++k) {
      EXPECT_LE(t.minima_score[k], t.minima_score[k - 1]);
      EXPECT_NE(t.minima_d[k], t.minima_d[0]);
      with_rivals += k == 1;
    }
    ++checked;
  }
  EXPECT_GT(checked, 30);
  EXPECT_GT(at_uniqueness, 10);
  EXPECT_GE(period_rivals, at_uniqueness / 2);
  EXPECT_GT(with_rivals, 0);
}

TEST(CandidateTrace, FatesOnlyTraceHasTheSameMatchesAndFatesWithoutTheDiagnostics) {
  const Pair p = shifted_pair(15, 13);
  const CpuMatcherOptions o;
  const PreparedImage L = prepare_image(p.left, cv::Mat(), o), R = prepare_image(p.right, cv::Mat(), o);
  std::vector<CandidateTrace> full, fates;
  const auto m_full = match_prepared(L, R, 2, 60, o, nullptr, &full, TraceDetail::kFull);
  const auto m_fates = match_prepared(L, R, 2, 60, o, nullptr, &fates, TraceDetail::kFates);
  ASSERT_EQ(m_full.size(), m_fates.size());
  ASSERT_GT(m_full.size(), 30u);
  for (size_t i = 0; i < m_full.size(); ++i) EXPECT_EQ(m_full[i].disparity, m_fates[i].disparity);
  ASSERT_EQ(full.size(), fates.size());
  int with_minima = 0;
  for (size_t i = 0; i < full.size(); ++i) {
    EXPECT_EQ(full[i].fate, fates[i].fate);
    EXPECT_EQ(full[i].left, fates[i].left);
    EXPECT_TRUE(std::isnan(fates[i].rgb_dark) && std::isnan(fates[i].minima_d[0]));
    with_minima += std::isfinite(full[i].minima_d[0]);
  }
  EXPECT_GT(with_minima, 30);
}

TEST(RectifiedGt, TheRightPixelSeesTheNearestSurface) {
  // Background at d = 10 and a foreground strip at d = 20 over left columns [100, 120).
  cv::Mat dmap(3, 200, CV_32F, cv::Scalar(10.0f));
  dmap(cv::Rect(100, 0, 20, 3)).setTo(20.0f);
  dmap.at<float>(2, 60) = NAN;
  dmap.at<float>(2, 61) = NAN;
  EXPECT_NEAR(gt_disparity_of_right_pixel(dmap, 75.0, 1, 0, 40), 10.0, 1e-9);  // left 85: background only
  EXPECT_NEAR(gt_disparity_of_right_pixel(dmap, 85.5, 1, 0, 40), 20.0, 1e-9);  // left 95.5 (bg) and 105.5 (fg)
  EXPECT_NEAR(gt_disparity_of_right_pixel(dmap, 95.0, 1, 0, 40), 20.0, 1e-9);  // left 105 is fg; bg would need 105 too
  EXPECT_NEAR(gt_disparity_of_right_pixel(dmap, 85.5, 1, 0, 15), 10.0, 1e-9);  // fg outside the range
  EXPECT_TRUE(std::isnan(gt_disparity_of_right_pixel(dmap, 50.5, 2, 0, 40)));  // left 60.5: no GT there
  EXPECT_TRUE(std::isnan(gt_disparity_of_right_pixel(dmap, 50.0, 5, 0, 40)));  // no such row
  // A slanted surface: d = 10 + 0.1 (x - 100); left x lands on x_r where 0.9 x = x_r + 0.
  for (int x = 0; x < 200; ++x) dmap.at<float>(0, x) = static_cast<float>(10 + 0.1 * (x - 100));
  const double x_r = 120.0, x_l = x_r / 0.9;
  EXPECT_NEAR(gt_disparity_of_right_pixel(dmap, x_r, 0, 0, 40), x_l - x_r, 1e-4);
}

TEST(RectifiedGt, DisparityMapOfAFrontoParallelWallIsFbOverZ) {
  const PairGeometry g(test::make_pinhole("cam0", 320, 240, 300, 0.0), test::make_pinhole("cam3", 320, 240, 300, 0.3));
  const StereoRectifier& R = g.rectifier;
  const cv::Mat depth(240, 320, CV_32F, cv::Scalar(6.0f));
  const cv::Mat d = gt_disparity_map(R, R.T_l_r().inverse(), depth, R.valid_left().size());
  int n = 0;
  for (int y = 20; y < d.rows - 20; y += 7)
    for (int x = 40; x < d.cols - 40; x += 9) {
      const float v = d.at<float>(y, x);
      if (!std::isfinite(v)) continue;
      EXPECT_NEAR(v, R.fb() / 6.0, 1e-3) << x << "," << y;
      // The right pixel this left one lands on has the same disparity.
      EXPECT_NEAR(gt_disparity_of_right_pixel(d, x - v, y, 0, 40), v, 1e-3);
      ++n;
    }
  EXPECT_GT(n, 300);
}

TEST(RectifiedGt, SimilarityAtTheTrueShiftIsTheSearchsBest) {
  const int d_true = 9;
  const Pair p = shifted_pair(d_true, 31);
  const CpuMatcherOptions o;
  const PreparedImage L = prepare_image(p.left, cv::Mat(), o), Rt = prepare_image(p.right, cv::Mat(), o);
  int n = 0, best_at_truth = 0;
  for (int y = 40; y < 200; y += 20)
    for (int x = 60; x < 260; x += 20) {
      const double at_truth = similarity_at(L, Rt, x, x - d_true, y);
      if (!std::isfinite(at_truth)) continue;
      double best_other = -2;
      for (int d = 0; d <= 30; ++d)
        if (std::abs(d - d_true) >= 3) best_other = std::max(best_other, similarity_at(L, Rt, x, x - d, y));
      best_at_truth += at_truth > best_other;
      EXPECT_GT(at_truth, 0.5);
      ++n;
    }
  EXPECT_GT(n, 40);
  EXPECT_GE(best_at_truth, n * 9 / 10);
  // Off the descriptor's support: no value.
  EXPECT_TRUE(std::isnan(similarity_at(L, Rt, 2.0, 1.0, 100)));
}

TEST(MutualInformation, APolarityFlipIsStillOneToOneAndTheTrueShiftWins) {
  const int d_true = 11;
  const Pair p = shifted_pair(d_true, 41);  // right: inverted, noisy, shifted by d_true
  cv::Mat left_inverted;
  cv::bitwise_not(p.left, left_inverted);
  EXPECT_NEAR(WindowMutualInformation(p.left, p.left).similarity(100, 100, 100), 1.0, 1e-12);
  // Inverted, one image still determines the other up to where the equalised levels' bin edges
  // fall (not exactly mirrored: equalisation is a CDF, and ties sit on one side).
  const WindowMutualInformation self(p.left, left_inverted);
  EXPECT_GT(self.similarity(100, 100, 100), 0.8);
  EXPECT_LT(self.similarity(100, 140, 100), 0.6);  // another place: mostly independent
  const WindowMutualInformation mi(p.left, p.right);
  int n = 0, best_at_truth = 0;
  for (int y = 40; y < 200; y += 20)
    for (int x = 60; x < 260; x += 20) {
      int best = -1;
      double best_s = -1;
      for (int d = 0; d <= 30; ++d) {
        const double s = mi.similarity(x, x - d, y);
        if (s > best_s) best_s = s, best = d;
      }
      best_at_truth += best == d_true;
      ++n;
    }
  EXPECT_GE(best_at_truth, n * 8 / 10);
  // No value off the image or on a flat window.
  EXPECT_TRUE(std::isnan(mi.similarity(5, 5, 100)));
  const cv::Mat flat(240, 320, CV_8U, cv::Scalar(90));
  EXPECT_TRUE(std::isnan(WindowMutualInformation(flat, p.right).similarity(100, 100, 100)));
}

TEST(CpuMatcherGates, CoarseLevelsOnlyRemoveMatches) {
  const Pair p = shifted_pair(30, 21);
  CpuMatcherOptions base;
  const auto m0 = match_rectified(p.left, p.right, 2, 60, base);
  CpuMatcherOptions lv = base;
  lv.coarse_levels = 2;
  const auto m2 = match_rectified(p.left, p.right, 2, 60, lv);
  ASSERT_GT(m0.size(), 30u);
  EXPECT_LE(m2.size(), m0.size());
  // On one fronto-parallel plane the coarser level agrees away from the border its window
  // (4x the fine one) cannot reach: many matches survive, all correct.
  EXPECT_GT(m2.size(), 0.3 * m0.size()) << m2.size() << " of " << m0.size();
  for (const auto& m : m2) EXPECT_NEAR(m.disparity, 30.0, 1.0);
}

}  // namespace
}  // namespace vti::matching

namespace vti::matching {
namespace {

// Top half: blobs; bottom half: vertical bars with a period of 24 px (a facade's window
// columns), the right image the polarity-flipped, noisy copy shifted by d = 20. The bars also
// match at d = 44.
struct BarsScene {
  static constexpr int kW = 320, kH = 240, kDisparity = 20;
  cv::Mat texture;  // the scene, kW + kDisparity wide (CV_32F)
  cv::Mat left, right;
  BarsScene() {
    texture = blobs(kW + kDisparity, kH, 41);
    for (int y = kH / 2; y < kH; ++y)
      for (int x = 0; x < kW + kDisparity; ++x) texture.at<float>(y, x) = (x % 24) < 10 ? 60.f : 190.f;
    cv::GaussianBlur(texture, texture, cv::Size(0, 0), 0.8);
    texture(cv::Rect(0, 0, kW, kH)).convertTo(left, CV_8U);
    right = invert_noisy(texture(cv::Rect(kDisparity, 0, kW, kH)).clone(), 42);
  }
  /// How many of `ms` lie in the bars more than `margin` rows below their top edge, where both
  /// d = 20 and d = 44 lie inside the image (x - 44 beyond the descriptor window); `wrong` adds
  /// those more than 1 px off the truth.
  static int in_bars(const std::vector<RectifiedMatch>& ms, int margin, int* wrong) {
    int n = 0;
    for (const auto& m : ms) {
      if (!(m.left.y() > kH / 2 + margin && m.left.x() >= 80)) continue;
      ++n;
      *wrong += std::abs(m.disparity - kDisparity) > 1.0;
    }
    return n;
  }
  /// The full-range search alone: the bars are the test, not the gates or growing.
  static CpuMatcherOptions plain() {
    CpuMatcherOptions o;
    o.min_tir_gradient = 0;
    o.grow_rounds = 0;
    return o;
  }
};

}  // namespace
}  // namespace vti::matching

namespace vti::matching {
namespace {

TEST(DenseDescriptor, LargerNgfEdgeScaleDiscountsWeakTexture) {
  // One strong vertical edge; the second image adds weak texture around it.
  // With a larger NGF edge scale the texture weighs less, so the two descriptors agree more.
  // Over several texture draws: the dissimilarity 1 - cos must at least halve.
  cv::Mat a(64, 64, CV_32F, cv::Scalar(60));
  a.colRange(32, 64).setTo(200);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    cv::Mat noise(64, 64, CV_32F);
    cv::RNG(seed).fill(noise, cv::RNG::NORMAL, 0, 30);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.0);  // texture gradients of a few grey levels
    const cv::Mat b = a + noise;
    auto similarity = [&](float eps) {
      const DenseDescriptor da(a, eps), db(b, eps);
      std::vector<float> va(da.size()), vb(db.size());
      EXPECT_GT(da.extract(32, 32, va.data()), 0);
      EXPECT_GT(db.extract(32, 32, vb.data()), 0);
      double s = 0;
      for (int i = 0; i < da.size(); ++i) s += va[i] * vb[i];
      return s;
    };
    const double s4 = similarity(4.f), s16 = similarity(16.f);
    EXPECT_LT(1.0 - s16, 0.5 * (1.0 - s4)) << "seed " << seed << ": " << s4 << " -> " << s16;
  }
  // Still polarity-free at any scale.
  const DenseDescriptor p(a, 16.f), q(255.0 - a, 16.f);
  std::vector<float> vp(p.size()), vq(q.size());
  p.extract(32, 32, vp.data());
  q.extract(32, 32, vq.data());
  double s = 0;
  for (int i = 0; i < p.size(); ++i) s += vp[i] * vq[i];
  EXPECT_GT(s, 0.999);
}

}  // namespace
}  // namespace vti::matching

namespace vti::matching {
namespace {

TEST(CandidateTrace, PipelineReportsTheMatchersRejectionHistogram) {
  const auto geometry = std::make_shared<PairGeometry>(test::make_pinhole("cam0", 320, 240, 300, 0.0),
                                                       test::make_pinhole("cam3", 320, 240, 300, 0.3));
  const int d = 15;
  const cv::Mat tex = blobs(320 + d, 240, 51);
  MatchRequest req;
  req.keyframe_id = 3;
  tex(cv::Rect(0, 0, 320, 240)).convertTo(req.rgb_grey, CV_8U);
  req.tir_8u = invert_noisy(tex(cv::Rect(d, 0, 320, 240)).clone(), 52);
  CpuMatcher matcher;
  const MatchOutput out = run_match_pipeline(matcher, *geometry, TriangulationOptions{}, req);
  ASSERT_GT(out.candidates, 0);
  int total = 0;
  for (const auto& [name, n] : out.candidate_fates) total += n;
  EXPECT_EQ(total, out.candidates);
  ASSERT_TRUE(out.candidate_fates.count("accepted"));
  // Every prior and seed is an accepted or a grown match (some may fall off a raw image).
  EXPECT_GT(out.grown, 0) << "the defaults grow";
  EXPECT_GE(out.candidate_fates.at("accepted") + out.grown, static_cast<int>(out.priors.size() + out.seeds.size()));
  int grown_points = 0;
  for (const auto* points : {&out.priors, &out.seeds})
    for (const auto& p : *points) grown_points += p.grown;
  EXPECT_LE(grown_points, out.grown);
  EXPECT_GT(grown_points, 0);
  EXPECT_GT(out.priors.size(), 20u);
  // match_traced hands out both sides' traces: they are the candidates and the fate counts.
  std::vector<CandidateTrace> rgb_trace, tir_trace;
  const MatchSet set = matcher.match_traced(req, *geometry, &rgb_trace, &tir_trace);
  ASSERT_FALSE(tir_trace.empty());
  EXPECT_EQ(static_cast<int>(rgb_trace.size() + tir_trace.size()), set.candidates);
  std::map<std::string, int> tir_fates;
  for (const auto& t : tir_trace) ++tir_fates[candidate_fate_name(t.fate)];
  EXPECT_EQ(tir_fates, set.tir_side_fates);
}

}  // namespace
}  // namespace vti::matching

namespace vti::matching {
namespace {

TEST(CpuMatcherGrow, GrowingCarriesTheSeedsDisparityIntoARepeatedPattern) {
  // Blobs over vertical bars of period 24 px (BarsScene), which also match at
  // d = 44 inside the search range. The full-range search rejects the bars as ambiguous; growing
  // from the blobs' accepted matches searches them only within 2 px of d = 20.
  const BarsScene scene;
  const CpuMatcherOptions plain = BarsScene::plain();
  CpuMatcherOptions grown = plain;
  grown.grow_rounds = 8;
  int wrong_plain = 0, wrong_grown = 0;
  const auto m_plain = match_rectified_both_sides(scene.left, scene.right, 2, 60, plain);
  const auto m_grown = match_rectified_both_sides(scene.left, scene.right, 2, 60, grown);
  const int bars_plain = BarsScene::in_bars(m_plain, 16, &wrong_plain), bars_grown = BarsScene::in_bars(m_grown, 16, &wrong_grown);
  EXPECT_GT(bars_grown, 10);
  // The default, one round, reaches the bars' first rows (within grow_radius_px of the blobs).
  CpuMatcherOptions one_round = plain;
  one_round.grow_rounds = CpuMatcherOptions{}.grow_rounds;
  ASSERT_EQ(one_round.grow_rounds, 1);
  int wrong_near_plain = 0, wrong_near_one = 0;
  const int near_plain = BarsScene::in_bars(m_plain, 0, &wrong_near_plain);
  const int near_one = BarsScene::in_bars(match_rectified_both_sides(scene.left, scene.right, 2, 60, one_round), 0, &wrong_near_one);
  EXPECT_GT(near_one, near_plain) << near_one << " vs " << near_plain;
  EXPECT_EQ(wrong_near_one, wrong_near_plain);
  EXPECT_GT(bars_grown, 2 * bars_plain) << bars_grown << " vs " << bars_plain << " (wrong " << wrong_plain << ")";
  EXPECT_EQ(wrong_grown, 0);
  // Growing only appends, marked: every plain match is still there, and no grown match (of
  // either side) lands within 2 px of one (the candidates of neighbouring cells may sit side by
  // side, grown or plain).
  ASSERT_GT(m_grown.size(), m_plain.size());
  int grown_tir_side = 0;
  for (size_t i = 0; i < m_grown.size(); ++i) {
    EXPECT_EQ(m_grown[i].grown, i >= m_plain.size()) << i;
    if (i < m_plain.size()) {
      EXPECT_EQ(m_grown[i].left, m_plain[i].left);
      continue;
    }
    grown_tir_side += m_grown[i].tir_side;
    for (size_t j = 0; j < m_plain.size(); ++j) EXPECT_GE((m_grown[i].left - m_grown[j].left).squaredNorm(), 4.0 - 1e-9) << i << " " << j;
  }
  EXPECT_GT(grown_tir_side, 0) << "both sides grow";
}

}  // namespace
}  // namespace vti::matching
