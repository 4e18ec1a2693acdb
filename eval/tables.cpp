#include "eval/tables.hpp"

#include "eval/cells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace vti::eval {

const std::vector<MetricRow>& metric_rows() {
  static const std::vector<MetricRow> rows = {
      {"ATE Rot (deg)", "ate_rot_rmse_deg", &RunRecord::ate_rot_deg},
      {"ATE Trans (m)", "ate_trans_rmse_m", &RunRecord::ate_trans_m},
      {"RTE Rot (deg)", "rte_rot_rmse_deg", &RunRecord::rte_rot_deg},
      {"RTE Trans (m)", "rte_trans_rmse_m", &RunRecord::rte_trans_m},
  };
  return rows;
}

/// Columns for the configs present and the layout's fixed ones, grouped (group order, then
/// registry order, then name).
static std::vector<TableColumn> ordered_columns(const ResultsSet& results, const GroupRegistry& registry,
                                                bool main_table_only) {
  std::map<std::string, TableColumn> cols;
  for (const auto& r : results.runs)
    if (!cols.count(r.config) && (!main_table_only || registry.lookup(r.config).main_table))
      cols[r.config] = {r.config, r.group, r.label};
  if (main_table_only)
    for (const auto& e : registry.entries())
      if (e.always && e.main_table && !cols.count(e.config)) cols[e.config] = {e.config, e.group, e.label};
  std::vector<TableColumn> out;
  for (const auto& [k, c] : cols) out.push_back(c);
  std::stable_sort(out.begin(), out.end(), [&](const TableColumn& a, const TableColumn& b) {
    const int ga = registry.group_rank(a.group), gb = registry.group_rank(b.group);
    if (ga != gb) return ga < gb;
    if (a.group != b.group) return a.group < b.group;
    const int ca = registry.config_rank(a.config), cb = registry.config_rank(b.config);
    if (ca != cb) return ca < cb;
    return a.config < b.config;
  });
  return out;
}

MetricTable build_main_table(const ResultsSet& results, const GroupRegistry& registry) {
  MetricTable t;
  t.title = "ATE / RTE per sequence and sensor configuration";
  t.columns = ordered_columns(results, registry, true);
  std::set<std::string> cfgs, seqs;
  for (const auto& c : t.columns) cfgs.insert(c.config);
  for (const auto& r : results.runs)
    if (cfgs.count(r.config)) seqs.insert(r.sequence);
  for (const auto& s : results.sequences())
    if (seqs.count(s)) t.sequences.push_back(s);
  return t;
}

MetricTable build_ablation_table(const ResultsSet& results) {
  MetricTable t;
  t.title = "SRW ablation";
  for (const auto& e : ablation_entries()) t.columns.push_back({e.config, e.group, e.label});
  // Every sequence of the run, so a variant not run yet shows as such; Table V's pair first.
  t.sequences = results.sequences();
  std::stable_sort(t.sequences.begin(), t.sequences.end(), [](const std::string& a, const std::string& b) {
    return ablation_sequence_rank(a) < ablation_sequence_rank(b);
  });
  return t;
}

std::vector<int> rank_row(const std::vector<double>& values, const std::vector<bool>& has_value, int precision) {
  const double scale = std::pow(10.0, precision);
  std::vector<double> rounded(values.size());
  std::set<double> distinct;
  for (size_t i = 0; i < values.size(); ++i)
    if (has_value[i]) {
      rounded[i] = std::round(values[i] * scale);
      distinct.insert(rounded[i]);
    }
  std::vector<int> rank(values.size(), 0);
  if (distinct.empty()) return rank;
  const double best = *distinct.begin();
  const bool has_second = distinct.size() > 1;
  const double second = has_second ? *std::next(distinct.begin()) : 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (!has_value[i]) continue;
    if (rounded[i] == best) rank[i] = 1;
    else if (has_second && rounded[i] == second) rank[i] = 2;
  }
  return rank;
}

namespace {

struct Cell {
  std::string text;
  int rank = 0;
};

/// Cells of one (sequence, metric) row across the table's columns; over seeds, only cells with
/// a number for every seed are ranked.
std::vector<Cell> row_cells(const MetricTable& t, const ResultsSet& results, const std::string& seq,
                            const MetricRow& m, int precision, CellMarkup markup) {
  std::vector<double> v(t.columns.size(), 0.0);
  std::vector<bool> has(t.columns.size(), false);
  std::vector<Cell> cells(t.columns.size());
  for (size_t c = 0; c < t.columns.size(); ++c) {
    const CellStats s = cell_stats(results, t.columns[c].config, seq, m.field);
    cells[c].text = cell_text(s, precision, markup);
    has[c] = s.complete();
    v[c] = s.mean;
  }
  const auto ranks = rank_row(v, has, precision);
  for (size_t c = 0; c < cells.size(); ++c) cells[c].rank = ranks[c];
  return cells;
}

/// Consecutive columns sharing a group: (group, count).
std::vector<std::pair<std::string, int>> group_spans(const MetricTable& t) {
  std::vector<std::pair<std::string, int>> spans;
  for (const auto& c : t.columns) {
    if (spans.empty() || spans.back().first != c.group) spans.push_back({c.group, 0});
    ++spans.back().second;
  }
  return spans;
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

std::string status_legend(bool latex) {
  return std::string("TF: tracking failure; IF: initialisation failure; crash: the run crashed; timeout: the run "
                     "timed out; n/a: no result (e.g. a baseline not installed; see warnings); not run: no run "
                     "folder. Several seeds: mean ") +
         (latex ? "$\\pm$" : "±") +
         " sample standard deviation; (k/n; TF): k of n seeds have a number, their mean is shown and not ranked.";
}

int seed_count(const ResultsSet& results) {
  std::set<uint64_t> seeds;
  for (const auto& r : results.runs) seeds.insert(r.seed);
  return static_cast<int>(seeds.size());
}

std::string protocol_note(const ResultsSet& results) {
  std::set<std::string> protocols;
  for (const auto& r : results.runs)
    if (r.has_metrics) protocols.insert(fmt::format("align {}, RTE delta {} {}", r.align, r.delta, r.delta_unit));
  std::string out;
  for (const auto& p : protocols) out += (out.empty() ? "" : "; ") + p;
  return out.empty() ? "no evaluated runs" : out;
}

}  // namespace

std::string render_markdown(const MetricTable& t, const ResultsSet& results, const TableOptions& o) {
  std::string out = "## " + t.title + "\n\n";
  if (t.empty()) return out + "(no runs)\n";
  out += "| Sequence | Metric |";
  for (const auto& c : t.columns) out += " " + md_escape(c.group) + "<br>" + md_escape(c.label) + " |";
  out += "\n|---|---|";
  for (size_t i = 0; i < t.columns.size(); ++i) out += "---:|";
  out += "\n";
  for (const auto& seq : t.sequences) {
    bool first = true;
    for (const auto& m : metric_rows()) {
      out += "| " + (first ? "**" + md_escape(seq) + "**" : std::string()) + " | " + m.name + " |";
      first = false;
      for (const auto& cell : row_cells(t, results, seq, m, o.precision, CellMarkup::kMarkdown)) {
        std::string s = cell.text;
        if (cell.rank == 1) s = "**" + s + "**";
        if (cell.rank == 2) s = "<u>" + s + "</u>";
        out += " " + s + " |";
      }
      out += "\n";
    }
  }
  out += "\nRMSE over the sequence; per row best in **bold**, second <u>underlined</u>. " + status_legend(false) +
         " Seeds in this tree: " + std::to_string(seed_count(results)) + ". Protocol: " +
         (t.protocol.empty() ? protocol_note(results) : t.protocol) +
         ".\n";
  return out;
}

std::string latex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "\\&"; break;
      case '%': out += "\\%"; break;
      case '$': out += "\\$"; break;
      case '#': out += "\\#"; break;
      case '_': out += "\\_"; break;
      case '{': out += "\\{"; break;
      case '}': out += "\\}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

std::string render_latex(const MetricTable& t, const ResultsSet& results, const TableOptions& o) {
  std::string out = "% " + t.title + " (generated by vti tables; needs booktabs and multirow)\n";
  if (t.empty()) return out + "% (no runs)\n";
  const auto spans = group_spans(t);
  out += "\\begin{table*}[t]\n\\centering\n\\caption{" + latex_escape(t.title) + "}\n";
  std::string colspec = "ll";
  for (const auto& [g, n] : spans) colspec += std::string(static_cast<size_t>(n), 'c');
  out += "\\begin{tabular}{" + colspec + "}\n\\toprule\n";
  out += " & ";
  int col = 3;
  std::string rules;
  for (const auto& [g, n] : spans) {
    out += fmt::format(" & \\multicolumn{{{}}}{{c}}{{{}}}", n, latex_escape(g));
    rules += fmt::format("\\cmidrule(lr){{{}-{}}}", col, col + n - 1);
    col += n;
  }
  out += " \\\\\n" + rules + "\n";
  out += "Sequence & Metric";
  for (const auto& c : t.columns) out += " & " + latex_escape(c.label);
  out += " \\\\\n\\midrule\n";
  for (size_t si = 0; si < t.sequences.size(); ++si) {
    const auto& seq = t.sequences[si];
    bool first = true;
    for (const auto& m : metric_rows()) {
      out += first ? "\\multirow{4}{*}{" + latex_escape(seq) + "}" : std::string();
      first = false;
      out += " & " + latex_escape(m.name);
      for (const auto& cell : row_cells(t, results, seq, m, o.precision, CellMarkup::kLatex)) {
        std::string s = cell.text;  // numbers, status words and $\pm$: nothing to escape
        if (cell.rank == 1) s = "\\textbf{" + s + "}";
        if (cell.rank == 2) s = "\\underline{" + s + "}";
        out += " & " + s;
      }
      out += " \\\\\n";
    }
    out += si + 1 < t.sequences.size() ? "\\midrule\n" : "\\bottomrule\n";
  }
  out += "\\end{tabular}\n\\\\[2pt]{\\footnotesize " + status_legend(true) + " Seeds in this tree: " +
         std::to_string(seed_count(results)) + ". Protocol: " + latex_escape(t.protocol.empty() ? protocol_note(results) : t.protocol) +
         ".}\n\\end{table*}\n";
  return out;
}

const std::vector<std::pair<std::string, std::string>>& runtime_modules() {
  static const std::vector<std::pair<std::string, std::string>> m = {
      {"preprocess", "Preprocess"},
      {"frontend_tracking", "Frontend tracking"},
      {"keyframe_preprocess", "Keyframe preprocess (other cameras)"},
      {"window_optimisation", "Sliding-window optimisation"},
      {"async_matching", "Async RGB-TIR matching"},
      {"pose_output_period", "Pose output period"},
      {"pose_latency", "Pose latency (real time)"},
  };
  return m;
}

namespace {

struct RuntimeAgg {
  double count = 0, mean_sum = 0, median_sum = 0, p95_sum = 0;
  int runs = 0;
  bool any() const { return count > 0; }
  // The overall mean is exact (count-weighted); median and P95 cannot be recombined from
  // summaries, so they are count-weighted means of the per-sequence values.
  double mean() const { return mean_sum / count; }
  double median() const { return median_sum / count; }
  double p95() const { return p95_sum / count; }
};

std::string run_mode(const RunRecord& r) {
  if (!r.stats || !r.stats->contains("mode") || !(*r.stats)["mode"].is_string()) return "unknown mode";
  return (*r.stats)["mode"].get<std::string>();
}

/// One runtime block: a configuration's runs of one mode (real-time first).
struct RuntimeBlock {
  std::string label, mode;
  std::map<std::string, RuntimeAgg> mods;
};

/// Module aggregates of one configuration's runs in one mode.
std::map<std::string, RuntimeAgg> aggregate_modules(const ResultsSet& results, const std::string& config,
                                                    const std::string& mode) {
  std::map<std::string, RuntimeAgg> mods;
  for (const auto& r : results.runs) {
    if (r.config != config || run_mode(r) != mode || !r.stats || !r.stats->contains("latency")) continue;
    const auto& lat = (*r.stats)["latency"];
    for (const auto& [key, label] : runtime_modules()) {
      if (!lat.contains(key)) continue;
      const auto& s = lat[key];
      const double n = s["count"].get<double>();
      if (n <= 0) continue;
      auto& a = mods[key];
      a.count += n;
      a.mean_sum += n * s["mean_ms"].get<double>();
      a.median_sum += n * s["median_ms"].get<double>();
      a.p95_sum += n * s["p95_ms"].get<double>();
      ++a.runs;
    }
  }
  return mods;
}

/// (config, mode) -> module -> aggregate, in table column order, real-time before other modes.
std::vector<RuntimeBlock> runtime_by_config(const ResultsSet& results, const GroupRegistry& registry) {
  std::vector<RuntimeBlock> out;
  for (const auto& c : ordered_columns(results, registry, false)) {
    std::set<std::string> modes;
    for (const auto& r : results.runs)
      if (r.config == c.config) modes.insert(run_mode(r));
    std::vector<std::string> ordered(modes.begin(), modes.end());
    std::stable_partition(ordered.begin(), ordered.end(), [](const std::string& m) { return m == "realtime"; });
    for (const auto& mode : ordered) {
      auto mods = aggregate_modules(results, c.config, mode);
      if (!mods.empty()) out.push_back({c.label, mode, std::move(mods)});
    }
  }
  return out;
}

std::string mode_note(const std::string& mode) {
  if (mode == "realtime") return "real-time runs (frames replayed at camera rate, matching asynchronous)";
  if (mode == "blocking") return "blocking runs (every stage waits for the previous one; not the paper's timing)";
  return mode + " runs";
}

/// The paper's Table VI (DAY-OUT, Core i9 2.5 GHz + RTX 4080), for reference beside ours.
struct PaperRuntime {
  const char* key;
  double mean, median, p95;
};
const std::vector<PaperRuntime>& paper_runtime() {
  static const std::vector<PaperRuntime> t = {{"preprocess", 11.29, 10.26, 16.63},
                                              {"frontend_tracking", 7.19, 6.69, 10.43},
                                              {"window_optimisation", 72.87, 75.24, 98.04},
                                              {"async_matching", 107.64, 106.48, 118.06},
                                              {"pose_output_period", 40.00, 40.00, 40.56}};
  return t;
}
const PaperRuntime* paper_runtime_of(const std::string& key) {
  for (const auto& p : paper_runtime())
    if (key == p.key) return &p;
  return nullptr;
}

const char* kRuntimeNote =
    "Mean: over all samples of all sequences. Median and P95: per-sequence values averaged with the sample "
    "counts as weights (summaries cannot be merged exactly). Times in ms.";

}  // namespace

std::string render_runtime_markdown(const ResultsSet& results, const GroupRegistry& registry) {
  std::string out = "## Runtime per module (ms)\n\n";
  const auto data = runtime_by_config(results, registry);
  if (data.empty()) return out + "(no stats.json with latency found)\n";
  for (const auto& [label, mode, mods] : data) {
    out += "### " + md_escape(label) + ": " + mode_note(mode) +
           "\n\n| Module | Mean | Median | P95 | Samples | Runs | Paper (mean / median / P95) |\n"
           "|---|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& [key, name] : runtime_modules()) {
      const PaperRuntime* p = paper_runtime_of(key);
      const std::string paper = p ? fmt::format("{:.2f} / {:.2f} / {:.2f}", p->mean, p->median, p->p95) : "-";
      auto it = mods.find(key);
      if (it == mods.end() || !it->second.any()) {
        out += "| " + name + " | n/a | n/a | n/a | 0 | 0 | " + paper + " |\n";
        continue;
      }
      const auto& a = it->second;
      out += fmt::format("| {} | {:.2f} | {:.2f} | {:.2f} | {:.0f} | {} | {} |\n", name, a.mean(), a.median(), a.p95(),
                         a.count, a.runs, paper);
    }
    out += "\n";
  }
  out += std::string(kRuntimeNote) +
         " Paper: Table VI, on DAY-OUT (Core i9 2.5 GHz, RTX 4080, MINIMA matcher on the GPU); ours on this "
         "machine, all sequences of the run.\n";
  return out;
}

std::string render_runtime_latex(const ResultsSet& results, const GroupRegistry& registry) {
  std::string out = "% Runtime per module (generated by vti tables; needs booktabs)\n";
  const auto data = runtime_by_config(results, registry);
  if (data.empty()) return out + "% (no stats.json with latency found)\n";
  out += "\\begin{table}[t]\n\\centering\n\\caption{Runtime per module (ms)}\n";
  std::string colspec = "l";
  for (size_t i = 0; i < data.size(); ++i) colspec += "ccc";
  out += "\\begin{tabular}{" + colspec + "}\n\\toprule\n";
  int col = 2;
  std::string rules;
  for (const auto& [label, mode, mods] : data) {
    out += fmt::format(" & \\multicolumn{{3}}{{c}}{{{} ({})}}", latex_escape(label), latex_escape(mode));
    rules += fmt::format("\\cmidrule(lr){{{}-{}}}", col, col + 2);
    col += 3;
  }
  out += " \\\\\n" + rules + "\nModule";
  for (size_t i = 0; i < data.size(); ++i) out += " & Mean & Median & P95";
  out += " \\\\\n\\midrule\n";
  for (const auto& [key, name] : runtime_modules()) {
    out += latex_escape(name);
    for (const auto& [label, mode, mods] : data) {
      auto it = mods.find(key);
      if (it == mods.end() || !it->second.any()) {
        out += " & n/a & n/a & n/a";
      } else {
        out += fmt::format(" & {:.2f} & {:.2f} & {:.2f}", it->second.mean(), it->second.median(), it->second.p95());
      }
    }
    out += " \\\\\n";
  }
  out += "\\bottomrule\n\\end{tabular}\n\\\\[2pt]{\\footnotesize " + latex_escape(kRuntimeNote) + "}\n\\end{table}\n";
  return out;
}

std::string render_csv(const ResultsSet& results) {
  auto q = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  };
  std::string out =
      "config,method,group,sequence,seed,status,cell,ate_rot_rmse_deg,ate_trans_rmse_m,rte_rot_rmse_deg,rte_trans_rmse_m,"
      "n_matched_poses,n_rte_pairs,delta,delta_unit,align";
  for (const auto& [key, name] : runtime_modules())
    out += "," + key + "_count," + key + "_mean_ms," + key + "_median_ms," + key + "_p95_ms";
  out += ",fps,peak_rss_mb,wall_s,mode,note\n";
  auto num = [](double v) { return fmt::format("{:.9g}", v); };
  for (const auto& r : results.runs) {
    out += q(r.config) + "," + q(r.label) + "," + q(r.group) + "," + q(r.sequence) + "," + std::to_string(r.seed) + "," + q(to_string(r.status)) + ",";
    out += (r.has_metrics ? std::string("value") : r.status_cell());
    if (r.has_metrics) {
      out += "," + num(r.ate_rot_deg) + "," + num(r.ate_trans_m) + "," + num(r.rte_rot_deg) + "," + num(r.rte_trans_m) +
             "," + std::to_string(r.n_matched_poses) + "," + std::to_string(r.n_rte_pairs) + "," + num(r.delta) + "," +
             q(r.delta_unit) + "," + q(r.align);
    } else {
      out += ",,,,,,,,,";
    }
    for (const auto& [key, name] : runtime_modules()) {
      if (r.stats && r.stats->contains("latency") && (*r.stats)["latency"].contains(key)) {
        const auto& s = (*r.stats)["latency"][key];
        out += "," + num(s["count"].get<double>()) + "," + num(s["mean_ms"].get<double>()) + "," +
               num(s["median_ms"].get<double>()) + "," + num(s["p95_ms"].get<double>());
      } else {
        out += ",,,,";
      }
    }
    auto stat = [&](const char* k) -> std::string {
      if (!r.stats || !r.stats->contains(k)) return "";
      const auto& v = (*r.stats)[k];
      if (v.is_number()) return num(v.get<double>());
      if (v.is_string()) return q(v.get<std::string>());
      return "";
    };
    out += "," + stat("fps") + "," + stat("peak_rss_mb") + "," + stat("wall_s") + "," + stat("mode") + "," + q(r.note) +
           "\n";
  }
  return out;
}

}  // namespace vti::eval
