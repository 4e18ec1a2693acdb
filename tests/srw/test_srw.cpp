// SRW on real raw thermal frames (../shared/data/thermal_raw) and real visible frames, against a
// loop-based reference and against synthetic controls (flat + the same noise, column-stripe FPN).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "core/config/config.hpp"
#include "core/io/image_io.hpp"
#include "core/srw/ewg.hpp"
#include "core/srw/noise.hpp"
#include "core/srw/srw.hpp"
#include "core/srw/srw_render.hpp"
#include "tests/srw/srw_reference.hpp"
#include "tests/support/test_support.hpp"
#include "core/common/source_dir.hpp"

namespace vti::srw {
namespace {

constexpr int kTirBits = 14;
const char* kRealFrame = "thermal_raw/fieldscale/thermal_14bit.png";

cv::Mat load_unit(const std::string& path, int bits) { return to_unit(io::read_image(path), bits); }

double max_abs_diff(const cv::Mat& a_f32, const cv::Mat& b_f64) {
  cv::Mat a;
  a_f32.convertTo(a, CV_64F);
  return cv::norm(a, b_f64, cv::NORM_INF);
}

// Column offsets as strong as the stripes in the real frame: the column means minus their own
// 15-column running mean (the scene), as the FPN model's c_j term.
double column_stripe_sigma(const cv::Mat& u) {
  cv::Mat col_mean;
  cv::reduce(u, col_mean, 0, cv::REDUCE_AVG, CV_64F);
  double s2 = 0;
  int n = 0;
  for (int x = 7; x + 7 < u.cols; ++x) {
    double m = 0;
    for (int k = -7; k <= 7; ++k) m += col_mean.at<double>(0, x + k);
    s2 += std::pow(col_mean.at<double>(0, x) - m / 15.0, 2);
    ++n;
  }
  return std::sqrt(s2 / n);
}

TEST(Srw, SobelEntropyXiMatchReferenceOnRealFrame) {
  VTI_REQUIRE_SHARED_DATA(path, kRealFrame);
  const cv::Mat full = load_unit(path, kTirBits);
  const cv::Mat u = full(cv::Rect(200, 150, 160, 128)).clone();
  const SrwOptions opt;
  const cv::Mat g = sobel_magnitude(u);
  const cv::Mat g_ref = ref::sobel(u);
  EXPECT_LT(max_abs_diff(g, g_ref), 1e-5);
  const cv::Mat h = local_entropy(u, opt.entropy_patch, opt.entropy_levels, opt.entropy_two_phase);
  const cv::Mat h_ref = ref::entropy(u, opt.entropy_patch, opt.entropy_levels, opt.entropy_two_phase);
  EXPECT_LT(max_abs_diff(h, h_ref), 1e-4);
  const cv::Mat xi = combine_xi(g, h, opt);
  const cv::Mat xi_ref = ref::xi(g_ref, h_ref, opt.grad_mask_ratio, opt.tau_h);
  EXPECT_LT(max_abs_diff(xi, xi_ref), 1e-5);
  // The frame is textured: the weight is not trivially zero, and the penalty is not trivially off.
  EXPECT_GT(cv::countNonZero(xi > 0), u.total() / 4);
  EXPECT_GT(cv::countNonZero(h_ref <= opt.tau_h), 0);
}

TEST(Srw, EntropyOtherPatchesAndQuantisationsMatchReference) {
  VTI_REQUIRE_SHARED_DATA(path, kRealFrame);
  const cv::Mat u = load_unit(path, kTirBits)(cv::Rect(300, 40, 96, 80)).clone();
  struct Case { int patch, levels; bool two_phase; };
  for (const Case c : {Case{3, 256, false}, Case{3, 1024, true}, Case{5, 64, true}, Case{7, 4096, false}}) {
    const cv::Mat h = local_entropy(u, c.patch, c.levels, c.two_phase);
    const cv::Mat h_ref = ref::entropy(u, c.patch, c.levels, c.two_phase);
    EXPECT_LT(max_abs_diff(h, h_ref), 1e-4) << "patch " << c.patch << " levels " << c.levels;
    double lo, hi;
    cv::minMaxLoc(h_ref, &lo, &hi);
    EXPECT_LE(hi, std::log2(c.patch * c.patch) + 1e-9);
    EXPECT_GT(hi, 1.0) << "a textured crop reaches more than 1 bit";
  }
}

TEST(Srw, HaarEnergiesMatchReference) {
  VTI_REQUIRE_SHARED_DATA(path, kRealFrame);
  const cv::Mat u = load_unit(path, kTirBits);
  for (int levels = 1; levels <= 4; ++levels) {
    const HaarEnergies e = haar_energies(u, levels);
    const ref::Energies r = ref::haar(u, levels);
    EXPECT_NEAR(e.e_low, r.e_low, 1e-5 * r.e_low) << "L=" << levels;
    EXPECT_NEAR(e.e_high, r.e_high, 1e-4 * r.e_high) << "L=" << levels;
  }
  // Closed form on a constant image c: cA^L = 2^L c, so E_low = 16^L c^4; no detail energy.
  const cv::Mat c(64, 96, CV_32F, cv::Scalar(0.3));
  const HaarEnergies e = haar_energies(c, 3);
  EXPECT_NEAR(e.e_low, std::pow(16.0, 3) * std::pow(0.3, 4), 1e-3);
  EXPECT_NEAR(e.e_high, 0.0, 1e-12);
  // Sides that are not multiples of 2^L are cropped, not rejected.
  EXPECT_NO_THROW(haar_energies(cv::Mat(67, 101, CV_32F, cv::Scalar(0.5)), 3));
  EXPECT_THROW(haar_energies(cv::Mat(6, 6, CV_32F, cv::Scalar(0.5)), 3), Error);
}

TEST(Srw, HnrOfRealFramesExceedsFlatNoiseAndColumnStripeFpn) {
  VTI_REQUIRE_SHARED_DATA(dir, "thermal_raw/fieldscale/video");
  VTI_REQUIRE_SHARED_DATA(single, kRealFrame);
  const SrwOptions opt;
  std::mt19937 rng(42);
  for (const std::string& path : {single, dir + "/0000.tiff", dir + "/0025.tiff", dir + "/0049.tiff"}) {
    const cv::Mat real = load_unit(path, kTirBits);
    const double sigma = estimate_noise_sigma(real);
    const double stripes = std::max(column_stripe_sigma(real), sigma);
    const float mean = static_cast<float>(cv::mean(real)[0]);
    // Sanity of the controls: a few counts of noise, a real but modest scene.
    EXPECT_GT(sigma * 16383, 1.0);
    EXPECT_LT(sigma * 16383, 50.0);
    std::normal_distribution<float> noise(0.f, static_cast<float>(sigma));
    std::normal_distribution<float> col(0.f, static_cast<float>(stripes));
    cv::Mat flat(real.size(), CV_32F), fpn(real.size(), CV_32F);
    std::vector<float> offsets(real.cols);
    for (float& o : offsets) o = col(rng);
    for (int y = 0; y < real.rows; ++y)
      for (int x = 0; x < real.cols; ++x) {
        flat.at<float>(y, x) = mean + noise(rng);
        fpn.at<float>(y, x) = mean + offsets[x];
      }
    const SrwMap m_real = compute_srw_unit(real, kTirBits, opt);
    const SrwMap m_flat = compute_srw_unit(flat, kTirBits, opt);
    const SrwMap m_fpn = compute_srw_unit(fpn, kTirBits, opt);
    EXPECT_GT(m_real.hnr_score, 3.0 * m_flat.hnr_score) << path;
    EXPECT_GT(m_real.hnr_score, 3.0 * m_fpn.hnr_score) << path << " stripe sigma " << stripes * 16383;
    // With the calibrated kappa the real scene lands mid-range, not clipped.
    EXPECT_GT(m_real.hnr, 0.2) << path;
    EXPECT_LT(m_real.hnr, 0.8) << path;
    EXPECT_GT(m_real.hnr, m_flat.hnr);
    EXPECT_GT(m_real.hnr, m_fpn.hnr);
  }
}

TEST(Srw, XiIsZeroOnFlatAndSaturatedRegions) {
  VTI_REQUIRE_SHARED_DATA(path, kRealFrame);
  const cv::Mat raw = io::read_image(path);
  ASSERT_EQ(raw.type(), CV_16U);
  const cv::Mat real = to_unit(raw, kTirBits);
  const double sigma_counts = estimate_noise_sigma(real) * 16383;
  const SrwOptions opt;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, sigma_counts);
  // Flat levels: the frame mean, a bin centre, and exact bin edges of both quantisation grids
  // (the worst case for a single grid: half the pixels on each side).
  const double bin = 16383.0 / (opt.entropy_levels - 1);
  for (double level : {cv::mean(raw)[0], 40.0 * bin, 40.5 * bin, 41.25 * bin}) {
    cv::Mat composite = raw.clone();
    const cv::Rect flat_box(100, 100, 120, 100), sat_box(400, 250, 100, 120);
    for (int y = flat_box.y; y < flat_box.br().y; ++y)
      for (int x = flat_box.x; x < flat_box.br().x; ++x)
        composite.at<uint16_t>(y, x) = cv::saturate_cast<uint16_t>(level + noise(rng));
    composite(sat_box).setTo(16383);  // saturated: clipped at full scale
    const SrwMap m = compute_srw(composite, kTirBits, opt);
    const cv::Rect flat_in(flat_box.x + 2, flat_box.y + 2, flat_box.width - 4, flat_box.height - 4);
    const cv::Rect sat_in(sat_box.x + 2, sat_box.y + 2, sat_box.width - 4, sat_box.height - 4);
    // Worst case (a level midway between the edges of the two grids, 1.8 sigma from each): a
    // window needs stray values on both sides in both grids; that leaves <= 0.1% of pixels.
    EXPECT_LE(cv::countNonZero(m.xi(flat_in)), flat_in.area() / 1000) << "flat level " << level;
    EXPECT_EQ(cv::countNonZero(m.xi(sat_in)), 0);
    // A single grid alone would leave most of a bin-edge flat region weighted (the reason for
    // the second phase); checked at the exact edge of the phase-0 grid.
    if (level == 40.5 * bin) {
      SrwOptions one = opt;
      one.entropy_two_phase = false;
      const SrwMap m1 = compute_srw(composite, kTirBits, one);
      EXPECT_GT(cv::countNonZero(m1.xi(flat_in)), flat_in.area() / 10);
    }
    // The noise does give a gradient there: it is the entropy penalty that zeroes xi.
    EXPECT_GT(cv::countNonZero(m.gradient(flat_in) >= opt.grad_mask_ratio * cv::mean(m.gradient)[0]),
              static_cast<int>(flat_in.area() / 2));
    // The real texture around them keeps its weight.
    EXPECT_GT(cv::countNonZero(m.xi(cv::Rect(250, 0, 140, 90))), 140 * 90 / 4);
  }
}

TEST(Srw, SrwIsFiniteAndNonNegativeOnRealAndDegenerateFrames) {
  VTI_REQUIRE_SHARED_DATA(video, "thermal_raw/fieldscale/video");
  VTI_REQUIRE_SHARED_DATA(low, "thermal_raw/flir_duo_pro_r/example_radiometric.tiff");
  VTI_REQUIRE_SHARED_DATA(pairs, "rgb_thermal_pairs/llvip_registered");
  const SrwOptions opt;
  auto check = [&](const cv::Mat& raw, int bits, const std::string& what) {
    const SrwMap m = compute_srw(raw, bits, opt);
    EXPECT_TRUE(cv::checkRange(m.srw)) << what;
    double lo, hi;
    cv::minMaxLoc(m.srw, &lo, &hi);
    EXPECT_GE(lo, 0.0) << what;
    EXPECT_GE(m.hnr, 0.0) << what;
    EXPECT_LE(m.hnr, 1.0) << what;
    EXPECT_TRUE(std::isfinite(m.hnr_score)) << what;
  };
  for (int i = 0; i < 50; i += 7) {
    char name[32];
    std::snprintf(name, sizeof name, "/%04d.tiff", i);
    check(io::read_image(video + name), kTirBits, name);
  }
  check(io::read_image(low), kTirBits, "low contrast");
  check(io::read_image(pairs + "/vi/190001.jpg"), 8, "LLVIP visible");
  check(io::read_image(pairs + "/ir/190001.jpg"), 8, "LLVIP infrared (8-bit)");
  check(cv::Mat(64, 64, CV_16U, cv::Scalar(0)), kTirBits, "black");
  check(cv::Mat(64, 64, CV_16U, cv::Scalar(16383)), kTirBits, "saturated");
  check(cv::Mat(64, 64, CV_16U, cv::Scalar(65535)), kTirBits, "beyond 14 bits");
  SrwOptions no_eps = opt;
  no_eps.eps = 0;
  EXPECT_EQ(compute_srw(cv::Mat(64, 64, CV_8U, cv::Scalar(0)), 8, no_eps).hnr, 0.0);
  // The low-contrast scene (334 counts over the frame) is correctly given a tiny frame weight.
  EXPECT_LT(compute_srw(io::read_image(low), kTirBits, opt).hnr, 0.01);
}

TEST(Srw, ScalingConventionIsFullScaleForBothModalities) {
  // The same scene stored as 8-bit and as 14-bit counts gives the same [0,1] image, so xi and
  // the energy ratio agree and HNR differs exactly by the 2^B factor of the formula.
  cv::Mat img8(128, 160, CV_8U);
  cv::randu(img8, 40, 200);
  cv::Mat img14;
  img8.convertTo(img14, CV_16U, 16383.0 / 255.0);
  const cv::Mat u8 = to_unit(img8, 8), u14 = to_unit(img14, 14);
  EXPECT_LT(cv::norm(u8, u14, cv::NORM_INF), 1e-4);
  SrwOptions opt;
  opt.eps = 0;
  const SrwMap a = compute_srw(img8, 8, opt), b = compute_srw(img14, 14, opt);
  EXPECT_NEAR(b.hnr_score / a.hnr_score, 64.0, 64.0 * 1e-3);
  EXPECT_LT(cv::norm(a.xi, b.xi, cv::NORM_INF), 1e-3);
}

TEST(Srw, OptionsRoundTripAndRejectBadValues) {
  SrwOptions opt;
  opt.kappa = 12.5;
  opt.entropy_patch = 5;
  const config::json j = config::to_json(opt);
  SrwOptions back;
  config::apply_json(back, j, "mem");
  EXPECT_EQ(back.kappa, 12.5);
  EXPECT_EQ(back.entropy_patch, 5);
  EXPECT_THROW(config::apply_json(back, config::json{{"tau_h", -1.0}}, "mem"), Error);
  EXPECT_THROW(config::apply_json(back, config::json{{"kapa", 1.0}}, "mem"), Error);
  EXPECT_THROW(local_entropy(cv::Mat(8, 8, CV_32F, cv::Scalar(0)), 4, 256), Error);
}

TEST(Srw, FigureHasThreeByTwoPanelsAndDogIgnoresFlatImages) {
  cv::Mat rgb(128, 160, CV_8UC3), tir(128, 160, CV_16U), tir8(128, 160, CV_8U);
  cv::randu(rgb, 0, 255);
  cv::randu(tir, 7000, 7400);
  cv::randu(tir8, 0, 255);
  const cv::Mat fig = render_srw_figure(rgb, tir, tir8, SrwOptions{}, 1.0);
  EXPECT_EQ(fig.type(), CV_8UC3);
  EXPECT_GE(fig.cols, 3 * 160);
  EXPECT_GE(fig.rows, 2 * 128);
  EXPECT_LT(fig.cols, 3 * 160 + 40);
  EXPECT_EQ(cv::countNonZero(dog_response(cv::Mat(64, 64, CV_32F, cv::Scalar(0.4))) > 1e-6), 0);
  EXPECT_EQ(colourise(cv::Mat(10, 12, CV_32F, cv::Scalar(0))).size(), cv::Size(12, 10));
}

TEST(Srw, ShippedConfigEqualsTheDocumentedDefaults) {
  const SrwOptions file = config::load_file<SrwOptions>(vti::source_dir() + "/configs/srw.json");
  EXPECT_EQ(config::to_json(file), config::to_json(SrwOptions{}));
}

}  // namespace
}  // namespace vti::srw
