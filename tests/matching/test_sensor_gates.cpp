// The sensor-aware checks of the CPU matcher on synthetic pairs with a known answer: the noise
// estimate itself, the noise-relative candidate floor (weak edges in a noisy image are rejected,
// strong ones kept), the clipped-window check (a saturated blob whose outline sits at a
// different disparity in each image), the cost-curvature floor (exactly the sharp minima kept)
// and the TIR-side candidates (right disparities, no duplicates, the RGB noise floor kept).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/source_dir.hpp"
#include "core/config/config.hpp"
#include "core/matching/cpu_matcher.hpp"
#include "core/matching/matching_options.hpp"
#include "synthetic_rig.hpp"

namespace vti::matching {
namespace {

// Piecewise-constant blobs with grey levels in [lo, hi], slightly smoothed; `bimodal` pushes
// the levels to the two ends of the range (every edge strong).
cv::Mat blobs(int w, int h, uint32_t seed, float lo, float hi, bool bimodal = false) {
  cv::Mat img(h, w, CV_32F, cv::Scalar(0.5 * (lo + hi)));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0, w), uy(0, h), ur(4, 22), ui(lo, hi);
  for (int i = 0; i < 900; ++i) {
    const cv::Point c(static_cast<int>(ux(rng)), static_cast<int>(uy(rng)));
    float v = ui(rng);
    if (bimodal) v = v < 0.5f * (lo + hi) ? lo + 0.1f * (v - lo) : hi - 0.1f * (hi - v);
    if (i % 2)
      cv::circle(img, c, static_cast<int>(ur(rng)), cv::Scalar(v), -1, cv::LINE_AA);
    else
      cv::rectangle(img, cv::Rect(c.x, c.y, static_cast<int>(ur(rng) * 1.5), static_cast<int>(ur(rng))), cv::Scalar(v), -1);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
  return img;
}

cv::Mat add_noise(const cv::Mat& f, double sigma, uint32_t seed) {
  cv::Mat n(f.size(), CV_32F), out;
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0.0, sigma);
  cv::Mat(f + n).convertTo(out, CV_8U);
  return out;
}

// Thermal-like rendering of the same scene: inverted polarity and a nonlinear response (float).
cv::Mat thermal_response(const cv::Mat& f) {
  cv::Mat out(f.size(), CV_32F);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) out.at<float>(y, x) = 30.f + 200.f * std::pow(1.f - f.at<float>(y, x) / 255.f, 1.6f);
  return out;
}

// The defaults with the three sensor-aware checks off: each test turns on only its own.
CpuMatcherOptions without_sensor_checks() {
  CpuMatcherOptions o;
  o.noise_snr_rgb = 0;
  o.max_clipped_fraction = 1.0;
  o.min_curvature = 0;
  o.min_support = 0;  // judge the candidates themselves, not their neighbours
  return o;
}

TEST(NoiseEstimate, MeasuresAddedNoiseAndIgnoresEdges) {
  // Strong structure, no noise: the estimate must stay near the 8-bit quantisation level, far
  // below the noise added next; with noise it must find the added sigma.
  const cv::Mat tex = blobs(320, 240, 1, 0, 255);
  cv::Mat clean;
  tex.convertTo(clean, CV_8U);
  EXPECT_LT(estimate_noise_sigma(clean), 1.0);
  for (double sigma : {2.0, 5.0, 10.0}) {
    const double est = estimate_noise_sigma(add_noise(tex, sigma, 3));
    EXPECT_NEAR(est, sigma, 0.2 * sigma) << sigma;
  }
  // The validity mask restricts it: a noisy half outside the mask does not count.
  cv::Mat half = clean.clone();
  add_noise(tex, 10.0, 4)(cv::Rect(160, 0, 160, 240)).copyTo(half(cv::Rect(160, 0, 160, 240)));
  cv::Mat valid(240, 320, CV_8U, cv::Scalar(0));
  valid.colRange(0, 150).setTo(255);
  EXPECT_LT(estimate_noise_sigma(half, valid), 1.0);
  EXPECT_GT(estimate_noise_sigma(half), 1.5);  // a median over both halves
}

TEST(CpuMatcher, NoiseRelativeFloorRejectsWeakEdgesInANoisyImageAndKeepsStrongOnes) {
  // Left half: strong blobs (grey levels near 0 or 255); right half: weak blobs (100..160). Under pixel
  // noise sigma 4 (a dark RGB frame) the weak edges are a few noise sigmas strong: the floor
  // must reject them and keep the strong ones. Without noise the same weak edges are clean
  // structure and must pass the same floor: it follows the image's noise, not a fixed level.
  const int W = 320, H = 240, d_true = 14, split_x = 160;
  cv::Mat scene = blobs(W + d_true, H, 11, 0, 255, true);
  blobs(W + d_true, H, 12, 100, 160).colRange(split_x, W + d_true).copyTo(scene.colRange(split_x, W + d_true));
  auto pair = [&](double sigma, cv::Mat* l, cv::Mat* r) {
    *l = add_noise(scene(cv::Rect(0, 0, W, H)), sigma, 13);
    *r = add_noise(thermal_response(scene(cv::Rect(d_true, 0, W, H)).clone()), sigma, 14);
  };
  CpuMatcherOptions off = without_sensor_checks();
  off.min_tir_gradient = 4;  // the weak half's thermal edges are weaker still
  CpuMatcherOptions on = off;
  on.noise_snr_rgb = 6.0;
  auto count = [&](const std::vector<RectifiedMatch>& m, int* weak_n, int* strong_n, int* strong_good) {
    *weak_n = *strong_n = *strong_good = 0;
    for (const auto& x : m) {
      if (x.left.x() >= split_x + 12) ++*weak_n;
      if (x.left.x() < split_x - 12) {
        ++*strong_n;
        *strong_good += std::abs(x.disparity - d_true) <= 1.0;
      }
    }
  };
  cv::Mat left, right;
  pair(4.0, &left, &right);
  int w0, s0, g0, w1, s1, g1;
  count(match_rectified(left, right, 2, 40, off), &w0, &s0, &g0);
  count(match_rectified(left, right, 2, 40, on), &w1, &s1, &g1);
  EXPECT_GT(w0, 5) << "without the floor the weak half must produce matches, else this test cannot fail";
  EXPECT_EQ(w1, 0) << "weak edges a few noise sigmas strong must not become matches";
  EXPECT_GE(s1, 0.5 * s0) << "strong edges must be kept: " << s1 << " of " << s0;
  ASSERT_GT(s1, 30);
  EXPECT_GT(g1, 0.95 * s1);
  // The same scene without noise: the weak edges are then clean and pass the same floor.
  pair(0.0, &left, &right);
  int wc, sc, gc;
  count(match_rectified(left, right, 2, 40, on), &wc, &sc, &gc);
  EXPECT_GT(wc, 5) << "a noise-free image must keep its weak edges";
}

// A fronto-parallel scene at a known disparity seen by identical pinholes 0.3 m apart (the
// rectification is the identity): RGB `rgb`, TIR `tir`, both already shifted by d.
struct PlanePair {
  std::shared_ptr<PairGeometry> geometry = std::make_shared<PairGeometry>(test::make_pinhole("cam0", 320, 240, 300, 0.0),
                                                                          test::make_pinhole("cam3", 320, 240, 300, 0.3));
  int d = static_cast<int>(std::lround(geometry->rectifier.fb() / 6.0));
  MatchRequest request(const cv::Mat& scene, double rgb_noise, double tir_noise) const {
    MatchRequest req;
    req.keyframe_id = 1;
    req.rgb_grey = add_noise(scene(cv::Rect(0, 0, 320, 240)), rgb_noise, 31);
    req.tir_8u = add_noise(thermal_response(scene(cv::Rect(d, 0, 320, 240)).clone()), tir_noise, 32);
    return req;
  }
};

TEST(CpuMatcher, TirSideCandidatesAddMatchesAtTheTrueDisparityAndNoDuplicates) {
  const PlanePair pp;
  const MatchRequest req = pp.request(blobs(320 + pp.d, 240, 21, 0, 255), 1.0, 1.0);
  CpuMatcherOptions rgb_only, both;
  rgb_only.tir_candidates = false;
  both.tir_candidates = true;
  rgb_only.grow_rounds = both.grow_rounds = 0;  // the first pass's two sides (growing appends to both)
  const MatchSet a = CpuMatcher(rgb_only).match(req, *pp.geometry);
  const MatchSet b = CpuMatcher(both).match(req, *pp.geometry);
  EXPECT_TRUE(a.tir_side_fates.empty());
  ASSERT_GT(a.matches.size(), 40u);
  ASSERT_GE(b.matches.size(), a.matches.size() + 10) << "the TIR side must add matches of its own";
  EXPECT_GT(b.tir_side_fates.at("accepted"), 0);
  for (size_t i = 0; i < b.matches.size(); ++i) {
    const Correspondence& m = b.matches[i];
    // Identity rectification: the disparity is the column difference of the raw pixels. A
    // mirrored coordinate or a sign slip in the swapped search puts it far off.
    EXPECT_NEAR(m.uv_rgb.x() - m.uv_tir.x(), pp.d, 1.0) << "match " << i;
    EXPECT_NEAR(m.uv_rgb.y(), m.uv_tir.y(), 0.5);
    if (i < a.matches.size()) {
      EXPECT_EQ(m.uv_rgb, a.matches[i].uv_rgb) << "the RGB-side matches come first, unchanged";
      continue;
    }
    for (size_t j = 0; j < a.matches.size(); ++j)
      ASSERT_GE((m.uv_rgb - a.matches[j].uv_rgb).norm(), 2.0) << "TIR-side match " << i << " duplicates RGB-side match " << j;
  }
}

TEST(CpuMatcher, MirroredPreparedImageEqualsThePreparedMirroredImage) {
  // The TIR-side search takes mirrored() views of the prepared pair: masks and the noise
  // estimate exactly as if the mirrored image had been prepared, the gradients up to rounding
  // (g_x negated), and the source left untouched (a shallow copy would be flipped in place).
  const cv::Mat img = add_noise(blobs(200, 120, 31, 0, 255), 3.0, 32);
  cv::Mat valid(img.size(), CV_8U, cv::Scalar(0)), flipped, flipped_valid;
  valid(cv::Rect(10, 5, 150, 100)).setTo(255);  // off-centre: a wrong flip shows
  cv::flip(img, flipped, 1);
  cv::flip(valid, flipped_valid, 1);
  const CpuMatcherOptions o;
  const PreparedImage source = prepare_image(img, valid, o);
  const cv::Mat before = source.image.clone(), gx_before = source.gx.clone();
  const PreparedImage m = source.mirrored(), direct = prepare_image(flipped, flipped_valid, o);
  EXPECT_EQ(cv::norm(source.image, before, cv::NORM_INF), 0) << "mirrored() changed its source";
  EXPECT_EQ(cv::norm(source.gx, gx_before, cv::NORM_INF), 0) << "mirrored() changed its source";
  EXPECT_EQ(cv::norm(m.image, direct.image, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(m.valid, direct.valid, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(m.inner, direct.inner, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(m.inner), 1000);
  EXPECT_EQ(m.noise_sigma, direct.noise_sigma);
  EXPECT_GT(m.noise_sigma, 1.0);
  EXPECT_LT(cv::norm(m.gx, direct.gx, cv::NORM_INF), 1e-3);
  EXPECT_LT(cv::norm(m.gy, direct.gy, cv::NORM_INF), 1e-3);
  EXPECT_GT(cv::norm(direct.gx, cv::NORM_INF), 10.0);
  ASSERT_EQ(m.descriptor->size(), direct.descriptor->size());
}

TEST(CpuMatcher, TirSideCandidatesKeepTheRgbNoiseFloor) {
  // Strong blobs left of x = 160, weak ones right of it; the RGB is noisy (sigma 4, a dark
  // frame), the TIR clean. TIR-side candidates find the weak half's thermal edges; the RGB
  // edges they are matched to are a few RGB noise sigmas strong, which the RGB noise floor must
  // still reject (the floors follow the modality, not the side of the search).
  const PlanePair pp;
  const int split_x = 160;
  cv::Mat scene = blobs(320 + pp.d, 240, 11, 0, 255, true);
  blobs(320 + pp.d, 240, 12, 100, 160).colRange(split_x, 320 + pp.d).copyTo(scene.colRange(split_x, 320 + pp.d));
  const MatchRequest req = pp.request(scene, 4.0, 0.0);
  CpuMatcherOptions floor_on = without_sensor_checks();
  floor_on.min_tir_gradient = 4;
  floor_on.tir_candidate_gradient = 4;  // the weak half's thermal edges become TIR-side candidates
  floor_on.noise_snr_rgb = 6.0;
  floor_on.tir_candidates = true;
  CpuMatcherOptions floor_off = floor_on;
  floor_off.noise_snr_rgb = 0;
  auto weak_half = [&](const CpuMatcherOptions& o, int* strong) {
    int weak = 0;
    *strong = 0;
    for (const auto& m : CpuMatcher(o).match(req, *pp.geometry).matches) {
      weak += m.uv_rgb.x() >= split_x + 12;
      *strong += m.uv_rgb.x() < split_x - 12;
    }
    return weak;
  };
  int strong_on = 0, strong_off = 0;
  EXPECT_GT(weak_half(floor_off, &strong_off), 5) << "without the floor the weak half must match, else this test cannot fail";
  EXPECT_EQ(weak_half(floor_on, &strong_on), 0);
  EXPECT_GT(strong_on, 30) << "the strong half keeps its matches";
}

TEST(CpuMatcher, ClippedWindowCheckRejectsSaturatedOutlines) {
  // A saturated blob (255, no structure inside) whose outline is at another disparity in each
  // image (glare: the two sensors clip different things at different places). Its outline is a
  // strong, well-matching edge at the wrong disparity.
  const int W = 320, H = 240, d_true = 12, d_glare = 30;
  const cv::Mat tex = blobs(W + d_glare, H, 21, 20, 230);
  cv::Mat lf = tex(cv::Rect(0, 0, W, H)).clone(), rf = thermal_response(tex(cv::Rect(d_true, 0, W, H)).clone());
  // A flat disc around it (at the true disparity, as in the scene) so the outline is the only
  // structure its windows see.
  const cv::Point c(200, 120);
  cv::circle(lf, c, 50, cv::Scalar(100), -1);
  cv::circle(rf, cv::Point(c.x - d_true, c.y), 50, cv::Scalar(150), -1);
  cv::circle(lf, c, 20, cv::Scalar(255), -1);
  cv::circle(rf, cv::Point(c.x - d_glare, c.y), 20, cv::Scalar(255), -1);
  cv::Mat left, right;
  lf.convertTo(left, CV_8U);
  rf.convertTo(right, CV_8U);
  CpuMatcherOptions off = without_sensor_checks();
  CpuMatcherOptions on = off;
  on.max_clipped_fraction = 0.05;
  auto near_blob_wrong = [&](const std::vector<RectifiedMatch>& m) {
    int n = 0;
    for (const auto& x : m) n += (x.left - Vec2(c.x, c.y)).norm() < 50 && std::abs(x.disparity - d_true) > 1.0;
    return n;
  };
  const auto a = match_rectified(left, right, 2, 50, off), b = match_rectified(left, right, 2, 50, on);
  EXPECT_GT(near_blob_wrong(a), 0) << "without the check the outline must match wrongly (else this test cannot fail)";
  EXPECT_EQ(near_blob_wrong(b), 0);
  int good = 0;
  for (const auto& x : b) good += std::abs(x.disparity - d_true) <= 1.0;
  ASSERT_GT(b.size(), 80u);
  EXPECT_GT(good, 0.97 * b.size());
}

TEST(CpuMatcher, CurvatureFloorKeepsExactlyTheSharpMinima) {
  // The floor is a per-candidate check: with it on, the matches must be exactly those matches
  // of the unfloored run whose fine-cost curvature reaches it (support is off, so no match
  // depends on another). The floor is set at the median curvature, so both sides are populated.
  const int W = 320, H = 240, d_true = 16;
  const cv::Mat tex = blobs(W + d_true, H, 31, 0, 255);
  cv::Mat left, right;
  tex(cv::Rect(0, 0, W, H)).convertTo(left, CV_8U);
  add_noise(thermal_response(tex(cv::Rect(d_true, 0, W, H)).clone()), 3.0, 32).copyTo(right);
  CpuMatcherOptions off = without_sensor_checks();
  std::vector<CandidateTrace> t_off, t_on;
  const auto a = match_rectified(left, right, 2, 40, off, nullptr, cv::Mat(), cv::Mat(), &t_off);
  std::vector<double> curv;
  for (const auto& t : t_off)
    if (t.fate == CandidateFate::kAccepted) curv.push_back(t.curvature);
  ASSERT_GT(curv.size(), 40u);
  std::nth_element(curv.begin(), curv.begin() + curv.size() / 2, curv.end());
  CpuMatcherOptions on = off;
  on.min_curvature = curv[curv.size() / 2];
  const auto b = match_rectified(left, right, 2, 40, on, nullptr, cv::Mat(), cv::Mat(), &t_on);
  size_t expected = 0;
  for (const auto& t : t_off) {
    if (t.fate != CandidateFate::kAccepted || t.curvature < on.min_curvature) continue;
    ++expected;
    bool found = false;
    for (const auto& m : b) found |= (m.left - t.left).norm() < 1e-9 && std::abs(m.disparity - t.disparity) < 1e-9;
    EXPECT_TRUE(found) << "a sharp match was lost at " << t.left.transpose();
  }
  EXPECT_EQ(b.size(), expected);
  EXPECT_LT(b.size(), a.size());
  int rejected = 0;
  for (const auto& t : t_on) rejected += t.fate == CandidateFate::kCurvature;
  EXPECT_GT(rejected, 0);
}

TEST(MatchingConfig, FileEqualsTheInCodeDefaults) {
  // configs/matching.json documents the defaults: every value in it must be the in-code one.
  auto file = config::read_json_file(vti::source_dir() + "/configs/matching.json");
  file.erase("$comment");
  const auto expected = config::to_json(MatchingOptions{});
  for (auto it = file.begin(); it != file.end(); ++it) {
    ASSERT_TRUE(expected.contains(it.key())) << it.key();
    if (it.value().is_object()) {
      for (auto f = it.value().begin(); f != it.value().end(); ++f)
        EXPECT_EQ(f.value(), expected[it.key()][f.key()]) << it.key() << "." << f.key();
    } else {
      EXPECT_EQ(it.value(), expected[it.key()]) << it.key();
    }
  }
}

}  // namespace
}  // namespace vti::matching
