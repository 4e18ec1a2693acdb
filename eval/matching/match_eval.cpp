#include "eval/matching/match_eval.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"
#include "core/common/progress.hpp"
#include "core/config/config.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "eval/matching/prior_scoring.hpp"
#include "core/matching/request_images.hpp"
#include "eval/matching/shared_region.hpp"
#include "eval/figures.hpp"
#include "eval/plot.hpp"

namespace vti::matching {

namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  const size_t n = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + n, v.end());
  if (v.size() % 2) return v[n];
  const double hi = v[n];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + n));
}

nlohmann::json num_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

cv::Scalar error_colour(double rel) {  // BGR
  if (!std::isfinite(rel)) return {255, 128, 0};  // no ground truth (sky): blue
  if (rel < 0.02) return {0, 200, 0};
  if (rel < 0.05) return {0, 220, 255};
  return {0, 0, 255};
}

// One pair's matches coloured by error: left the RGB image (priors and seeds), right the
// Fieldscale TIR (priors).
cv::Mat matches_figure(const MatchRequest& req, const MatchOutput& out, const std::vector<double>& prior_rel, size_t k) {
  cv::Mat canvas, tir_bgr;
  cv::cvtColor(req.rgb_grey, canvas, cv::COLOR_GRAY2BGR);
  cv::cvtColor(req.tir_8u, tir_bgr, cv::COLOR_GRAY2BGR);
  for (const auto& s : out.seeds) cv::circle(canvas, cv::Point2d(s.uv_rgb.x(), s.uv_rgb.y()), 1, {160, 160, 160}, -1, cv::LINE_AA);
  for (size_t i = 0; i < out.priors.size(); ++i) {
    const auto& p = out.priors[i];
    cv::circle(canvas, cv::Point2d(p.uv_rgb.x(), p.uv_rgb.y()), 3, error_colour(prior_rel[i]), -1, cv::LINE_AA);
    cv::circle(tir_bgr, cv::Point2d(p.uv_tir.x(), p.uv_tir.y()), 3, error_colour(prior_rel[i]), -1, cv::LINE_AA);
  }
  cv::Mat both(std::max(canvas.rows, tir_bgr.rows), canvas.cols + tir_bgr.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  canvas.copyTo(both(cv::Rect(0, 0, canvas.cols, canvas.rows)));
  tir_bgr.copyTo(both(cv::Rect(canvas.cols, 0, tir_bgr.cols, tir_bgr.rows)));
  cv::putText(both, "priors: green <2%, yellow <5%, red >=5% rel. depth error, blue no GT; grey: seeds", {8, 18},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
  char label[96];
  std::snprintf(label, sizeof label, "pair %zu (t = %.2f s): %zu priors, %zu seeds", k, req.t_ns * 1e-9, out.priors.size(),
                out.seeds.size());
  cv::putText(both, label, {8, 38}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
  return both;
}

}  // namespace

nlohmann::json run_match_eval(const std::string& sequence_dir, const std::string& out_dir,
                              const MatchingOptions& options, const MatchEvalOptions& eval, Logger& log) {
  const io::Dataset ds = io::Dataset::open(sequence_dir);
  const Calibration& calib = ds.calibration();
  const std::string& tir_cam = options.tir_camera;
  require(calib.has_camera("cam0") && calib.has_camera(tir_cam), "sequence needs cam0 (RGB) and " + tir_cam + " (TIR, tir_camera)",
          {sequence_dir + "/calib/camchain-imucam.yaml", 0, "cam0/" + tir_cam});
  const auto depth = ds.depth_frames("cam0");
  require(!depth.empty(), "no ground-truth depth", {sequence_dir + "/mav0/depth/cam0/data.csv", 0, ""});
  std::map<int64_t, std::string> rgb, tir;
  for (const auto& r : ds.frames("cam0")) rgb[r.t_ns] = r.path;
  for (const auto& r : ds.frames(tir_cam)) tir[r.t_ns] = r.path;
  const auto frozen_stamps = ds.frozen_stamps(tir_cam);
  const std::set<int64_t> frozen(frozen_stamps.begin(), frozen_stamps.end());

  // Keyframe-rate pairs: frames with depth, a TIR image (none during a NUC) that is not a repeat.
  std::vector<ImageRecord> pairs;
  int skipped_tir = 0;
  for (size_t i = 0; i < depth.size(); ++i) {
    const int64_t t = depth[i].t_ns;
    if (!rgb.count(t)) continue;
    if (!tir.count(t) || frozen.count(t)) { ++skipped_tir; continue; }
    pairs.push_back(depth[i]);
  }
  std::vector<ImageRecord> chosen;
  const size_t step = static_cast<size_t>(std::max(1, eval.every));
  for (size_t i = static_cast<size_t>(std::max(0, eval.first_pair)); i < pairs.size(); i += step) {
    chosen.push_back(pairs[i]);
    if (eval.max_pairs > 0 && static_cast<int>(chosen.size()) >= eval.max_pairs) break;
  }
  require(!chosen.empty(),
          eval.first_pair > 0 ? "no synchronised RGB/TIR pair with depth at or after pair " + std::to_string(eval.first_pair) + " (of " +
                                    std::to_string(pairs.size()) + ")"
                              : std::string("no synchronised RGB/TIR pair with depth"),
          {sequence_dir, 0, eval.first_pair > 0 ? "first_pair" : ""});

  const auto geometry = std::make_shared<PairGeometry>(make_pair_geometry(calib, options));
  const MatcherRegistry registry = builtin_matchers();
  std::unique_ptr<Matcher> matcher = make_matcher(registry, options);
  thermal::Fieldscale fieldscale(options.fieldscale);
  log.info("match-eval: {} pairs of {} (every {}), matcher {}, rectified {}x{} f={:.1f} B={:.3f} m", chosen.size(),
           sequence_dir, eval.every, matcher->name(), geometry->rectifier.rectified().width,
           geometry->rectifier.rectified().height, geometry->rectifier.focal_px(), geometry->rectifier.baseline_m());

  // The spread grid covers what both cameras see (the TIR's narrower field covers only the
  // middle of the RGB image), at the farthest depth a prior can have: the precision gate's
  // smallest disparity. Nearer priors shift along the baseline by their extra disparity.
  const TriangulationOptions& tri = options.triangulation;
  const double min_prior_d = std::max({tri.min_disparity_px, tri.max_rel_sigma > 0 ? tri.sigma_disparity_px / tri.max_rel_sigma : 0.0, 1e-3});
  const double region_depth_m = std::clamp(geometry->rectifier.fb() / min_prior_d, tri.min_depth_m, tri.max_depth_m);
  const cv::Rect2d region = shared_region_rgb(calib.camera("cam0"), calib.camera(tir_cam), region_depth_m);
  log.info("match-eval: spread grid over the shared region u [{:.0f}, {:.0f}) v [{:.0f}, {:.0f}) of cam0 (depth {:.1f} m)",
           region.x, region.x + region.width, region.y, region.y + region.height, region_depth_m);
  fs::create_directories(out_dir);
  const int g = std::max(1, eval.spread_grid);
  const CameraModel& cam0 = calib.camera("cam0").model;
  nlohmann::json jpairs = nlohmann::json::array();
  std::vector<double> all_rel, latencies, fs_ms, per_pair_priors;
  std::vector<double> seed_rel, signed_rel, disp_abs;
  size_t edge_total = 0, off_edge_with_gt = 0, off_edge_inliers = 0;
  size_t all_inliers = 0, all_with_gt = 0;
  std::map<std::string, size_t> reasons_total, fates_total, tir_fates_total;
  // The priors whose candidate was picked in the TIR image (tir_candidates), and how many are right.
  size_t tir_side_priors = 0, tir_side_with_gt = 0, tir_side_inliers = 0;
  // ... and those grown from accepted matches (grow_rounds).
  size_t grown_priors = 0, grown_with_gt = 0, grown_inliers = 0;
  ProgressBar bar("match-eval", chosen.size(), eval.quiet);
  // Every prior with its GT, for offline analysis of the error structure.
  std::ofstream csv(out_dir + "/match_priors.csv");
  csv << "pair,u_rgb,v_rgb,u_tir,v_tir,disparity_px,rho_hat,rho_gt,rel_error,score,on_depth_edge,tir_side,grown\n";
  // The PNG shows the pair with the most priors (a pair without any shows nothing).
  cv::Mat best_png;
  size_t best_priors = 0;
  // Priors, seeds and the inlier rate per pair along the sequence (match_eval_pairs.png: where
  // the priors come from), and each pair's spread.
  eval::MatchEvalPairs along;
  along.title = "match-eval " + fs::path(sequence_dir).filename().string() + ": " + matcher->name() +
                (eval.every > 1 ? ", every " + std::to_string(eval.every) + "th pair" : ", every pair");
  std::vector<double> spreads;
  for (size_t k = 0; k < chosen.size(); ++k) {
    const int64_t t = chosen[k].t_ns;
    MatchRequest req;
    req.keyframe_id = static_cast<int64_t>(k);
    req.t_ns = t;
    req.rgb_grey = read_grey_8u(rgb[t]);
    const double t_fs = now_ms();
    req.tir_8u = fieldscale.process(io::read_image(tir[t]));
    fs_ms.push_back(now_ms() - t_fs);
    const cv::Mat depth_gt = io::read_exr_depth(chosen[k].path);
    require(depth_gt.cols == cam0.width && depth_gt.rows == cam0.height, "depth map size differs from cam0",
            {chosen[k].path, 0, "resolution"});

    const MatchOutput out = run_match_pipeline(*matcher, *geometry, options.triangulation, req);
    latencies.push_back(out.compute_ms);
    PriorScoringOptions so;
    so.inlier_rel = eval.inlier_rel;
    so.spread_grid = g;
    so.spread_region = region;
    const PriorScore sc = score_priors(out.priors, depth_gt, cam0, so);
    const std::vector<double>& rel = sc.rel;
    const size_t inliers = sc.inliers;
    const std::vector<double>& prior_rel = sc.per_prior_rel;
    signed_rel.insert(signed_rel.end(), sc.signed_rel.begin(), sc.signed_rel.end());
    for (double e : sc.disparity_error_px) disp_abs.push_back(std::abs(e));
    edge_total += sc.on_depth_edge;
    off_edge_with_gt += sc.with_gt_off_edge;
    off_edge_inliers += sc.inliers_off_edge;
    for (size_t i = 0; i < out.priors.size(); ++i) {
      const MatchPoint& p = out.priors[i];
      csv << k << ',' << p.uv_rgb.x() << ',' << p.uv_rgb.y() << ',' << p.uv_tir.x() << ',' << p.uv_tir.y() << ','
          << p.disparity_px << ',' << p.rho_hat << ',' << sc.per_prior_rho_gt[i] << ',' << sc.per_prior_rel[i] << ','
          << p.score << ',' << int(sc.per_prior_edge[i]) << ',' << int(p.tir_side) << ',' << int(p.grown) << '\n';
    }
    tir_side_priors += sc.tir_side;
    tir_side_with_gt += sc.tir_side_with_gt;
    tir_side_inliers += sc.tir_side_inliers;
    grown_priors += sc.grown;
    grown_with_gt += sc.grown_with_gt;
    grown_inliers += sc.grown_inliers;
    for (const auto& [name, n] : out.tir_side_fates) tir_fates_total[name] += n;
    for (const auto& [name, n] : out.candidate_fates) fates_total[name] += n;
    std::map<std::string, int> reasons;
    for (const auto& s : out.seeds) {
      ++reasons[reject_reason_name(s.reason)];
      ++reasons_total[reject_reason_name(s.reason)];
      const double z = gt_depth_at(depth_gt, s.uv_rgb);
      if (z > 0 && s.rho_hat > 0) seed_rel.push_back(std::abs(s.rho_hat - 1.0 / z) * z);
    }
    const double spread = sc.spread_max_cell_fraction;
    all_rel.insert(all_rel.end(), rel.begin(), rel.end());
    all_inliers += inliers;
    all_with_gt += rel.size();
    per_pair_priors.push_back(static_cast<double>(out.priors.size()));
    jpairs.push_back({{"t_ns", t},
                      {"candidates", out.candidates},
                      {"candidate_fates", out.candidate_fates},
                      {"tir_side_candidate_fates", out.tir_side_fates},
                      {"n_priors_tir_side", sc.tir_side},
                      {"n_priors_grown", sc.grown},
                      {"n_priors", out.priors.size()},
                      {"n_seeds", out.seeds.size()},
                      {"seed_reasons", reasons},
                      {"n_priors_with_gt", rel.size()},
                      {"inlier_rate", rel.empty() ? nlohmann::json(nullptr) : nlohmann::json(inliers / double(rel.size()))},
                      {"median_rel_depth_error", num_or_null(median(rel))},
                      {"spread_max_cell_fraction", num_or_null(spread)},
                      {"spread_max_cell_fraction_whole_image", num_or_null(sc.spread_max_cell_fraction_image)},
                      {"latency_ms", out.compute_ms},
                      {"fieldscale_ms", fs_ms.back()}});

    if (best_png.empty() || out.priors.size() > best_priors) {
      best_priors = out.priors.size();
      best_png = matches_figure(req, out, prior_rel, k);
    }
    along.t_s.push_back((t - chosen.front().t_ns) * 1e-9);
    along.priors.push_back(static_cast<double>(out.priors.size()));
    along.seeds.push_back(static_cast<double>(out.seeds.size()));
    along.inlier_rate.push_back(rel.empty() ? NAN : inliers / double(rel.size()));
    if (std::isfinite(spread)) spreads.push_back(spread);
    bar.update(k + 1);
  }
  bar.finish();
  if (!best_png.empty()) io::write_png(out_dir + "/match_eval.png", best_png);
  eval::write_png(out_dir + "/match_eval_pairs.png", eval::plot_match_eval_pairs(along));

  nlohmann::json j = {
      {"sequence", ds.info().value("name", fs::path(sequence_dir).filename().string())},
      {"matcher", matcher->name()},
      {"pairs_evaluated", chosen.size()},
      {"pairs_skipped_no_tir", skipped_tir},
      {"every", eval.every},
      {"first_pair", eval.first_pair},
      {"priors_per_pair_median", num_or_null(median(per_pair_priors))},
      {"prior_inlier_rate", all_with_gt ? nlohmann::json(all_inliers / double(all_with_gt)) : nlohmann::json(nullptr)},
      {"prior_inlier_threshold_rel", eval.inlier_rel},
      {"median_rel_depth_error", num_or_null(median(all_rel))},
      {"median_signed_rel_inverse_depth_error", num_or_null(median(signed_rel))},  // bias check
      {"seed_median_rel_depth_error", num_or_null(median(seed_rel))},
      // Diagnostics: rectified disparity error against the GT and the share of priors whose GT
      // is ambiguous because the 3x3 GT neighbourhood spans a depth edge.
      {"median_abs_disparity_error_px", num_or_null(median(disp_abs))},
      {"disparity_error_within_0_5px", disp_abs.empty() ? nlohmann::json(nullptr)
           : nlohmann::json(std::count_if(disp_abs.begin(), disp_abs.end(), [](double e) { return e <= 0.5; }) / double(disp_abs.size()))},
      {"disparity_error_over_2px", disp_abs.empty() ? nlohmann::json(nullptr)
           : nlohmann::json(std::count_if(disp_abs.begin(), disp_abs.end(), [](double e) { return e > 2.0; }) / double(disp_abs.size()))},
      {"priors_on_depth_edge_fraction", all_with_gt ? nlohmann::json(edge_total / double(all_with_gt)) : nlohmann::json(nullptr)},
      {"prior_inlier_rate_off_depth_edges", off_edge_with_gt ? nlohmann::json(off_edge_inliers / double(off_edge_with_gt)) : nlohmann::json(nullptr)},
      {"seed_reasons", reasons_total},
      // The matcher's own rejection histogram: which check ended each candidate (first failing).
      {"candidate_fates", fates_total},
      {"tir_side_candidate_fates", tir_fates_total},
      {"tir_side_priors", tir_side_priors},
      {"tir_side_prior_inlier_rate", tir_side_with_gt ? nlohmann::json(tir_side_inliers / double(tir_side_with_gt)) : nlohmann::json(nullptr)},
      {"grown_priors", grown_priors},
      {"grown_prior_inlier_rate", grown_with_gt ? nlohmann::json(grown_inliers / double(grown_with_gt)) : nlohmann::json(nullptr)},
      {"latency_ms_median", num_or_null(median(latencies))},
      {"latency", summarize_latency(latencies).to_json()},
      {"fieldscale_ms_median", num_or_null(median(fs_ms))},
      {"spread_grid", g},
      {"spread_max_cell_fraction_median", num_or_null(median(spreads))},
      {"spread_max_cell_fraction_max",
       spreads.empty() ? nlohmann::json(nullptr) : nlohmann::json(*std::max_element(spreads.begin(), spreads.end()))},
      {"spread_region", {{"u0", region.x}, {"v0", region.y}, {"width", region.width}, {"height", region.height},
                         {"depth_m", region_depth_m}}},
      {"rectified", {{"width", geometry->rectifier.rectified().width}, {"height", geometry->rectifier.rectified().height},
                     {"focal_px", geometry->rectifier.focal_px()}, {"baseline_m", geometry->rectifier.baseline_m()}}},
      {"config", config::to_json(options)},
      {"pairs", jpairs}};
  config::write_json_file(out_dir + "/match_eval.json", j);
  std::string hist;
  for (const auto& [name, n] : fates_total) hist += (hist.empty() ? "" : ", ") + name + " " + std::to_string(n);
  log.info("match-eval: candidate fates (first failing check): {}", hist);
  log.info("match-eval: priors/pair median {}, inlier rate {:.3f} ({} of {} with GT), median rel err {:.4f}, latency median {:.1f} ms",
           median(per_pair_priors), all_with_gt ? all_inliers / double(all_with_gt) : NAN, all_inliers, all_with_gt,
           median(all_rel), median(latencies));
  return j;
}

}  // namespace vti::matching
