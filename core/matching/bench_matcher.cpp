// bench_matcher: the figures behind core/matching/README.md.
//   bench_matcher llvip   [--data DIR] [--descriptor goh|ngf|lss|all] [--scale S] [--search PX]
//   bench_matcher latency [--descriptor ...] [--runs N]   (one 640x512 pair, one core)
// Prints one line per pair / descriptor; nothing here is a test assertion.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/latency_stats.hpp"
#include "core/matching/async_matcher.hpp"
#include "core/matching/registered_pair_eval.hpp"
#include "core/common/source_dir.hpp"

using namespace vti;
using namespace vti::matching;

namespace {

std::vector<std::string> kinds_of(const std::string& d) {
  if (d == "all") return {"goh", "ngf", "lss"};
  return {d};
}

int run_llvip(const std::string& dir, const std::string& desc, double scale, int search, const CpuMatcherOptions& base) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/vi")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) { std::fprintf(stderr, "no pairs under %s\n", dir.c_str()); return 1; }
  for (const auto& kind : kinds_of(desc)) {
    CpuMatcherOptions o = base;
    o.descriptor = kind;
    int total = 0;
    double w1 = 0, w2 = 0, ms = 0;
    for (const auto& n : names) {
      const cv::Mat vi = cv::imread(dir + "/vi/" + n, cv::IMREAD_GRAYSCALE);
      const cv::Mat ir = cv::imread(dir + "/ir/" + n, cv::IMREAD_GRAYSCALE);
      const auto s = evaluate_registered_pair(vi, ir, scale, search, o);
      std::printf("llvip %-4s %s scale=%.2f search=+-%d: candidates=%d matches=%d within1=%.3f within2=%.3f median=%.2fpx %.1fms\n",
                  kind.c_str(), n.c_str(), scale, search, s.candidates, s.matches, s.within_1px, s.within_2px,
                  s.median_error_px, s.ms);
      total += s.matches;
      w1 += s.within_1px * s.matches;
      w2 += s.within_2px * s.matches;
      ms += s.ms;
    }
    std::printf("llvip %-4s ALL: matches=%d within1=%.3f within2=%.3f mean_ms=%.1f\n", kind.c_str(), total,
                total ? w1 / total : 0.0, total ? w2 / total : 0.0, ms / names.size());
  }
  return 0;
}

// A textured 640x512 scene seen by a 0.3 m rig; TIR is polarity-flipped. Only the time matters.
int run_latency(const std::string& desc, int runs, const CpuMatcherOptions& base) {
  CameraCalibration l, r;
  for (auto* c : {&l, &r}) {
    c->model.width = 640;
    c->model.height = 512;
    c->model.fx = c->model.fy = 450;
    c->model.cx = 319.5;
    c->model.cy = 255.5;
  }
  l.label = "cam0";
  r.label = "cam3";
  r.T_b_c = SE3(Quat::Identity(), Vec3(0.3, 0, 0));
  auto geometry = std::make_shared<PairGeometry>(l, r);
  geometry->min_depth_m = 1.0;
  geometry->max_depth_m = 80.0;
  cv::Mat noise(128, 160, CV_32F);
  cv::randu(noise, 0, 255);
  cv::Mat tex;
  cv::resize(noise, tex, cv::Size(700, 512), 0, 0, cv::INTER_CUBIC);
  cv::Mat left8, right8;
  tex(cv::Rect(40, 0, 640, 512)).convertTo(left8, CV_8U);
  cv::Mat shifted = 255.0 - tex(cv::Rect(20, 0, 640, 512));
  shifted.convertTo(right8, CV_8U);
  MatchRequest req;
  req.rgb_grey = left8;
  req.tir_8u = right8;
  for (const auto& kind : kinds_of(desc)) {
    CpuMatcherOptions o = base;
    o.descriptor = kind;
    CpuMatcher m(o);
    LatencyRegistry reg;
    size_t priors = 0;
    for (int i = 0; i < runs; ++i) {
      ScopedTimer t(reg, "pair");
      const MatchOutput out = run_match_pipeline(m, *geometry, TriangulationOptions{}, req);
      priors = out.priors.size();
    }
    const auto s = summarize_latency(reg.samples("pair"));
    std::printf("latency %-4s 640x512 one-core: median=%.1fms p95=%.1fms min=%.1fms runs=%d priors=%zu\n", kind.c_str(),
                s.median_ms, s.p95_ms, s.min_ms, runs, priors);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_matcher: cross-spectral matcher figures"};
  app.require_subcommand(1);
  std::string data = vti::source_dir() + "/../shared/data/rgb_thermal_pairs/llvip_registered";
  std::string desc = "all";
  double scale = 0.5;
  int search = 16, runs = 10;
  CpuMatcherOptions opt;
  auto* llvip = app.add_subcommand("llvip", "fraction of matches within 1/2 px on the registered LLVIP pairs");
  llvip->add_option("--data", data, "folder holding vi/ and ir/");
  llvip->add_option("--scale", scale, "resample factor (0.5 = 640x512)");
  llvip->add_option("--search", search, "disparity search half-range [px]");
  auto* lat = app.add_subcommand("latency", "one 640x512 pair through rectification, matching and triangulation");
  lat->add_option("--runs", runs, "repetitions");
  for (auto* s : {llvip, lat}) {
    s->add_option("--descriptor", desc, "goh|ngf|lss|all");
    s->add_option("--cell", opt.grid_cell_px, "candidate grid cell [px]");
    s->add_option("--uniqueness", opt.uniqueness_ratio, "uniqueness ratio");
    s->add_option("--min-score", opt.min_score, "minimum similarity");
  }
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);  // the latency target is per core
  if (llvip->parsed()) return run_llvip(data, desc, scale, search, opt);
  return run_latency(desc, runs, opt);
}
