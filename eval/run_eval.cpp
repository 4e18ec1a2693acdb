#include "eval/run_eval.hpp"

#include <filesystem>

#include "core/common/error.hpp"
#include "core/config/config.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

nlohmann::json RunEvaluation::to_json() const {
  nlohmann::json j = result && evaluated ? result->to_json() : nlohmann::json::object();
  j["status"] = to_string(status.status);
  j["run_status"] = status.to_json();
  j["evaluated"] = evaluated;
  j["error"] = error.empty() ? nlohmann::json() : nlohmann::json(error);
  j["run_dir"] = run_dir;
  j["gt"] = gt_path;
  j["est"] = est_path;
  j["options"] = config::to_json(options);
  return j;
}

RunEvaluation evaluate_run(const std::string& run_dir, const std::string& gt_path, const EvalOptions& options,
                           const std::string& est_name) {
  require(fs::is_directory(run_dir), "run folder does not exist", {run_dir});
  RunEvaluation r;
  r.run_dir = run_dir;
  r.gt_path = gt_path;
  r.options = options;
  r.est_path = (fs::path(run_dir) / est_name).string();
  const std::string status_path = (fs::path(run_dir) / "status.json").string();
  if (fs::exists(status_path)) {
    r.status = read_status_record(status_path);
  } else {
    r.status.status = RunStatus::kCrashed;
    r.status.message = "status.json missing: the run did not finish";
  }
  if (r.status.ok()) {
    try {
      r.result = evaluate_files(gt_path, r.est_path, options);
      r.evaluated = true;
    } catch (const Error& e) {
      r.error = e.what();
    }
  }
  config::write_json_file((fs::path(run_dir) / "eval.json").string(), r.to_json());
  return r;
}

}  // namespace vti::eval
