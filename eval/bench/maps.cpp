#include "eval/bench/maps.hpp"

#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "core/common/child_process.hpp"
#include "core/io/kalibr.hpp"
#include "eval/seeds.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

namespace {
nlohmann::json read_json(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f, nullptr, false);
}

// The run's host camera (sensors.cameras[0]) is thermal: its map has temperatures.
bool hosted_by_tir(const fs::path& run) {
  const auto cfg = read_json(run / "config.json");
  if (cfg.is_discarded() || !cfg.contains("sensors") || !cfg["sensors"].contains("cameras") ||
      cfg["sensors"]["cameras"].empty())
    return false;
  try {
    const Calibration c = io::read_kalibr((run / "calibration" / "camchain-imucam.yaml").string(),
                                          (run / "calibration" / "imu.yaml").string());
    return c.camera(cfg["sensors"]["cameras"][0].get<std::string>()).modality == Modality::kThermal;
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

std::vector<std::string> render_maps(const std::string& vti, const std::vector<Job>& jobs, const std::string& results_dir,
                                     Logger& log) {
  std::map<std::string, std::pair<double, const Job*>> best;  // per sequence: lowest ATE
  for (const auto& j : jobs) {
    if (j.kind != "estimator" || j.seed != eval::kDefaultSeed || !fs::exists(fs::path(j.run_dir) / "points.ply")) continue;
    const auto status = read_json(fs::path(j.run_dir) / "status.json");
    const auto ev = read_json(fs::path(j.run_dir) / "eval.json");
    if (status.is_discarded() || status.value("status", "") != "ok" || ev.is_discarded() ||
        !ev.contains("ate_trans_rmse_m") || !ev["ate_trans_rmse_m"].is_number() || !hosted_by_tir(j.run_dir))
      continue;
    const double ate = ev["ate_trans_rmse_m"].get<double>();
    auto it = best.find(j.sequence);
    if (it == best.end() || ate < it->second.first) best[j.sequence] = {ate, &j};
  }
  std::vector<std::string> written;
  const fs::path plots = fs::path(results_dir) / "plots";
  for (const auto& [seq, pick] : best) {
    const Job& j = *pick.second;
    const fs::path out = fs::path(results_dir) / "maps" / seq;
    fs::create_directories(out);
    const ProcessResult r = run_process({vti, "map", "--run", j.run_dir, "--out", out.string(), "--sequence", j.sequence_dir},
                                        (out / "map.log").string(), ProcessOptions{"", 600, 0});
    if (!r.ok()) {
      log.warn("bench: map of {} ({}) failed ({}); see {}", seq, j.config, r.describe(), (out / "map.log").string());
      continue;
    }
    fs::create_directories(plots);
    const fs::path png = plots / (seq + "_map.png");
    fs::copy_file(out / "map.png", png, fs::copy_options::overwrite_existing);
    written.push_back(png.string());
    log.info("bench: map of {} from {} (ATE {:.3f} m): {}", seq, j.config, pick.first, png.string());
  }
  return written;
}

}  // namespace vti::bench
