// bench_srw: SRW map timing on one core, and the kappa calibration table.
//   bench_srw [--frame PNG] [--reps N]   time each stage on a 640x512 raw 14-bit frame
//   bench_srw --calibrate                print the unclipped HNR score on named real frames
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/common/allocator.hpp"
#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"
#include "core/srw/ewg.hpp"
#include "core/srw/flat_mask.hpp"
#include "core/srw/noise.hpp"
#include "core/srw/srw.hpp"
#include "core/common/source_dir.hpp"

namespace fs = std::filesystem;
using namespace vti;

namespace {

std::string shared_dir() { return (fs::path(vti::source_dir()).parent_path() / "shared" / "data").string(); }

cv::Mat load(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);  // decodes by content (PNGs named .tiff)
  if (m.empty()) {
    std::fprintf(stderr, "bench_srw: cannot read %s\n", path.c_str());
    std::exit(1);
  }
  return m;
}

int bench(const std::string& path, int reps) {
  cv::setNumThreads(1);
  const cv::Mat raw = load(path);
  const srw::SrwOptions opt;
  LatencyRegistry reg;
  // Per-frame use: one SrwMap and one unit image reused across frames (no allocation after the
  // first); "fresh" allocates every map anew, as a one-off call does.
  cv::Mat unit, scratch, g, h, flat, xi;
  srw::SrwMap reused;
  for (int i = 0; i < reps; ++i) {
    {
      ScopedTimer t(reg, "to_unit");
      srw::to_unit(raw, 14, unit);
    }
    {
      ScopedTimer t(reg, "srw_map_reused");
      srw::compute_srw_unit(unit, 14, opt, reused);
    }
    {
      ScopedTimer t(reg, "srw_map_fresh");
      srw::SrwMap m = srw::compute_srw_unit(unit, 14, opt);
    }
    {
      ScopedTimer t(reg, "sobel");
      srw::sobel_magnitude(unit, g);
    }
    {
      ScopedTimer t(reg, "entropy");
      srw::local_entropy(unit, opt.entropy_patch, opt.entropy_levels, opt.entropy_two_phase, h, scratch);
    }
    {
      ScopedTimer t(reg, "flat_mask");
      srw::flat_mask(unit, opt.entropy_patch, opt.entropy_levels, opt.entropy_two_phase, opt.tau_h, flat, scratch);
    }
    {
      ScopedTimer t(reg, "combine_xi");
      srw::combine_xi_flat(g, flat, opt, xi);
    }
    {
      ScopedTimer t(reg, "haar_hnr");
      srw::HaarEnergies e = srw::haar_energies(unit, opt.haar_levels);
      (void)e;
    }
  }
  std::printf("bench_srw: %s (%dx%d), %d reps, 1 thread\n", path.c_str(), raw.cols, raw.rows, reps);
  for (const auto& [name, s] : reg.summaries())
    std::printf("  %-14s min %.3f ms  median %.3f ms  p95 %.3f ms\n", name.c_str(), s.min_ms, s.median_ms, s.p95_ms);
  return 0;
}

void row(const char* name, const cv::Mat& unit, int bits, const srw::SrwOptions& opt) {
  const srw::SrwMap m = srw::compute_srw_unit(unit, bits, opt);
  std::printf("  %-44s B=%2d  E_high=%.3e  E_low=%.3e  score=%.3e  HNR(kappa=%g)=%.3f  mean xi=%.4f\n", name, bits,
              m.energies.e_high, m.energies.e_low, m.hnr_score, opt.kappa, m.hnr, cv::mean(m.xi)[0]);
}

int calibrate() {
  const srw::SrwOptions opt;
  const std::string d = shared_dir();
  std::printf("kappa calibration (score = E_high/(E_low+eps)*2^B, images on [0,1] by full scale)\n");
  std::vector<double> scores;
  for (int i = 0; i < 50; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "thermal_raw/fieldscale/video/%04d.tiff", i);
    const cv::Mat u = srw::to_unit(load(d + "/" + name), 14);
    const srw::SrwMap m = srw::compute_srw_unit(u, 14, opt);
    scores.push_back(m.hnr_score);
    if (i % 10 == 0) row(name, u, 14, opt);
  }
  std::sort(scores.begin(), scores.end());
  std::printf("  video/0000-0049: score min %.3e median %.3e max %.3e -> kappa for HNR 0.5 at the median: %.1f\n",
              scores.front(), scores[scores.size() / 2], scores.back(), 0.5 / scores[scores.size() / 2]);
  const cv::Mat real = srw::to_unit(load(d + "/thermal_raw/fieldscale/thermal_14bit.png"), 14);
  row("thermal_raw/fieldscale/thermal_14bit.png", real, 14, opt);
  row("flir_duo_pro_r/example_radiometric.tiff",
      srw::to_unit(load(d + "/thermal_raw/flir_duo_pro_r/example_radiometric.tiff"), 14), 14, opt);
  // Synthetic controls at the real frame's mean and noise level.
  const double sigma = srw::estimate_noise_sigma(real);
  const double mean = cv::mean(real)[0];
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.f, static_cast<float>(sigma));
  cv::Mat flat(real.size(), CV_32F), fpn(real.size(), CV_32F);
  std::vector<float> col(real.cols);
  for (auto& c : col) c = n(rng);
  for (int y = 0; y < real.rows; ++y)
    for (int x = 0; x < real.cols; ++x) {
      flat.at<float>(y, x) = static_cast<float>(mean) + n(rng);
      fpn.at<float>(y, x) = static_cast<float>(mean) + col[x];
    }
  std::printf("  (noise sigma of thermal_14bit.png: %.2f counts, mean %.0f counts)\n", sigma * 16383, mean * 16383);
  row("flat + same noise", flat, 14, opt);
  row("pure column-stripe FPN (same sigma)", fpn, 14, opt);
  for (const char* f : {"190001", "190002", "200002", "200003"}) {
    const std::string vi = std::string("rgb_thermal_pairs/llvip_registered/vi/") + f + ".jpg";
    row(vi.c_str(), srw::to_unit(load(d + "/" + vi), 8), 8, opt);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  vti::keep_freed_memory_in_process();  // as in vti: the figures are the program's
  std::string frame = shared_dir() + "/thermal_raw/fieldscale/thermal_14bit.png";
  int reps = 100;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--calibrate")) return vti::report_errors("bench_srw", calibrate);
    if (!std::strcmp(argv[i], "--frame") && i + 1 < argc) frame = argv[++i];
    else if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) reps = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_srw [--frame PNG] [--reps N] | --calibrate\n");
      return 2;
    }
  }
  return vti::report_errors("bench_srw", [&] { return bench(frame, reps); });
}
