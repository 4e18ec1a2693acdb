// The CPU matcher on cases with a known answer: a synthetic cross-modal pair (the TIR view is a
// polarity-flipped, gamma-distorted, noisy copy at a known disparity), descriptor polarity
// invariance, and the real registered LLVIP pairs (true warp: identity).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/matching/async_matcher.hpp"
#include "eval/matching/registered_pair_eval.hpp"
#include "synthetic_rig.hpp"
#include "tests/support/test_support.hpp"

namespace vti::matching {
namespace {

// Piecewise-constant blobs (geometry-like structure, not pixel noise), smoothed a little.
cv::Mat blob_texture(int w, int h, uint32_t seed) {
  cv::Mat img(h, w, CV_32F, cv::Scalar(128));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0, w), uy(0, h), ur(4, 22), ui(0, 255);
  for (int i = 0; i < 900; ++i) {
    const cv::Point c(static_cast<int>(ux(rng)), static_cast<int>(uy(rng)));
    if (i % 2)
      cv::circle(img, c, static_cast<int>(ur(rng)), cv::Scalar(ui(rng)), -1, cv::LINE_AA);
    else
      cv::rectangle(img, cv::Rect(c.x, c.y, static_cast<int>(ur(rng) * 1.5), static_cast<int>(ur(rng))), cv::Scalar(ui(rng)), -1);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
  return img;
}

// Thermal-like rendering: inverted polarity, nonlinear response, offset, noise.
cv::Mat thermalise(const cv::Mat& f, uint32_t seed) {
  cv::Mat out(f.size(), CV_8U);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, 3);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const float v = 1.f - f.at<float>(y, x) / 255.f;
      out.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(30 + 200 * std::pow(v, 1.6f) + n(rng));
    }
  return out;
}

TEST(DenseDescriptor, InvariantToContrastPolarityFlip) {
  const cv::Mat tex = blob_texture(160, 120, 1);
  cv::Mat a, b;
  tex.convertTo(a, CV_8U);
  b = 255 - a;
  const DenseDescriptor da(a), db(b);
  std::vector<float> va(da.size()), vb(db.size());
  double min_sim = 1.0;
  int compared = 0;
  for (int y = 30; y < 90; y += 7)
    for (int x = 30; x < 130; x += 7) {
      if (da.extract(x, y, va.data()) <= 0) continue;
      ASSERT_GT(db.extract(x, y, vb.data()), 0);
      double s = 0;
      for (int i = 0; i < da.size(); ++i) s += va[i] * vb[i];
      min_sim = std::min(min_sim, s);
      ++compared;
    }
  EXPECT_GT(compared, 50);
  EXPECT_GT(min_sim, 0.99);
}

TEST(DenseDescriptor, RowExtractionEqualsPixelExtractionBitForBit) {
  // The matcher reads whole rows (extract_row) and its candidates' own descriptors as single
  // pixels (extract). Both must give the same descriptor, bit for bit, and zeros off the border.
  cv::Mat img;
  blob_texture(140, 64, 3).convertTo(img, CV_8U);
  img.colRange(40, 100).setTo(90);  // a flat band wider than any window: featureless descriptors (energy 0)
  const char* const name = "ngf2";  // in the failure messages
  {
    const DenseDescriptor d(img);
    const int n = d.size(), W = d.width();
    std::vector<float> row(static_cast<size_t>(n) * W), energy(W), one(n);
    int compared = 0, featureless = 0;
    for (int y = 0; y < d.height(); y += 5) {
      d.extract_row(y, row.data(), energy.data());
      for (int x = 0; x < W; ++x) {
        if (!d.valid(x, y)) {
          ASSERT_EQ(energy[x], 0.f) << name;
          continue;
        }
        const float e = d.extract(x, y, one.data());
        ASSERT_EQ(e, energy[x]) << name << " at " << x << "," << y;
        for (int k = 0; k < n; ++k) ASSERT_EQ(one[k], row[static_cast<size_t>(k) * W + x]) << name << " element " << k;
        ++compared;
        featureless += e == 0;
      }
    }
    EXPECT_GT(compared, 100) << name;
    EXPECT_GT(featureless, 0) << name << ": the flat band must be covered";
    // The fine search reads sub-pixel columns in batches (extract_subpixel_many): the same bits
    // as one extract_subpixel per column.
    std::vector<double> xs;
    for (double x = d.radius(); x + 1 < W - d.radius(); x += 0.37) xs.push_back(x);
    const int m = static_cast<int>(xs.size());
    std::vector<float> batch(static_cast<size_t>(n) * m), batch_energy(m);
    const int y = d.height() / 2;
    d.extract_subpixel_many(xs.data(), m, y, batch.data(), batch_energy.data());
    for (int j = 0; j < m; ++j) {
      ASSERT_EQ(d.extract_subpixel(xs[j], y, one.data()), batch_energy[j]) << name << " at " << xs[j];
      for (int k = 0; k < n; ++k) ASSERT_EQ(one[k], batch[static_cast<size_t>(k) * m + j]) << name << " element " << k;
    }
  }
}

TEST(DenseDescriptor, MirroredEqualsTheDescriptorOfTheMirroredImage) {
  // The TIR-side search works on the mirrored pair and takes its descriptors from mirrored()
  // instead of recomputing them: each pixel's descriptor must equal (up to float rounding) the
  // one computed on the mirrored image. A wrong sign of the doubled angle's sine gives whole
  // elements of the wrong value.
  cv::Mat img(70, 150, CV_8U), flipped;
  cv::RNG(5).fill(img, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  cv::flip(img, flipped, 1);
  const char* const name = "ngf2";  // in the failure messages
  {
    const DenseDescriptor direct(flipped, 4.f, 0.8f);
    const DenseDescriptor mirrored = DenseDescriptor(img, 4.f, 0.8f).mirrored();
    ASSERT_EQ(mirrored.size(), direct.size());
    ASSERT_EQ(mirrored.radius(), direct.radius());
    const int n = direct.size();
    std::vector<float> a(n), b(n);
    double worst = 0;
    int compared = 0;
    for (int y = direct.radius(); y < direct.height() - direct.radius(); y += 3)
      for (int x = direct.radius(); x < direct.width() - direct.radius(); x += 2) {
        const float ea = direct.extract(x, y, a.data()), eb = mirrored.extract(x, y, b.data());
        ASSERT_NEAR(ea, eb, 1e-3 * std::max(1.f, ea)) << name << " at " << x << "," << y;
        if (ea <= 0) continue;
        for (int k = 0; k < n; ++k) worst = std::max(worst, static_cast<double>(std::abs(a[k] - b[k])));
        ++compared;
      }
    EXPECT_GT(compared, 200) << name;
    EXPECT_LT(worst, 1e-3) << name;
  }
}

TEST(CpuMatcher, RecoversDisparityOnASyntheticCrossModalPair) {
  const int W = 320, H = 240, d_true = 17;
  const cv::Mat tex = blob_texture(W + d_true, H, 2);
  cv::Mat left;
  tex(cv::Rect(0, 0, W, H)).convertTo(left, CV_8U);  // left(x) = tex(x)
  const cv::Mat right = thermalise(tex(cv::Rect(d_true, 0, W, H)).clone(), 3);  // right(x - d) = left(x)
  int candidates = 0;
  const auto m = match_rectified(left, right, 2, 60, CpuMatcherOptions{}, &candidates);
  ASSERT_GT(m.size(), 80u);
  int good = 0;
  for (const auto& x : m) good += std::abs(x.disparity - d_true) <= 1.0;
  EXPECT_GT(good / double(m.size()), 0.95) << good << " of " << m.size();
}

TEST(CpuMatcher, NoMatchTouchesTheInvalidRectificationFill) {
  // The black fill outside a rectified image meets the image in a strong edge that exists in
  // neither scene; with the validity mask no descriptor window may reach it.
  const int W = 320, H = 200, d_true = 12, edge = 220;
  const cv::Mat tex = blob_texture(W + d_true, H, 6);
  cv::Mat left;
  tex(cv::Rect(0, 0, W, H)).convertTo(left, CV_8U);
  left.colRange(edge, W).setTo(0);
  cv::Mat right = thermalise(tex(cv::Rect(d_true, 0, W, H)).clone(), 7);
  right.colRange(edge - 30, W).setTo(0);  // the TIR fill edge 30 px further left: d = 30 there
  cv::Mat valid_l(H, W, CV_8U, cv::Scalar(255)), valid_r(H, W, CV_8U, cv::Scalar(255));
  valid_l.colRange(edge, W).setTo(0);
  valid_r.colRange(edge - 30, W).setTo(0);
  CpuMatcherOptions o;  // the other gates off or open: the mask alone must keep the fill edge out
  o.grid_cell_px = 12;
  o.split_tolerance_px = 0;
  o.coarse_tolerance_px = 0;
  o.min_support = 0;
  o.min_tir_gradient = 0;
  o.noise_snr_rgb = 0;
  o.max_clipped_fraction = 1.0;
  o.min_curvature = 0;
  o.lr_tolerance_px = 1.0;
  o.uniqueness_ratio = 1.0;
  o.min_score = 0.3;
  o.grow_rounds = 0;
  const auto masked = match_rectified(left, right, 2, 60, o, nullptr, valid_l, valid_r);
  ASSERT_GT(masked.size(), 20u);
  const int reach = DenseDescriptor(left).radius();
  int good = 0;
  for (const auto& m : masked) {
    EXPECT_LT(m.left.x() + reach, edge);
    EXPECT_LT(m.right.x() + reach, edge - 30);
    good += std::abs(m.disparity - d_true) <= 1.0;
  }
  EXPECT_GT(good, 0.9 * masked.size());
  // Without the mask the fill edges match each other (d = 30): the check above can fail.
  int fill = 0;
  for (const auto& m : match_rectified(left, right, 2, 60, o)) fill += m.left.x() + reach >= edge;
  EXPECT_GT(fill, 0);
}

TEST(CpuMatcher, HalfWindowCheckRejectsWindowsOverADepthEdge) {
  // Background at d = 10 left of x = 160, a foreground at d = 20 right of it (occluding 10 px).
  const int W = 320, H = 240, edge = 160;
  const cv::Mat tex = blob_texture(W + 20, H, 8);
  cv::Mat left;
  tex(cv::Rect(0, 0, W, H)).convertTo(left, CV_8U);
  cv::Mat rf(H, W, CV_32F);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) rf.at<float>(y, x) = tex.at<float>(y, x + 20 >= edge ? x + 20 : x + 10);
  const cv::Mat right = thermalise(rf, 9);
  auto correct = [&](const RectifiedMatch& m) {
    return std::abs(m.disparity - (m.left.x() >= edge ? 20.0 : 10.0)) <= 1.0;
  };
  auto near_edge = [&](const RectifiedMatch& m) { return std::abs(m.left.x() - edge) < 12; };
  // The other gates off (the left-right check and the uniqueness ratio too), so that windows
  // over the edge reach the half-window check (measured: 15 of 662 wrong without it, none with it).
  CpuMatcherOptions on;
  on.coarse_tolerance_px = 0;
  on.min_support = 0;
  on.min_curvature = 0;
  on.min_tir_gradient = 0;
  on.grow_rounds = 0;
  on.tir_candidates = false;
  on.lr_tolerance_px = 10;
  on.uniqueness_ratio = 1.0;
  CpuMatcherOptions off = on;
  off.split_tolerance_px = 0;
  int wrong_on = 0, wrong_off = 0, near_on = 0, near_off = 0;
  const auto a = match_rectified(left, right, 2, 40, on), b = match_rectified(left, right, 2, 40, off);
  for (const auto& m : a) wrong_on += !correct(m), near_on += near_edge(m);
  for (const auto& m : b) wrong_off += !correct(m), near_off += near_edge(m);
  ASSERT_GT(a.size(), 50u);
  EXPECT_LE(wrong_on, wrong_off);
  EXPECT_LT(near_on, near_off);
  EXPECT_LT(wrong_on, 0.03 * a.size()) << wrong_on << " of " << a.size();
}

TEST(CpuMatcher, FullPipelineGivesPriorsAtTheTrueDepth) {
  // Fronto-parallel plane at 6 m seen by two identical pinholes 0.3 m apart.
  const auto geometry = std::make_shared<PairGeometry>(test::make_pinhole("cam0", 320, 240, 300, 0.0),
                                                       test::make_pinhole("cam3", 320, 240, 300, 0.3));
  const double z = 6.0, fb = geometry->rectifier.fb();
  const int d = static_cast<int>(std::lround(fb / z));
  const cv::Mat tex = blob_texture(320 + d, 240, 4);
  MatchRequest req;
  req.keyframe_id = 1;
  tex(cv::Rect(0, 0, 320, 240)).convertTo(req.rgb_grey, CV_8U);
  req.tir_8u = thermalise(tex(cv::Rect(d, 0, 320, 240)).clone(), 5);
  const double z_true = fb / d;
  CpuMatcher matcher;
  const MatchOutput out = run_match_pipeline(matcher, *geometry, TriangulationOptions{}, req);
  ASSERT_GT(out.priors.size(), 80u);
  int inliers = 0;
  for (const auto& p : out.priors) inliers += std::abs(p.rho_hat * z_true - 1.0) < 0.05;
  EXPECT_GT(inliers / double(out.priors.size()), 0.95);
}

TEST(CpuMatcher, RegisteredLlvipPairsAreMatchedNearTheIdentity) {
  VTI_REQUIRE_SHARED_DATA(dir, "rgb_thermal_pairs/llvip_registered");
  // The four real registered pairs (true warp: the identity), pooled as docs/matching.md reports them.
  // A uniform guess over +-16 px lands within 2 px 15% of the time; the target is 80%.
  auto pooled = [&](const CpuMatcherOptions& o, double* within_2px) {
    int matches = 0;
    double right = 0;
    for (const char* name : {"190001.jpg", "190002.jpg", "200002.jpg", "200003.jpg"}) {
      const cv::Mat vi = cv::imread(dir + "/vi/" + name, cv::IMREAD_GRAYSCALE);
      const cv::Mat ir = cv::imread(dir + "/ir/" + name, cv::IMREAD_GRAYSCALE);
      EXPECT_FALSE(vi.empty() || ir.empty()) << name;
      const RegisteredPairStats s = evaluate_registered_pair(vi, ir, 0.5, 16, o);
      int fated = 0;
      for (const auto& [name, n] : s.candidate_fates) fated += n;
      EXPECT_EQ(fated, s.candidates) << name;
      // The ceiling: candidates whose search's best is right, by fate.
      int right_fated = 0;
      for (const auto& [fate, n] : s.fates_best_within_2px) right_fated += n;
      EXPECT_EQ(right_fated, s.best_within_2px) << name;
      EXPECT_LE(s.best_within_2px, s.searched) << name;
      EXPECT_LE(s.searched, s.candidates) << name;
      EXPECT_GT(s.best_within_2px, s.searched / 5) << name;  // far above a uniform guess over +-16 px (15%)
      // Accepted on either side (a TIR-side one within 2 px of an RGB-side match is dropped), or grown.
      EXPECT_GE(s.candidate_fates.count("accepted") ? s.candidate_fates.at("accepted") : 0, s.matches - s.grown) << name;
      EXPECT_LE(s.grown, s.matches) << name;
      matches += s.matches;
      right += s.within_2px * s.matches;
    }
    *within_2px = matches ? right / matches : 0.0;
    return matches;
  };
  double w = 0;
  // The defaults (measured: 5 matches, all within 2 px; most candidates end at the uniqueness
  // ratio: the descriptor's cost minima are broad on these smooth real pairs).
  ASSERT_GE(pooled(CpuMatcherOptions{}, &w), 5);
  EXPECT_GE(w, 0.8);
  // ngf2 with its coarse half at 0.7 (measured: 7 matches, all within 1 px).
  CpuMatcherOptions light = CpuMatcherOptions{};
  light.ngf2_coarse_weight = 0.7;
  ASSERT_GE(pooled(light, &w), 5);
  EXPECT_GE(w, 0.8);
}

}  // namespace
}  // namespace vti::matching
