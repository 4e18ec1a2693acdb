// vti calibrate --sequence SEQ --out DIR [--cameras cam0,cam1,...] [--model pinhole-radtan|pinhole-equi]
// [--check TRUE_CAMCHAIN] [--config JSON]: calibrates the rig from a circle-grid sequence
// (docs/calibration.md); writes DIR/camchain.yaml, imu.yaml, report.json, epipolar_*.png.
// vti calibrate --out DIR --check TRUE_CAMCHAIN: checks the camchain already in DIR.
#include <cstdio>
#include <sstream>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/vti/commands.hpp"
#include "eval/calib/calibrate.hpp"

namespace vti::cli {

void add_calibrate_command(CLI::App& app, Action* action) {
  struct Args {
    calib::CalibRequest q;
    std::string cameras, model, config, log_level = "info";
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Calibrate the rig from a heated circle-grid sequence (docs/calibration.md)");
  cmd->add_option("--sequence", a->q.sequence_dir,
                  "calibration sequence (calib/target.yaml + images), e.g. vti generate --sequence CALIB; without it, "
                  "--check compares the camchain already in --out");
  cmd->add_option("--out", a->q.out_dir, "output folder: camchain.yaml, imu.yaml, report.json, epipolar figure")->required();
  cmd->add_option("--cameras", a->cameras, "comma-separated cameras, the first is the reference (default: all)");
  cmd->add_option("--model", a->model, "pinhole-radtan or pinhole-equi for every camera (default: radtan RGB, equi TIR)");
  cmd->add_option("--check", a->q.check_calib, "true camchain-imucam.yaml to compare with (pass/fail per item)");
  cmd->add_option("--config", a->config, "calibration options (JSON; keys of CalibOptions)");
  cmd->add_option("--log-level", a->log_level, "debug|info|warn|error|off")->capture_default_str();
  cmd->add_flag("--quiet", a->q.quiet, "no progress bars");
  cmd->callback([a, action] {
    *action = [a] {
      if (!a->config.empty()) a->q.options = config::load_file<calib::CalibOptions>(a->config);
      if (!a->model.empty()) a->q.model = calib::parse_model(a->model);
      std::stringstream ss(a->cameras);
      for (std::string l; std::getline(ss, l, ',');)
        if (!l.empty()) a->q.cameras.push_back(l);
      Logger log(parse_log_level(a->log_level));
      require(!a->q.sequence_dir.empty() || !a->q.check_calib.empty(), "give --sequence (calibrate) or --check",
              {"", 0, "--sequence"});
      const auto r = a->q.sequence_dir.empty() ? calib::check_existing(a->q.out_dir, a->q.check_calib)
                                               : calib::calibrate(a->q, log);
      const auto& rep = r.report;
      for (const auto& [label, c] : rep["cameras"].items())
        std::printf("%s %s %s: %d/%d views used (%d detected), RMS %.3f px, f %.2f %.2f, c %.2f %.2f\n", label.c_str(),
                    c["modality"].get<std::string>().c_str(), c["model"].get<std::string>().c_str(),
                    c["views_used"].get<int>(), c["frames"].get<int>(), c["views_detected"].get<int>(),
                    c["reprojection_rms_px"].get<double>(), c["intrinsics"][0].get<double>(),
                    c["intrinsics"][1].get<double>(), c["intrinsics"][2].get<double>(), c["intrinsics"][3].get<double>());
      for (const auto& [pair, e] : rep["epipolar"].items())
        std::printf("epipolar %s: mean %.3f px, median %.3f px, p90 %.3f px over %d points\n", pair.c_str(),
                    e["mean_px"].get<double>(), e["median_px"].get<double>(), e["p90_px"].get<double>(),
                    e["points"].get<int>());
      if (rep.contains("check")) {
        for (const auto& it : rep["check"]["items"]) {
          if (!it.contains("pass")) {
            std::printf("  %-34s %10.4f %s\n", it["item"].get<std::string>().c_str(), it["value"].get<double>(),
                        it["unit"].get<std::string>().c_str());
            continue;
          }
          std::printf("  %-34s %10.4f %-3s (limit %g)  %s\n", it["item"].get<std::string>().c_str(),
                      it["value"].get<double>(), it["unit"].get<std::string>().c_str(), it["limit"].get<double>(),
                      it["pass"].get<bool>() ? "pass" : "FAIL");
        }
        std::printf("check against %s: %s\n", a->q.check_calib.c_str(), r.check_passed ? "PASS" : "FAIL");
      }
      if (a->q.sequence_dir.empty()) std::printf("updated %s/report.json\n", a->q.out_dir.c_str());
      else std::printf("wrote %s/camchain.yaml, report.json\n", a->q.out_dir.c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
