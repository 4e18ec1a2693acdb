// The flat indicator flat_mask() = 1[H <= tau_H] against the loop-based reference entropy
// (srw_reference.hpp): on real raw thermal frames, on synthetic patches placed exactly on the bin
// edges of both quantisation grids, for the tau_H values the multiplicity fast path supports and
// for settings that fall back to the entropy.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

#include "core/io/image_io.hpp"
#include "core/srw/ewg.hpp"
#include "core/srw/flat_mask.hpp"
#include "core/srw/srw.hpp"
#include "tests/srw/srw_reference.hpp"
#include "tests/support/test_support.hpp"

namespace vti::srw {
namespace {

constexpr int kTirBits = 14;

// Entropies of the 3x3 partitions below one bit (exact, from the definition).
const double kH81 = -(8.0 / 9) * std::log2(8.0 / 9) - (1.0 / 9) * std::log2(1.0 / 9);
const double kH72 = -(7.0 / 9) * std::log2(7.0 / 9) - (2.0 / 9) * std::log2(2.0 / 9);
const double kH63 = -(6.0 / 9) * std::log2(6.0 / 9) - (3.0 / 9) * std::log2(3.0 / 9);

// Pixels where flat_mask disagrees with reference_entropy <= tau.
int mismatches(const cv::Mat& flat, const cv::Mat& h_ref, double tau) {
  EXPECT_EQ(flat.type(), CV_8U);
  int bad = 0;
  for (int y = 0; y < flat.rows; ++y)
    for (int x = 0; x < flat.cols; ++x) bad += (flat.at<uint8_t>(y, x) != 0) != (h_ref.at<double>(y, x) <= tau);
  return bad;
}

int count_near(const cv::Mat& h_ref, double value) { return cv::countNonZero(cv::abs(h_ref - value) < 1e-9); }

// The code quantises in float, the reference in double; right on a bin edge the two may round
// apart, which says nothing about the indicator. So each test value in [0,1] is moved by as few
// ulps as it takes for both quantisers to agree on both grids: it stays on the edge within ulps.
bool quantisers_agree(float u, int levels) {
  const float L = static_cast<float>(levels - 1);
  for (double phase : {0.0, 0.5}) {
    const int in_float = static_cast<int>(std::min(std::max(u, 0.f), 1.f) * L + static_cast<float>(0.5 - phase));
    if (in_float != ref::quant(u, levels, phase)) return false;
  }
  return true;
}

float agreeing(double v, int levels) {
  const float u0 = static_cast<float>(v);
  float up = u0, down = u0;
  for (int k = 0; k < 64; ++k) {
    if (quantisers_agree(up, levels)) return up;
    if (quantisers_agree(down, levels)) return down;
    up = std::nextafter(up, 2.f);
    down = std::nextafter(down, -1.f);
  }
  ADD_FAILURE() << "no agreeing float near " << v;
  return u0;
}

// 12x12 patches of 12x12 pixels, each at a level exactly on a phase-0 edge (k + 1/2 bins), a
// phase-1 edge (k), or midway (k + 1/4), with no noise, a little or some Gaussian noise (in
// bins), sprinkled stray pixels two or more bins away, or full texture.
cv::Mat edge_patches(int levels, std::mt19937& rng) {
  const double L = levels - 1;
  const int n = 12, side = 12;
  cv::Mat u(n * side, n * side, CV_32F);
  std::uniform_int_distribution<int> level(1, levels - 4), pick(0, 2), kind(0, 5);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int py = 0; py < n; ++py)
    for (int px = 0; px < n; ++px) {
      const double base = level(rng) + std::array<double, 3>{0.5, 0.0, 0.25}[pick(rng)];
      const int k = kind(rng);
      const double sigma = std::array<double, 6>{0.0, 0.05, 0.2, 0.5, 0.0, 0.0}[k];
      std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
      for (int y = py * side; y < (py + 1) * side; ++y)
        for (int x = px * side; x < (px + 1) * side; ++x) {
          double v = base;
          if (sigma > 0) v = base + noise(rng);
          if (k == 4 && uni(rng) < 0.06) v = base + (uni(rng) < 0.5 ? -1 : 1) * (2.0 + 1.5 * uni(rng));
          if (k == 5) v = uni(rng) * L;
          u.at<float>(y, x) = agreeing(std::clamp(v, 0.0, L) / L, levels);
        }
    }
  return u;
}

TEST(FlatMask, FastPathCoversTauBelowTheSevenTwoSplit) {
  EXPECT_EQ(flat_min_multiplicity(3, 256, 0.0), 9);
  EXPECT_EQ(flat_min_multiplicity(3, 256, 0.3), 9);
  EXPECT_EQ(flat_min_multiplicity(3, 256, kH81 - 1e-3), 9);
  EXPECT_EQ(flat_min_multiplicity(3, 256, kH81), 0);  // a tie: left to the entropy
  EXPECT_EQ(flat_min_multiplicity(3, 256, kH81 + 1e-3), 8);
  EXPECT_EQ(flat_min_multiplicity(3, 256, 0.6), 8);
  EXPECT_EQ(flat_min_multiplicity(3, 16, 0.6), 8);
  EXPECT_EQ(flat_min_multiplicity(3, 256, kH72 - 1e-3), 8);
  EXPECT_EQ(flat_min_multiplicity(3, 256, kH72), 0);
  EXPECT_EQ(flat_min_multiplicity(3, 256, 0.8), 0);
  EXPECT_EQ(flat_min_multiplicity(3, 256, 1.0), 0);
  EXPECT_EQ(flat_min_multiplicity(3, 1024, 0.6), 0);  // bins beyond one byte
  EXPECT_EQ(flat_min_multiplicity(5, 256, 0.6), 0);
  EXPECT_EQ(flat_min_multiplicity(3, 256, -0.1), 0);
}

TEST(FlatMask, EqualsReferenceEntropyThresholdOnRealFrames) {
  VTI_REQUIRE_SHARED_DATA(single, "thermal_raw/fieldscale/thermal_14bit.png");
  VTI_REQUIRE_SHARED_DATA(video, "thermal_raw/fieldscale/video");
  const std::vector<std::pair<std::string, cv::Rect>> crops = {
      {single, cv::Rect(200, 150, 160, 128)}, {single, cv::Rect(0, 384, 160, 128)},
      {video + "/0010.tiff", cv::Rect(480, 0, 160, 128)}, {video + "/0040.tiff", cv::Rect(240, 200, 160, 128)}};
  int flat_seen = 0, total = 0;
  for (const auto& [path, box] : crops) {
    const cv::Mat u = to_unit(io::read_image(path), kTirBits)(box).clone();
    for (bool two_phase : {true, false}) {
      const cv::Mat h_ref = ref::entropy(u, 3, 256, two_phase);
      for (double tau : {0.0, 0.3, 0.6, 0.7}) {
        ASSERT_NE(flat_min_multiplicity(3, 256, tau), 0);
        const cv::Mat flat = flat_mask(u, 3, 256, two_phase, tau);
        EXPECT_EQ(mismatches(flat, h_ref, tau), 0) << path << " tau " << tau << " two_phase " << two_phase;
        if (tau == 0.6) flat_seen += cv::countNonZero(flat);
      }
      total += static_cast<int>(u.total());
    }
  }
  // Not trivially all-flat or all-textured on these crops.
  EXPECT_GT(flat_seen, total / 100);
  EXPECT_LT(flat_seen, total * 9 / 10);
}

TEST(FlatMask, EqualsReferenceEntropyThresholdOnBinEdgePatches) {
  std::mt19937 rng(11);
  for (int levels : {256, 64, 16}) {
    const cv::Mat u = edge_patches(levels, rng);
    for (bool two_phase : {true, false}) {
      const cv::Mat h_ref = ref::entropy(u, 3, levels, two_phase);
      // The patches produce every partition the thresholds separate.
      EXPECT_GT(count_near(h_ref, 0.0), 500) << levels;
      EXPECT_GT(count_near(h_ref, kH81), 100) << levels;
      EXPECT_GT(count_near(h_ref, kH72), 30) << levels;
      EXPECT_GT(count_near(h_ref, kH63), 10) << levels;
      for (double tau : {0.0, 0.25, 0.5, 0.51, 0.6, 0.76}) {
        const cv::Mat flat = flat_mask(u, 3, levels, two_phase, tau);
        EXPECT_EQ(mismatches(flat, h_ref, tau), 0) << "levels " << levels << " tau " << tau << " two_phase " << two_phase;
      }
    }
  }
}

TEST(FlatMask, FallsBackToTheEntropyOutsideTheFastPath) {
  std::mt19937 rng(5);
  const cv::Mat u = edge_patches(256, rng);
  struct Case { int patch, levels; double tau; };
  for (const Case c : {Case{3, 256, 0.8}, Case{3, 256, 1.0}, Case{3, 256, 1.5}, Case{3, 1024, 0.6}, Case{5, 256, 0.6},
                       Case{5, 64, 1.2}}) {
    ASSERT_EQ(flat_min_multiplicity(c.patch, c.levels, c.tau), 0);
    const cv::Mat h_ref = ref::entropy(u, c.patch, c.levels, true);
    // No reference entropy so close to tau that float rounding could decide the comparison.
    ASSERT_EQ(cv::countNonZero(cv::abs(h_ref - c.tau) < 1e-4), 0) << c.tau;
    const cv::Mat flat = flat_mask(u, c.patch, c.levels, true, c.tau);
    EXPECT_EQ(mismatches(flat, h_ref, c.tau), 0) << "patch " << c.patch << " levels " << c.levels << " tau " << c.tau;
    const int n = cv::countNonZero(flat);
    EXPECT_GT(n, 0);
    EXPECT_LT(n, static_cast<int>(u.total()));
  }
}

TEST(FlatMask, SrwMapMatchesReferenceXiOnBothPaths) {
  VTI_REQUIRE_SHARED_DATA(path, "thermal_raw/fieldscale/thermal_14bit.png");
  const cv::Mat u = to_unit(io::read_image(path), kTirBits)(cv::Rect(300, 40, 128, 96)).clone();
  const cv::Mat g_ref = ref::sobel(u);
  for (double tau : {0.6, 1.0}) {  // multiplicity path, entropy path
    SrwOptions opt;
    opt.tau_h = tau;
    const SrwMap m = compute_srw_unit(u, kTirBits, opt);
    const cv::Mat h_ref = ref::entropy(u, opt.entropy_patch, opt.entropy_levels, opt.entropy_two_phase);
    cv::Mat xi_ref = ref::xi(g_ref, h_ref, opt.grad_mask_ratio, opt.tau_h), xi;
    m.xi.convertTo(xi, CV_64F);
    EXPECT_LT(cv::norm(xi, xi_ref, cv::NORM_INF), 1e-5) << "tau " << tau;
    EXPECT_EQ(mismatches(m.flat, h_ref, tau), 0) << "tau " << tau;
    EXPECT_GT(cv::countNonZero(m.flat), 0);
  }
}

}  // namespace
}  // namespace vti::srw
