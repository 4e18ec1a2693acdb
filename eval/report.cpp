#include "eval/report.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "eval/claims.hpp"
#include "eval/figures.hpp"
#include "eval/landscape_results.hpp"
#include "eval/paper_results.hpp"
#include "eval/plot.hpp"
#include "eval/results.hpp"
#include "eval/seeds.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

namespace {

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  require(out.good(), "cannot open file for writing", {path.string()});
  out << text;
  require(out.good(), "write failed", {path.string()});
}

void write_plots(const ResultsSet& results, const fs::path& out_dir, ReportSummary& summary) {
  const fs::path plot_dir = out_dir / "plots";
  for (const auto& seq : results.sequences()) {
    std::vector<std::unique_ptr<EvalResult>> evals;
    std::vector<MethodTrack> tracks;
    std::string gt_path;
    for (const auto& r : results.runs) {
      // One trajectory per method: the default seed's (other seeds have other ground truths).
      if (r.sequence != seq || !r.has_metrics || r.seed != kDefaultSeed) continue;
      if (r.gt_path.empty() || r.est_path.empty() || !fs::exists(r.gt_path) || !fs::exists(r.est_path)) {
        summary.warnings.push_back("plot " + seq + ": " + r.config + " skipped, eval.json's gt/est files are missing (" +
                                   r.gt_path + ", " + r.est_path + ")");
        continue;
      }
      EvalOptions opts;
      try {
        if (r.eval.contains("options")) config::apply_json(opts, r.eval["options"], r.dir + "/eval.json");
        evals.push_back(std::make_unique<EvalResult>(evaluate_files(r.gt_path, r.est_path, opts)));
      } catch (const Error& e) {
        summary.warnings.push_back("plot " + seq + ": " + r.config + " skipped: " + e.what());
        continue;
      }
      if (gt_path.empty()) gt_path = r.gt_path;
      else if (gt_path != r.gt_path)
        summary.warnings.push_back("plot " + seq + ": runs use different ground truth files; drawing " + gt_path);
      tracks.push_back({r.label, evals.back().get()});
    }
    if (tracks.empty()) continue;
    fs::create_directories(plot_dir);
    LoadOptions lo;
    lo.allow_duplicate_stamps = true;
    const TrajectoryData gt = load_trajectory(gt_path, lo);
    const std::string f1 = "plots/" + seq + "_trajectories.png", f2 = "plots/" + seq + "_ate_trans.png";
    write_png((out_dir / f1).string(), plot_top_view(seq + ": top view after alignment", gt, tracks));
    write_png((out_dir / f2).string(), plot_error_over_time(seq + ": ATE translation error", gt, tracks));
    summary.files.push_back(f1);
    summary.files.push_back(f2);
  }
}

}  // namespace

ReportSummary write_report(const std::string& results_dir, const std::string& out_dir, const ReportOptions& options,
                           GroupRegistry registry, Logger& log) {
  ReportSummary summary;
  const ResultsSet results = gather_results(results_dir, registry);
  summary.warnings = results.warnings;
  summary.n_runs = results.runs.size();
  for (const auto& r : results.runs) summary.n_with_metrics += r.has_metrics ? 1 : 0;
  fs::create_directories(out_dir);
  const fs::path out(out_dir);
  // Marks this folder as table output, so a later gather of a results tree that contains it
  // (results/<profile>/tables) does not mistake it for a configuration.
  write_text(out / kTablesMarker, "written by vti tables\n");
  auto emit = [&](const std::string& name, const std::string& text) {
    write_text(out / name, text);
    summary.files.push_back(name);
  };
  const MetricTable main_table = build_main_table(results, registry);
  std::string problems = "\n" + std::to_string(results.warnings.size()) + " input problem(s)";
  problems += results.warnings.empty() ? ".\n" : " (missing or malformed files): see warnings.txt.\n";
  emit("results.md", render_markdown(main_table, results, options.table) + problems);
  emit("results.tex", render_latex(main_table, results, options.table));
  const MetricTable ablation = build_ablation_table(results);
  emit("ablation.md", render_markdown(ablation, results, options.table));
  emit("ablation.tex", render_latex(ablation, results, options.table));
  const LandscapeSet landscapes = gather_landscapes((fs::path(results_dir) / "landscapes").string());
  for (const auto& w : landscapes.warnings) summary.warnings.push_back(w);
  emit("landscapes.md", render_landscape_markdown(landscapes, options.table.precision));
  if (write_landscape_figure(landscapes, (out / "landscapes.png").string())) summary.files.push_back("landscapes.png");
  const ClaimInputs inputs{results, landscapes};
  const auto claims = evaluate_claims(paper_claims(), inputs);
  emit("claims.md", render_claims_markdown(claims, inputs));
  emit("claims_summary.md", render_claims_summary(claims));
  const ResultsSet paper = paper_results_set(registry);
  MetricTable paper_main = build_main_table(paper, registry);
  // Only the columns the paper has (our single-modality configurations are not in it).
  paper_main.columns.erase(std::remove_if(paper_main.columns.begin(), paper_main.columns.end(),
                                          [&](const TableColumn& c) { return !paper.find(c.config, "DAY-OUT"); }),
                           paper_main.columns.end());
  paper_main.title = "The paper's results (real data, Tables II-IV), in this layout";
  paper_main.protocol = "evo, SE(3) alignment without scale, as the paper reports";
  MetricTable paper_ablation = build_ablation_table(paper);
  paper_ablation.title = "The paper's SRW ablation (Table V)";
  paper_ablation.protocol = paper_main.protocol;
  paper_ablation.columns.resize(2);  // Table V: with and without SRW
  paper_ablation.sequences = {"DAY-OUT", "GLARE-OUT"};
  emit("paper.md", render_markdown(paper_main, paper, options.table) + "\n" +
                       render_markdown(paper_ablation, paper, options.table));
  emit("paper.tex", render_latex(paper_main, paper, options.table) + "\n" +
                        render_latex(paper_ablation, paper, options.table));
  // The runtime table: the real-time runs of <results>/runtime first, then the benchmark's own.
  ResultsSet timing = results;
  const fs::path runtime_dir = fs::path(results_dir) / "runtime";
  if (fs::is_directory(runtime_dir)) {
    GroupRegistry timing_registry = registry;
    ResultsSet rt = gather_results(runtime_dir.string(), timing_registry);
    for (const auto& w : rt.warnings) summary.warnings.push_back("runtime: " + w);
    timing.runs.insert(timing.runs.begin(), rt.runs.begin(), rt.runs.end());
  }
  emit("runtime.md", render_runtime_markdown(timing, registry));
  emit("runtime.tex", render_runtime_latex(timing, registry));
  emit("results.csv", render_csv(results));
  if (options.plots) write_plots(results, out, summary);
  std::string w;
  for (const auto& s : summary.warnings) w += s + "\n";
  emit("warnings.txt", w);
  for (const auto& s : summary.warnings) log.warn("{}", s);
  return summary;
}

}  // namespace vti::eval
