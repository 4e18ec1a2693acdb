#include "eval/results.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "eval/run_status.hpp"
#include "eval/cells.hpp"
#include "eval/landscape_results.hpp"
#include "eval/seeds.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

std::string RunRecord::status_cell() const { return failure_text(status); }

const RunRecord* ResultsSet::find(const std::string& config, const std::string& sequence) const {
  for (const auto& r : runs)
    if (r.config == config && r.sequence == sequence) return &r;
  return nullptr;
}

std::vector<const RunRecord*> ResultsSet::find_all(const std::string& config, const std::string& sequence) const {
  std::vector<const RunRecord*> out;
  for (const auto& r : runs)
    if (r.config == config && r.sequence == sequence) out.push_back(&r);
  std::stable_sort(out.begin(), out.end(), [](const RunRecord* a, const RunRecord* b) { return a->seed < b->seed; });
  return out;
}

std::vector<std::string> ResultsSet::sequences() const {
  std::set<std::string> s;
  for (const auto& r : runs) s.insert(r.sequence);
  std::vector<std::string> out(s.begin(), s.end());
  std::stable_sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    const int ra = sequence_rank(a), rb = sequence_rank(b);
    return ra != rb ? ra < rb : a < b;
  });
  return out;
}

namespace {

double number_at(const nlohmann::json& j, const char* key, const std::string& file) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) throw Error("missing or non-numeric field", {file, 0, key});
  return it->get<double>();
}

bool valid_latency_summary(const nlohmann::json& s) {
  if (!s.is_object()) return false;
  for (const char* k : {"count", "mean_ms", "median_ms", "p95_ms"})
    if (!s.contains(k) || !s[k].is_number()) return false;
  return true;
}

void read_eval(RunRecord& r, const std::string& file) {
  r.eval = config::read_json_file(file);
  const auto& j = r.eval;
  if (!j.is_object()) throw Error("eval.json must hold an object", {file});
  if (j.contains("status")) {
    if (!j["status"].is_string()) throw Error("expected a string, got " + j["status"].dump(), {file, 0, "status"});
    r.status = parse_run_status_word(j["status"].get<std::string>(), file);
  }
  const bool evaluated = j.value("evaluated", j.contains("ate_trans_rmse_m"));
  if (j.contains("error") && j["error"].is_string()) r.note = j["error"].get<std::string>();
  if (j.contains("gt") && j["gt"].is_string()) r.gt_path = j["gt"].get<std::string>();
  if (j.contains("est") && j["est"].is_string()) r.est_path = j["est"].get<std::string>();
  if (!evaluated) return;
  r.ate_rot_deg = number_at(j, "ate_rot_rmse_deg", file);
  r.ate_trans_m = number_at(j, "ate_trans_rmse_m", file);
  r.rte_rot_deg = number_at(j, "rte_rot_rmse_deg", file);
  r.rte_trans_m = number_at(j, "rte_trans_rmse_m", file);
  r.n_matched_poses = static_cast<size_t>(number_at(j, "n_matched_poses", file));
  r.n_rte_pairs = static_cast<size_t>(number_at(j, "n_rte_pairs", file));
  r.delta = number_at(j, "delta", file);
  r.delta_unit = j.value("delta_unit", std::string());
  r.align = j.value("align", std::string());
  r.has_metrics = true;
}

}  // namespace

ResultsSet gather_results(const std::string& dir, GroupRegistry& registry) {
  require(fs::is_directory(dir), "results folder does not exist", {dir});
  ResultsSet out;
  std::vector<fs::path> configs;
  // Hidden folders (the sequence cache's temporaries), table output folders and the folders the
  // report reads by name (landscapes/, runtime/) and the bench's maps/ and plots/ are not configs.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name[0] != '.' && name != "landscapes" && name != "runtime" && name != "maps" &&
        name != "plots" &&
        !fs::exists(e.path() / kTablesMarker) && !fs::exists(e.path() / kLandscapesMarker) &&
        !fs::exists(e.path() / kRuntimeMarker))
      configs.push_back(e.path());
  }
  std::sort(configs.begin(), configs.end());
  for (const auto& cdir : configs) {
    std::vector<fs::path> seqs;
    for (const auto& e : fs::directory_iterator(cdir))
      if (e.is_directory()) seqs.push_back(e.path());
    std::sort(seqs.begin(), seqs.end());
    for (const auto& sdir : seqs) {
      RunRecord r;
      r.config = cdir.filename().string();
      const SeededName name = split_seeded_name(sdir.filename().string());
      r.sequence = name.sequence;
      r.seed = name.seed;
      r.dir = sdir.string();
      const std::string status_file = (sdir / "status.json").string();
      const std::string eval_file = (sdir / "eval.json").string();
      const std::string stats_file = (sdir / "stats.json").string();
      bool status_read = false;
      if (fs::exists(status_file)) {
        try {
          const StatusRecord st = read_status_record(status_file);
          r.status = st.status;
          r.method = st.method;
          r.group = st.group;
          status_read = true;
        } catch (const Error& e) {
          out.warnings.push_back("malformed status.json: " + std::string(e.what()));
        }
      } else {
        out.warnings.push_back("missing status.json: " + status_file);
      }
      const RunStatus status_from_file = r.status;
      if (fs::exists(eval_file)) {
        try {
          read_eval(r, eval_file);
          const bool downgraded =
              status_from_file == RunStatus::kOk && r.status == RunStatus::kTrackingFailure && !r.has_metrics;
          if (status_read && downgraded) {
            // The bench's verdict on a run that claimed ok but whose trajectory could not be
            // evaluated (eval/bench/evaluate_job.cpp): a tracking failure, reason in the note.
          } else if (status_read && r.status != status_from_file) {
            out.warnings.push_back("status disagrees between " + status_file + " (" + to_string(status_from_file) + ") and " +
                                   eval_file + " (" + to_string(r.status) + "); using status.json");
            r.status = status_from_file;
            if (r.status != RunStatus::kOk) r.has_metrics = false;
          }
        } catch (const Error& e) {
          r.has_metrics = false;
          out.warnings.push_back("malformed eval.json: " + std::string(e.what()));
        }
      } else if (r.status == RunStatus::kOk) {
        out.warnings.push_back("missing eval.json for a run with status ok: " + eval_file);
      }
      if (r.status == RunStatus::kOk && !r.has_metrics && fs::exists(eval_file) && !r.note.empty())
        out.warnings.push_back("run " + r.config + "/" + r.sequence + " is ok but was not evaluated: " + r.note);
      if (r.status != RunStatus::kOk) r.has_metrics = false;  // TF/IF never print numbers
      if (fs::exists(stats_file)) {
        try {
          const auto j = config::read_json_file(stats_file);
          if (!j.is_object()) throw Error("stats.json must hold an object", {stats_file});
          if (j.contains("latency")) {
            if (!j["latency"].is_object()) throw Error("expected an object", {stats_file, 0, "latency"});
            for (const auto& [k, v] : j["latency"].items())
              if (!valid_latency_summary(v))
                throw Error("expected {count, mean_ms, median_ms, p95_ms}", {stats_file, 0, "latency." + k});
          }
          r.stats = j;
        } catch (const Error& e) {
          out.warnings.push_back("malformed stats.json: " + std::string(e.what()));
        }
      }
      ConfigEntry entry = registry.lookup(r.config);
      if (!r.group.empty()) {
        registry.add_group(r.group);
        entry.group = r.group;
      }
      if (r.group.empty()) r.group = entry.group;
      r.label = r.method.empty() ? entry.label : r.method;
      out.runs.push_back(std::move(r));
    }
  }
  if (out.runs.empty()) out.warnings.push_back("no <config>/<sequence>/ run folders found under " + dir);
  return out;
}

}  // namespace vti::eval
