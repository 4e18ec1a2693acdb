// bench_matcher: the matcher's figures (docs/matching.md).
//   bench_matcher llvip   [--data DIR] [--scale S] [--search PX]
//   bench_matcher latency [--runs N]   (one 640x512 pair, one core)
//   bench_matcher latency --sequence DIR [--config F] [--every N]   (its keyframe pairs, one core)
//   bench_matcher gates   --sequence DIR [--every N] [--config F] [--csv F]  (each candidate's fate vs GT, both sides)
//   bench_matcher costs   --sequence DIR [--every N] [--mi-radius R] [--mi-bins B]  (windowed MI against the descriptor, same candidates)
//   bench_matcher reach   --sequence DIR [--pair K]   (GT disparity histogram of the shared pixels)
//   bench_matcher align   --sequence DIR [--pair K]   (GT-warped TIR against RGB: residual shifts)
// gates and costs live in bench_gates.cpp. Prints one line per pair; nothing here is
// a test assertion.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <map>

#include "core/common/allocator.hpp"
#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"
#include "core/matching/async_matcher.hpp"
#include "core/matching/request_images.hpp"
#include "eval/matching/registered_pair_eval.hpp"
#include "core/common/source_dir.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/config/config.hpp"
#include "core/matching/matching_options.hpp"
#include "tests/matching/bench_support.hpp"
#include "eval/matching/rectified_gt.hpp"
#include "core/thermal/fieldscale.hpp"

using namespace vti;
using namespace vti::matching;
using namespace vti::matching::bench;

namespace {

int run_llvip(const std::string& dir, double scale, int search, const CpuMatcherOptions& o) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/vi")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) { std::fprintf(stderr, "no pairs under %s\n", dir.c_str()); return 1; }
  {
    const std::string kind = "ngf2";  // the descriptor, as the lines name it
    int total = 0;
    double w1 = 0, w2 = 0, ms = 0;
    std::map<std::string, int> fates, fates_right;
    int searched = 0, best_right = 0;
    for (const auto& n : names) {
      const cv::Mat vi = cv::imread(dir + "/vi/" + n, cv::IMREAD_GRAYSCALE);
      const cv::Mat ir = cv::imread(dir + "/ir/" + n, cv::IMREAD_GRAYSCALE);
      const auto s = evaluate_registered_pair(vi, ir, scale, search, o);
      std::printf("llvip %-4s %s scale=%.2f search=+-%d: candidates=%d matches=%d within1=%.3f within2=%.3f median=%.2fpx signed_median=%+.2fpx %.1fms\n",
                  kind.c_str(), n.c_str(), scale, search, s.candidates, s.matches, s.within_1px, s.within_2px,
                  s.median_error_px, s.median_signed_px, s.ms);
      for (const auto& [name, n] : s.candidate_fates) fates[name] += n;
      for (const auto& [name, n] : s.fates_best_within_2px) fates_right[name] += n;
      searched += s.searched;
      best_right += s.best_within_2px;
      total += s.matches;
      w1 += s.within_1px * s.matches;
      w2 += s.within_2px * s.matches;
      ms += s.ms;
    }
    std::printf("llvip %-4s ALL: matches=%d within1=%.3f within2=%.3f mean_ms=%.1f\n", kind.c_str(), total,
                total ? w1 / total : 0.0, total ? w2 / total : 0.0, ms / names.size());
    std::printf("llvip %-4s searched candidates %d, their best within 2 px %d (%.3f)\n", kind.c_str(), searched, best_right,
                searched ? double(best_right) / searched : 0.0);
    std::printf("llvip %-4s fates:", kind.c_str());
    for (const auto& [name, n] : fates) std::printf(" %s=%d", name.c_str(), n);
    std::printf("\nllvip %-4s fates of those whose best is within 2 px:", kind.c_str());
    for (const auto& [name, n] : fates_right) std::printf(" %s=%d", name.c_str(), n);
    std::printf("\n");
  }
  return 0;
}

// A textured 640x512 scene seen by a 0.3 m rig; TIR is polarity-flipped. Only the time matters.
int run_latency(int runs, const CpuMatcherOptions& o) {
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
  // right(x - 20) = left(x): a disparity of +20 px (z = fB / 20 = 6.75 m).
  tex(cv::Rect(20, 0, 640, 512)).convertTo(left8, CV_8U);
  cv::Mat shifted = 255.0 - tex(cv::Rect(40, 0, 640, 512));
  shifted.convertTo(right8, CV_8U);
  MatchRequest req;
  req.rgb_grey = left8;
  req.tir_8u = right8;
  {
    const std::string kind = "ngf2";  // the descriptor, as the line names it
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

// One generated pair with GT (the last one when `pair` is past the end), in the default cam0 /
// cam3 geometry: what align and reach look at.
struct OnePair {
  OnePair(const std::string& seq, int pair)
      : ds(io::Dataset::open(seq)),
        rec(pick(gt_pairs(ds, MatchingOptions{}), pair, seq)),
        geometry(make_pair_geometry(ds.calibration(), MatchingOptions{})),
        grey(read_grey_8u(rec.rgb_path)),
        depth(io::read_exr_depth(rec.depth.path)) {}
  io::Dataset ds;
  GtPair rec;
  PairGeometry geometry;
  cv::Mat grey, depth;

 private:
  static GtPair pick(const std::vector<GtPair>& pairs, int pair, const std::string& seq) {
    vti::require(!pairs.empty(), "no pair with GT depth and a TIR image", {seq, 0, ""});
    return pairs[std::min<size_t>(static_cast<size_t>(std::max(0, pair)), pairs.size() - 1)];
  }
};

// Image-level check of the rig geometry on a generated sequence: the rectified TIR is warped into
// the rectified RGB frame with the GT disparity (cam0 depth projected into cam3), then each
// 32x32 patch's residual shift (sx, sy) maximising the NCC of gradient magnitudes (polarity
// invariant) is found. With a consistent rig and renderer the residuals centre on zero.
int run_align(const std::string& seq, int pair) {
  const OnePair one(seq, pair);
  const StereoRectifier& R = one.geometry.rectifier;
  const cv::Mat& z0 = one.depth;
  thermal::Fieldscale fs;
  const cv::Mat t8 = fs.process(io::read_image(one.rec.tir_path));
  const cv::Mat L = R.rectify_left(one.grey), Rr = R.rectify_right(t8);
  const int W = L.cols, H = L.rows;
  cv::Mat mx(H, W, CV_32F, cv::Scalar(-1)), my(H, W, CV_32F, cv::Scalar(-1));
  const SE3 T_r_l = R.T_l_r().inverse();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      Vec2 uv, rr;
      if (!gt_rectified_match(R, T_r_l, z0, Vec2(x, y), 3.0, &uv, &rr)) continue;
      mx.at<float>(y, x) = static_cast<float>(rr.x());
      my.at<float>(y, x) = static_cast<float>(rr.y());
    }
  auto gradmag = [](const cv::Mat& img) {
    cv::Mat f, gx, gy, m;
    img.convertTo(f, CV_32F);
    cv::GaussianBlur(f, f, cv::Size(0, 0), 1.0);
    cv::Sobel(f, gx, CV_32F, 1, 0);
    cv::Sobel(f, gy, CV_32F, 0, 1);
    cv::magnitude(gx, gy, m);
    return m;
  };
  const cv::Mat gl = gradmag(L);
  const cv::Mat valid = (mx >= 0) & R.valid_left();
  std::vector<double> sxs, sys;
  const int P = 32;
  std::vector<cv::Mat> warped;
  std::vector<std::pair<double, double>> shifts;
  for (double sy = -2; sy <= 2.001; sy += 0.25)
    for (double sx = -2; sx <= 2.001; sx += 0.25) {
      cv::Mat w;
      cv::Mat ax = mx + sx, ay = my + sy;
      cv::remap(Rr, w, ax, ay, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      warped.push_back(gradmag(w));
      shifts.push_back({sx, sy});
    }
  for (int y0 = 0; y0 + P <= H; y0 += P)
    for (int x0 = 0; x0 + P <= W; x0 += P) {
      const cv::Rect roi(x0, y0, P, P);
      if (cv::countNonZero(valid(roi)) < P * P) continue;
      cv::Scalar m, sd;
      cv::meanStdDev(gl(roi), m, sd);
      if (sd[0] < 2.0) continue;
      double best = -2;
      size_t bi = 0;
      for (size_t k = 0; k < warped.size(); ++k) {
        cv::Mat a = gl(roi), b = warped[k](roi), r;
        cv::Scalar bm, bsd;
        cv::meanStdDev(b, bm, bsd);
        if (bsd[0] < 2.0) continue;
        cv::matchTemplate(a, b, r, cv::TM_CCOEFF_NORMED);
        const double c = r.at<float>(0, 0);
        if (c > best) { best = c; bi = k; }
      }
      if (best < 0.5) continue;
      sxs.push_back(shifts[bi].first);
      sys.push_back(shifts[bi].second);
      std::printf("patch x=%d y=%d ncc=%.2f shift=(%+.2f, %+.2f)\n", x0, y0, best, shifts[bi].first, shifts[bi].second);
    }
  auto med = [](std::vector<double> v) -> double { if (v.empty()) return NAN; std::sort(v.begin(), v.end()); return v[v.size() / 2]; };
  std::printf("align %s pair %d: %zu patches, median residual shift x=%+.2f y=%+.2f px (rectified %dx%d)\n", seq.c_str(), pair,
              sxs.size(), med(sxs), med(sys), W, H);
  return 0;
}


// What the precision gate leaves to match on a generated pair: the rectified-RGB pixels seen by
// both cameras at their GT depth, binned by GT disparity, and how many of them carry an
// x-gradient (the candidate measure) above the candidate floor.
int run_reach(const std::string& seq, int pair) {
  const OnePair one(seq, pair);
  const StereoRectifier& R = one.geometry.rectifier;
  const cv::Mat& z0 = one.depth;
  const cv::Mat L = R.rectify_left(one.grey);
  cv::Mat f, gx;
  L.convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, cv::Size(0, 0), 1.0);
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  const SE3 T_r_l = R.T_l_r().inverse();
  const double edges[] = {0, 2, 5, 7.5, 10, 15, 20, 30, 50, 1e9};
  int all[9] = {}, grad[9] = {};
  int umin = 9999, umax = -1, vmin = 9999, vmax = -1;
  for (int y = 0; y < L.rows; ++y)
    for (int x = 0; x < L.cols; ++x) {
      Vec2 uv, rr;
      if (!gt_rectified_match(R, T_r_l, z0, Vec2(x, y), 0.0, &uv, &rr)) continue;
      umin = std::min(umin, int(uv.x())); umax = std::max(umax, int(uv.x()));
      vmin = std::min(vmin, int(uv.y())); vmax = std::max(vmax, int(uv.y()));
      const double d = x - rr.x();
      int b = 0;
      while (b < 8 && d >= edges[b + 1]) ++b;
      ++all[b];
      if (std::abs(gx.at<float>(y, x)) >= 6.0) ++grad[b];
    }
  std::printf("reach %s pair %d: shared RGB box u [%d, %d] v [%d, %d]\n", seq.c_str(), pair, umin, umax, vmin, vmax);
  for (int b = 0; b < 9; ++b)
    std::printf("  d in [%5.1f, %5.1f): pixels %7d  |gx|>=6: %6d\n", edges[b], std::min(edges[b + 1], 999.0), all[b], grad[b]);
  return 0;
}


// The configured matcher on a generated sequence's keyframe-rate pairs (every Nth pair with GT
// depth and TIR), one after another on one core: rectification, matching and triangulation per
// pair, as the asynchronous worker runs them. Image decoding and Fieldscale are outside the timer.
int run_sequence_latency(const std::string& seq, int every, const MatchingOptions& mo) {
  const io::Dataset ds = io::Dataset::open(seq);
  const std::vector<GtPair> pairs = gt_pairs(ds, mo);
  const PairGeometry g = make_pair_geometry(ds.calibration(), mo);
  const std::unique_ptr<Matcher> matcher = make_matcher(builtin_matchers(), mo);
  thermal::Fieldscale fs(mo.fieldscale);
  LatencyRegistry reg;
  size_t priors = 0, n = 0;
  for (size_t k = 0; k < pairs.size(); k += std::max(1, every), ++n) {
    const MatchRequest req = read_request(pairs[k], fs);
    ScopedTimer t(reg, "pair");
    priors += run_match_pipeline(*matcher, g, mo.triangulation, req).priors.size();
  }
  if (n == 0) { std::fprintf(stderr, "no pairs with depth and TIR under %s\n", seq.c_str()); return 1; }
  const auto st = summarize_latency(reg.samples("pair"));
  std::printf("latency %s %s one-core: median=%.1fms p95=%.1fms min=%.1fms pairs=%zu priors=%zu\n", mo.matcher.c_str(),
              seq.c_str(), st.median_ms, st.p95_ms, st.min_ms, n, priors);
  return 0;
}

// Which check rejects what, against the truth: every candidate's fate (match_rectified's trace)
// on generated pairs, with its best disparity compared with the GT disparity of its rectified
// pixel. "right" = within 5% of the GT disparity (the prior inlier gate), "far" = GT d below the
// precision gate's 10 px. A check that rejects mostly right candidates is too strict.
}  // namespace

int main(int argc, char** argv) {
  vti::keep_freed_memory_in_process();  // as in vti: the figures are the program's
  CLI::App app{"bench_matcher: cross-spectral matcher figures"};
  app.require_subcommand(1);
  std::string data = vti::source_dir() + "/../shared/data/rgb_thermal_pairs/llvip_registered";
  double scale = 0.5;
  int search = 16, runs = 10;
  CpuMatcherOptions opt;
  auto* llvip = app.add_subcommand("llvip", "fraction of matches within 1/2 px on the registered LLVIP pairs");
  llvip->add_option("--data", data, "folder holding vi/ and ir/");
  llvip->add_option("--scale", scale, "resample factor (0.5 = 640x512)");
  llvip->add_option("--search", search, "disparity search half-range [px]");
  auto* lat = app.add_subcommand(
      "latency", "one 640x512 pair (or a sequence's keyframe pairs) through rectification, matching and triangulation");
  lat->add_option("--runs", runs, "repetitions");
  std::string lat_seq, lat_config;
  int lat_every = 4;
  lat->add_option("--sequence", lat_seq, "instead of the synthetic pair: a generated sequence's keyframe pairs, with the configured matcher");
  lat->add_option("--config", lat_config, "matching config for --sequence (JSON); default: in-code defaults");
  lat->add_option("--every", lat_every, "with --sequence: every Nth pair with depth and TIR");
  for (auto* s : {llvip, lat}) {
    s->add_flag("--tir-candidates,!--no-tir-candidates", opt.tir_candidates, "also pick candidates in the TIR image (default on)");
    s->add_option("--tir-cell", opt.tir_grid_cell_px, "TIR-side candidate grid cell [px] (0 = --cell)");
    s->add_option("--cell", opt.grid_cell_px, "candidate grid cell [px]");
    s->add_option("--uniqueness", opt.uniqueness_ratio, "uniqueness ratio");
    s->add_option("--min-score", opt.min_score, "minimum similarity");
    s->add_option("--split", opt.split_tolerance_px, "half-window agreement tolerance [px] (0 = off)");
    s->add_option("--tir-gradient", opt.min_tir_gradient, "TIR centre gradient floor (0 = off)");
    s->add_option("--tir-candidate-gradient", opt.tir_candidate_gradient, "TIR-side candidates' gradient floor");
    s->add_option("--lr", opt.lr_tolerance_px, "left-right tolerance [px]");
    s->add_option("--subpixel-step", opt.subpixel_step, "fine sub-pixel search step (0 = parabola)");
    s->add_option("--coarse", opt.coarse_tolerance_px, "half-resolution agreement tolerance [px] (0 = off)");
    s->add_option("--support", opt.min_support, "neighbour support count (0 = off)");
    s->add_option("--grow-rounds", opt.grow_rounds, "rounds of growing from the accepted matches (0 = off)");
    s->add_option("--grow-uniqueness", opt.grow_uniqueness, "uniqueness ratio inside the growing window");
  }
  std::string seq;
  int pair = 0;
  auto* align = app.add_subcommand("align", "residual shift of the GT-warped rectified TIR against the rectified RGB");
  align->add_option("--sequence", seq, "generated sequence folder")->required();
  align->add_option("--pair", pair, "index among the pairs with depth and TIR");
  auto* reach = app.add_subcommand("reach", "GT disparity histogram of the pixels both cameras see (one pair)");
  reach->add_option("--sequence", seq, "generated sequence folder")->required();
  reach->add_option("--pair", pair, "index among the pairs with depth and TIR");
  auto* gates = app.add_subcommand("gates", "every candidate's fate against the GT disparity (generated sequence)");
  int every = 4;
  std::string config;
  gates->add_option("--sequence", seq, "generated sequence folder")->required();
  gates->add_option("--every", every, "every Nth pair with depth and TIR");
  std::string csv_path;
  gates->add_option("--csv", csv_path, "write every candidate that reached the similarity check, with its check values and GT disparity, here");
  gates->add_option("--config", config, "matching config (JSON); default: in-code defaults");
  auto* costs = app.add_subcommand("costs", "windowed mutual information against the descriptor, same candidates (generated sequence)");
  MutualInformationOptions mio;
  costs->add_option("--sequence", seq, "generated sequence folder")->required();
  costs->add_option("--every", every, "every Nth pair with depth and TIR");
  costs->add_option("--config", config, "matching config (JSON); default: in-code defaults");
  costs->add_option("--mi-radius", mio.radius, "MI window radius [px]");
  costs->add_option("--mi-bins", mio.bins, "MI intensity levels");
  CLI11_PARSE(app, argc, argv);
  return vti::report_errors("bench_matcher", [&] {
    if (gates->parsed()) {
      cv::setNumThreads(1);
      MatchingOptions mo;
      if (!config.empty()) mo = config::load_file<MatchingOptions>(config);
      return run_gates(seq, every, mo, csv_path);
    }
    if (costs->parsed()) {
      cv::setNumThreads(1);
      const MatchingOptions mo = config.empty() ? MatchingOptions{} : config::load_file<MatchingOptions>(config);
      return run_costs(seq, every, mo, mio);
    }
    if (align->parsed()) return run_align(seq, pair);
    if (reach->parsed()) return run_reach(seq, pair);
    cv::setNumThreads(1);  // the latency target is per core
    if (llvip->parsed()) return run_llvip(data, scale, search, opt);
    if (!lat_seq.empty())
      return run_sequence_latency(lat_seq, lat_every,
                                  lat_config.empty() ? MatchingOptions{} : config::load_file<MatchingOptions>(lat_config));
    return run_latency(runs, opt);
  });
}
