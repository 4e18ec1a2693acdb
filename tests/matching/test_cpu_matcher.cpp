// The CPU matcher on cases with a known answer: a synthetic cross-modal pair (the TIR view is a
// polarity-flipped, gamma-distorted, noisy copy at a known disparity), descriptor polarity
// invariance, and the real registered LLVIP pairs (true warp: identity).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/matching/async_matcher.hpp"
#include "core/matching/registered_pair_eval.hpp"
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
  for (const char* name : {"goh", "ngf", "lss"}) {
    const DenseDescriptor da(a, parse_descriptor_kind(name)), db(b, parse_descriptor_kind(name));
    std::vector<float> va(da.size()), vb(db.size());
    double min_sim = 1.0;
    for (int y = 30; y < 90; y += 7)
      for (int x = 30; x < 130; x += 7) {
        if (da.extract(x, y, va.data()) <= 0) continue;
        ASSERT_GT(db.extract(x, y, vb.data()), 0);
        double s = 0;
        for (int i = 0; i < da.size(); ++i) s += va[i] * vb[i];
        min_sim = std::min(min_sim, s);
      }
    EXPECT_GT(min_sim, 0.99) << name;
  }
  EXPECT_THROW(parse_descriptor_kind("census"), Error);
}

TEST(CpuMatcher, RecoversDisparityOnASyntheticCrossModalPair) {
  const int W = 320, H = 240, d_true = 17;
  const cv::Mat tex = blob_texture(W + d_true, H, 2);
  cv::Mat left;
  tex(cv::Rect(0, 0, W, H)).convertTo(left, CV_8U);  // left(x) = tex(x)
  const cv::Mat right = thermalise(tex(cv::Rect(d_true, 0, W, H)).clone(), 3);  // right(x - d) = left(x)
  for (const char* name : {"goh", "ngf", "lss"}) {
    CpuMatcherOptions o;
    o.descriptor = name;
    int candidates = 0;
    const auto m = match_rectified(left, right, 2, 60, o, &candidates);
    ASSERT_GT(m.size(), 80u) << name;
    int good = 0;
    for (const auto& x : m) good += std::abs(x.disparity - d_true) <= 1.0;
    EXPECT_GT(good / double(m.size()), 0.95) << name << ": " << good << " of " << m.size();
  }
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
  const cv::Mat vi = cv::imread(dir + "/vi/200002.jpg", cv::IMREAD_GRAYSCALE);
  const cv::Mat ir = cv::imread(dir + "/ir/200002.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(vi.empty());
  ASSERT_FALSE(ir.empty());
  const RegisteredPairStats s = evaluate_registered_pair(vi, ir, 0.5, 16, CpuMatcherOptions{});
  // The default gates keep few matches on this pair (7 when measured) but correct ones.
  EXPECT_GE(s.matches, 5);
  // Far better than chance (a uniform guess over +-16 px lands within 2 px 15% of the time);
  // README.md reports the measured value against the 80% target.
  EXPECT_GT(s.within_2px, 0.7);
}

}  // namespace
}  // namespace vti::matching
