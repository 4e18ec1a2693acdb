#include "eval/bench/job_plan.hpp"

#include <algorithm>
#include <filesystem>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "eval/bench/process.hpp"
#include "eval/seeds.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

const std::vector<std::string>& all_sequences() {
  static const std::vector<std::string> names{"DAY-OUT", "NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN", "INOUT-TRANS"};
  return names;
}

const std::vector<std::string>& known_configs() {
  static const std::vector<std::string> names{"mono-rgb", "stereo-rgb",   "stereo-tir",     "cross",
                                              "cross-no-srw", "cross-no-priors", "cross-rgb-only"};
  return names;
}

void validate_profile(const std::string& profile) {
  if (profile != "smoke" && profile != "quick" && profile != "full")
    throw Error("unknown profile '" + profile + "' (expected smoke, quick or full)", {"", 0, "--profile"});
}

double default_job_timeout_s(const std::string& profile) {
  validate_profile(profile);
  // Generous multiples of the sequence duration (smoke ~5 s, quick ~30 s, full ~230 s).
  if (profile == "smoke") return 180;
  if (profile == "quick") return 1200;
  return 5400;
}

std::vector<std::pair<std::string, std::string>> resolve_baselines(const std::vector<std::string>& selectors,
                                                                   const std::string& configs_dir) {
  std::vector<std::pair<std::string, std::string>> out;
  if (selectors.empty()) return out;
  const std::string path = (fs::path(configs_dir) / "baselines.json").string();
  const auto j = config::read_json_file(path);
  require(j.contains("systems") && j["systems"].is_object(), "expected an object 'systems'", {path, 0, "systems"});
  const auto& systems = j["systems"];
  auto setups_of = [&](const std::string& name) {
    std::vector<std::string> setups;
    const auto it = systems.find(name);
    if (it == systems.end()) {
      std::string list;
      for (auto s = systems.begin(); s != systems.end(); ++s) list += (list.empty() ? "" : ", ") + s.key();
      throw Error("unknown baseline '" + name + "' (configured: " + list + ")", {path, 0, "systems"});
    }
    require(it->contains("setups") && (*it)["setups"].is_array(), "expected an array",
            {path, 0, "systems." + name + ".setups"});
    for (const auto& s : (*it)["setups"]) setups.push_back(s.get<std::string>());
    return setups;
  };
  for (const auto& sel : selectors) {
    if (sel == "all") {
      for (auto s = systems.begin(); s != systems.end(); ++s)
        for (const auto& setup : setups_of(s.key())) out.emplace_back(s.key(), setup);
      continue;
    }
    const auto colon = sel.find(':');
    const std::string name = sel.substr(0, colon);
    const auto setups = setups_of(name);
    if (colon == std::string::npos) {
      for (const auto& setup : setups) out.emplace_back(name, setup);
    } else {
      const std::string setup = sel.substr(colon + 1);
      require(std::find(setups.begin(), setups.end(), setup) != setups.end(),
              "baseline '" + name + "' has no setup '" + setup + "'", {path, 0, "systems." + name + ".setups"});
      out.emplace_back(name, setup);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string SequenceRequest::folder() const { return eval::seeded_sequence_name(name, seed); }

std::vector<uint64_t> bench_seeds(const BenchOptions& o) {
  if (o.seeds.empty()) return {eval::kDefaultSeed};
  std::vector<uint64_t> s = o.seeds;
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

std::vector<Job> plan_jobs(const BenchOptions& o) {
  validate_profile(o.profile);
  require(o.jobs >= 1, "must be at least 1", {"", 0, "--jobs"});
  std::vector<std::string> sequences = o.sequences;
  if (sequences.empty() || (sequences.size() == 1 && sequences[0] == "all")) sequences = all_sequences();
  for (const auto& s : sequences)
    require(std::find(all_sequences().begin(), all_sequences().end(), s) != all_sequences().end(),
            "unknown sequence '" + s + "' (expected DAY-OUT, NIGHT-OUT, GLARE-OUT, TIR-NOISE-IN, INOUT-TRANS)",
            {"", 0, "--sequences"});

  std::vector<std::string> configs;
  const bool none = o.configs.size() == 1 && o.configs[0] == "none";
  if (!none) {
    if (o.configs.empty() || (o.configs.size() == 1 && o.configs[0] == "all")) {
      for (const auto& c : known_configs())
        if (fs::exists(fs::path(o.configs_dir) / (c + ".json"))) configs.push_back(c);
    } else {
      for (const auto& c : o.configs) {
        require(fs::exists(fs::path(o.configs_dir) / (c + ".json")),
                "no config '" + c + "' in " + o.configs_dir, {"", 0, "--configs"});
        configs.push_back(c);
      }
    }
  }

  const std::string vti = o.vti_binary.empty() ? self_executable() : o.vti_binary;
  const fs::path seq_root = fs::absolute(fs::path(o.sequences_root) / o.profile);
  const fs::path res_root = fs::absolute(fs::path(o.results_root) / o.profile);
  const std::vector<uint64_t> seeds = bench_seeds(o);
  std::vector<Job> jobs;
  for (const auto& c : configs)
    for (const auto& s : sequences)
      for (const uint64_t seed : seeds) {
        Job j;
        j.kind = "estimator";
        j.config = c;
        j.sequence = s;
        j.seed = seed;
        j.sequence_dir = (seq_root / j.request().folder()).string();
        j.run_dir = (res_root / c / j.request().folder()).string();
        j.argv = {vti, "run", "--sequence", j.sequence_dir, "--config",
                  (fs::path(o.configs_dir) / (c + ".json")).string(), "--out", j.run_dir, "--mode", o.run_mode};
        jobs.push_back(j);
      }
  for (const auto& [name, setup] : resolve_baselines(o.baselines, o.configs_dir))
    for (const auto& s : sequences)
      for (const uint64_t seed : seeds) {
        Job j;
        j.kind = "baseline";
        j.config = name + "-" + setup;
        j.sequence = s;
        j.seed = seed;
        j.sequence_dir = (seq_root / j.request().folder()).string();
        j.run_dir = (res_root / j.config / j.request().folder()).string();
        j.argv = {vti,           "baseline", "--name", name, "--setup", setup, "--sequence", j.sequence_dir,
                  "--out",       j.run_dir,  "--config", (fs::path(o.configs_dir) / "baselines.json").string()};
        jobs.push_back(j);
      }
  return jobs;
}

std::vector<Job> plan_runtime_jobs(const BenchOptions& o) {
  std::vector<Job> out;
  if (!o.runtime_runs) return out;
  const std::vector<Job> all = plan_jobs(o);
  std::string sequence;
  for (const auto& j : all)
    if (j.kind == "estimator" && (sequence.empty() || j.sequence == "DAY-OUT")) sequence = j.sequence;
  const fs::path root = fs::absolute(fs::path(o.results_root) / o.profile / kRuntimeFolder);
  for (const auto& j : all) {
    if (j.kind != "estimator" || j.sequence != sequence || j.seed != eval::kDefaultSeed) continue;
    Job r = j;
    r.run_dir = (root / j.config / j.sequence).string();
    r.argv = {j.argv[0], "run", "--sequence", j.sequence_dir, "--config", j.argv[5], "--out", r.run_dir,
              "--mode", "realtime"};
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> list_job_commands(const BenchOptions& o, const std::vector<Job>& jobs) {
  const std::string vti = o.vti_binary.empty() ? self_executable() : o.vti_binary;
  std::vector<std::string> out;
  for (const auto& j : jobs) {
    std::vector<std::string> argv{vti, "bench", "--profile", o.profile, "--sequences", j.sequence,
                                  "--out", fs::absolute(o.results_root).string(),
                                  "--seq-root", fs::absolute(o.sequences_root).string(),
                                  "--config-dir", fs::absolute(o.configs_dir).string(),
                                  "--jobs", "1", "--no-tables"};
    if (j.kind == "estimator") {
      argv.insert(argv.end(), {"--configs", j.config});
    } else {
      // "<name>-<setup>": the name is the part before the setup, which is one of the known setups.
      const std::string setup = j.argv[5];
      const std::string name = j.argv[3];
      argv.insert(argv.end(), {"--configs", "none", "--baselines", name + ":" + setup});
    }
    if (j.seed != eval::kDefaultSeed) argv.insert(argv.end(), {"--seeds", std::to_string(j.seed)});
    argv.insert(argv.end(), {"--no-landscapes", "--no-runtime"});
    if (o.force) argv.push_back("--force");
    if (o.job_timeout_s > 0) argv.insert(argv.end(), {"--timeout", std::to_string(o.job_timeout_s)});
    out.push_back(shell_join(argv));
  }
  return out;
}

}  // namespace vti::bench
