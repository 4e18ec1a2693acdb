#include "baselines_adapters/run_baseline.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "baselines_adapters/common/command_template.hpp"
#include "baselines_adapters/common/run_status.hpp"
#include "baselines_adapters/registry.hpp"
#include "core/common/child_process.hpp"
#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/io/dataset.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"
#include "core/common/source_dir.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace vti::baselines {

std::vector<BaselineJob> list_jobs() {
  std::vector<BaselineJob> jobs;
  for (const auto& name : adapter_names()) {
    const Adapter& a = find_adapter(name);
    for (const Setup s : a.setups()) jobs.push_back({name, a.method(), s, setup_group(s)});
  }
  return jobs;
}

std::string default_options_path() {
  if (fs::exists("configs/baselines.json")) return "configs/baselines.json";
  const std::string p = vti::source_dir() + "/configs/baselines.json";
  if (fs::exists(p)) return p;
  return "";
}

BaselinesOptions load_options(const std::string& path) {
  if (path.empty()) return BaselinesOptions{};
  BaselinesOptions o;
  config::load_file_into(o, path);
  for (const auto& name : adapter_names()) {
    const Adapter& a = find_adapter(name);
    for (const auto& s : o.system(name).setups)
      require(a.supports(parse_setup(s)), a.method() + " does not support set-up '" + s + "'",
              {path, 0, "systems." + name + ".setups"});
  }
  return o;
}

std::string binary_env_var(const std::string& name) {
  std::string v = "VTI_";
  for (const char c : name) v += (c == '-') ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return v + "_BINARY";
}

namespace {

// One line into the run's log.txt (the child's output is appended to the same file) and to `log`.
class RunLog {
 public:
  RunLog(std::string path, Logger& log) : path_(std::move(path)), log_(log) {}
  void line(const std::string& text) {
    std::ofstream out(path_, std::ios::app);
    out << "[vti baseline] " << text << "\n";
    log_.info("{}", text);
  }

 private:
  std::string path_;
  Logger& log_;
};

// Where the binary comes from, and whether it is there. "" = not configured.
struct BinaryChoice {
  std::string path, source, problem;
};

BinaryChoice choose_binary(const std::string& name, const SystemOptions& sys, const RunOverrides& ov) {
  BinaryChoice b;
  const std::string env = binary_env_var(name);
  if (!ov.binary.empty()) {
    b.path = ov.binary, b.source = "--binary";
  } else if (const char* e = std::getenv(env.c_str()); e && *e) {
    b.path = e, b.source = "$" + env;
  } else if (!sys.binary.empty()) {
    b.path = sys.binary, b.source = "configs/baselines.json";
  }
  if (b.path.empty()) {
    b.problem = "binary not configured (set --binary, $" + env + " or \"binary\" in configs/baselines.json)";
    return b;
  }
  if (b.path.find('/') != std::string::npos) {
    b.path = fs::absolute(b.path).lexically_normal().string();
    if (!fs::exists(b.path)) b.problem = "binary " + b.path + " (from " + b.source + ") does not exist";
    return b;
  }
  // A bare name: look it up in PATH the way execvp will.
  const char* path_env = std::getenv("PATH");
  std::string dirs = path_env ? path_env : "";
  size_t p = 0;
  while (p <= dirs.size()) {
    size_t q = dirs.find(':', p);
    if (q == std::string::npos) q = dirs.size();
    const fs::path cand = fs::path(dirs.substr(p, q - p)) / b.path;
    if (!dirs.substr(p, q - p).empty() && ::access(cand.c_str(), X_OK) == 0) return b;
    p = q + 1;
  }
  b.problem = "binary '" + b.path + "' (from " + b.source + ") is not in PATH";
  return b;
}

std::string sequence_name(const io::Dataset& ds) {
  if (ds.info().contains("name") && ds.info()["name"].is_string()) return ds.info()["name"].get<std::string>();
  return fs::path(ds.root()).lexically_normal().filename().string();
}

json opt_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

BaselineResult run_baseline(const std::string& name, Setup setup, const std::string& sequence_dir,
                            const std::string& run_dir_in, const BaselinesOptions& options,
                            const RunOverrides& overrides, Logger& log) {
  const Adapter& adapter = find_adapter(name);
  if (!adapter.supports(setup)) {
    std::string known;
    for (const Setup s : adapter.setups()) known += (known.empty() ? "" : ", ") + setup_name(s);
    throw Error(adapter.method() + " does not support set-up '" + setup_name(setup) + "' (supported: " + known + ")",
                {"", 0, "setup"});
  }
  SystemOptions sys = options.system(name);
  if (overrides.timeout_s > 0) sys.timeout_s = overrides.timeout_s;
  if (!overrides.command.empty()) sys.command = overrides.command;
  const std::string format = sys.format.empty() ? adapter.output_formats().front() : sys.format;
  {
    const auto f = adapter.output_formats();
    require(std::find(f.begin(), f.end(), format) != f.end(),
            "unknown output format '" + format + "' for " + adapter.method(), {"", 0, name + ".format"});
  }

  const std::string run_dir = fs::absolute(run_dir_in).lexically_normal().string();
  fs::create_directories(run_dir);
  for (const char* stale : {"trajectory.tum", "keyframes.tum", "status.json", "stats.json", "eval.json", "log.txt"})
    fs::remove(fs::path(run_dir) / stale);
  RunLog rlog(run_dir + "/log.txt", log);

  const io::Dataset ds = io::Dataset::open(sequence_dir);
  const std::string seq_abs = fs::absolute(ds.root()).lexically_normal().string();
  io::write_kalibr(run_dir + "/calibration/camchain-imucam.yaml", run_dir + "/calibration/imu.yaml", ds.calibration());

  BaselineResult result;
  result.method = adapter.method();
  result.group = setup_group(setup);
  result.run_dir = run_dir;

  json cfg;
  cfg["system"] = name;
  cfg["method"] = adapter.method();
  cfg["group"] = result.group;
  cfg["setup"] = setup_name(setup);
  cfg["cameras"] = setup_cameras(setup);
  cfg["sequence"] = seq_abs;
  cfg["format"] = format;
  cfg["options"] = config::to_json(sys);
  cfg["status_options"] = config::to_json(options.status);
  cfg["tir"] = config::to_json(options.tir);

  json status;
  status["sequence"] = sequence_name(ds);
  // Distinct from our own configurations of the same set-up ("stereo-tir"): the tables key on it.
  status["config"] = name + "-" + setup_name(setup);
  status["method"] = adapter.method();
  status["group"] = result.group;
  status["system"] = name;
  status["initialised"] = false;
  status["init_time_s"] = nullptr;
  status["tracking_lost"] = false;
  status["lost_time_s"] = nullptr;
  status["frames_processed"] = 0;
  json stats;
  // An external process: our per-stage latencies do not exist for it; wall time and memory do.
  stats["latency"] = json::object();
  stats["mode"] = "blocking";
  stats["fps"] = nullptr;
  stats["peak_rss_mb"] = nullptr;
  stats["wall_s"] = nullptr;

  const BinaryChoice bin = choose_binary(name, sys, overrides);
  auto finish = [&](RunStatus st, const std::string& message) {
    status["status"] = to_string(st);
    status["message"] = message;
    result.status = st;
    result.message = message;
    config::write_json_file(run_dir + "/status.json", status);
    config::write_json_file(run_dir + "/stats.json", stats);
    config::write_json_file(run_dir + "/config.json", cfg);
    rlog.line(std::string("status ") + to_string(st) + ": " + message);
    return result;
  };
  cfg["binary"] = bin.path;
  cfg["binary_source"] = bin.source;
  if (!bin.problem.empty()) return finish(RunStatus::kNotAvailable, "not available: " + bin.problem);

  // A clean work folder each time: a stale native output must never pass for this run's.
  const std::string work = run_dir + "/work";
  fs::remove_all(work);
  fs::create_directories(work);
  ExportContext ctx;
  ctx.dataset = &ds;
  ctx.setup = setup;
  ctx.work_dir = work;
  ctx.tir = options.tir;
  ctx.log = &log;
  rlog.line("exporting " + setup_name(setup) + " input for " + adapter.method());
  ExportResult ex = adapter.export_inputs(ctx);
  for (const auto& n : ex.notes) rlog.line(n);
  cfg["notes"] = ex.notes;

  std::map<std::string, std::string> vars = ex.vars;
  vars["binary"] = bin.path;
  vars["work"] = work;
  vars["sequence"] = seq_abs;
  vars["extra"] = sys.extra;
  vars["run_dir"] = run_dir;
  const std::string output = substitute(sys.output, vars, name + ".output");
  vars["output"] = output;
  const std::vector<std::string> argv = expand_command(sys.command, vars, name + ".command");
  std::string cmdline;
  for (const auto& a : argv) cmdline += (cmdline.empty() ? "" : " ") + a;
  cfg["command"] = argv;
  cfg["output"] = output;
  cfg["export"] = ex.vars;
  rlog.line("running (timeout " + std::to_string(sys.timeout_s) + " s): " + cmdline);

  ProcessOptions po;
  po.cwd = work;
  po.timeout_s = sys.timeout_s;
  po.grace_s = 2.0;  // a system gets SIGTERM first, to flush its trajectory
  const ProcessResult pr = run_process(argv, run_dir + "/log.txt", po);
  stats["wall_s"] = pr.wall_s;
  stats["peak_rss_mb"] = pr.peak_rss_mb;
  cfg["exit_code"] = pr.exit_code;
  cfg["signal"] = pr.signal;
  cfg["timed_out"] = pr.timed_out;

  // Import whatever is there, also after a crash or a timeout: a partial trajectory is evidence.
  Trajectory poses;
  std::string import_problem;
  if (!fs::exists(output)) {
    import_problem = "no trajectory file " + output;
  } else {
    try {
      poses = finalize_trajectory(adapter.import_trajectory(output, format, ds.calibration(), setup), ex.frame_stamps,
                                  options.status.snap_tolerance_ms);
    } catch (const Error& e) {
      import_problem = std::string("unreadable trajectory: ") + e.what();
    }
  }
  if (!poses.empty()) io::write_tum(run_dir + "/trajectory.tum", poses);
  result.poses = poses.size();
  const OutputClass oc = classify_output(poses, ex.frame_stamps, options.status);
  status["initialised"] = oc.initialised;
  status["init_time_s"] = opt_number(oc.init_time_s);
  status["tracking_lost"] = oc.tracking_lost;
  status["lost_time_s"] = opt_number(oc.lost_time_s);
  status["frames_processed"] = oc.frames_processed;
  result.frames_processed = oc.frames_processed;
  if (pr.wall_s > 0 && oc.frames_processed > 0) stats["fps"] = oc.frames_processed / pr.wall_s;

  if (!pr.started) return finish(RunStatus::kCrashed, "could not start: " + pr.error);
  if (pr.timed_out)
    return finish(RunStatus::kTimeout, "killed after " + std::to_string(sys.timeout_s) + " s (" + std::to_string(poses.size()) +
                                 " poses written)");
  if (pr.signal != 0) return finish(RunStatus::kCrashed, "killed by signal " + std::to_string(pr.signal));
  if (pr.exit_code != 0) return finish(RunStatus::kCrashed, "exit code " + std::to_string(pr.exit_code));
  if (!import_problem.empty()) return finish(RunStatus::kInitFailure, import_problem);
  return finish(oc.status, oc.message);
}

}  // namespace vti::baselines
