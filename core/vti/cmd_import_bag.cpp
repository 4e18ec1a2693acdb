// vti import-bag: a ROS1 bag into the extended ASL sequence layout. Parsing only; the work is
// in core/bag.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/bag/import_bag.hpp"
#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_import_bag_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("import-bag", "Convert a ROS1 bag into a sequence folder (docs/bags.md)");
  struct Args {
    std::string bag, topics, calib, imu_calib, out, log_level = "info";
    bag::BagImportOptions options;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--bag", args->bag, "the .bag file")->required();
  cmd->add_option("--topics", args->topics, "JSON: topic of cam0..cam3, imu0 and the ground truth")->required();
  cmd->add_option("--calib", args->calib, "Kalibr camchain-imucam.yaml of the mapped cameras")->required();
  cmd->add_option("--imu-calib", args->imu_calib, "Kalibr imu.yaml (default: imu.yaml beside --calib)");
  cmd->add_option("--out", args->out, "sequence folder to create (absent or empty)")->required();
  cmd->add_option("--max-imu-gap-s", args->options.max_imu_gap_s, "longest allowed IMU interval [s]")
      ->capture_default_str();
  cmd->add_option("--log-level", args->log_level, "debug|info|warn|error|off")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress output");
  cmd->callback([action, args] {
    *action = [args]() -> int {
      Logger log(parse_log_level(args->log_level));
      bag::BagImportRequest req;
      req.bag = args->bag;
      req.topics = bag::read_bag_topics(args->topics);
      req.camchain = args->calib;
      req.imu_yaml = args->imu_calib.empty()
                         ? (std::filesystem::path(args->calib).parent_path() / "imu.yaml").string()
                         : args->imu_calib;
      require(std::filesystem::is_regular_file(req.imu_yaml),
              "IMU calibration not found (pass --imu-calib)", {req.imu_yaml});
      req.out = args->out;
      req.options = args->options;
      require(req.options.max_imu_gap_s > 0, "must be positive", {"", 0, "--max-imu-gap-s"});
      req.quiet = args->quiet;
      const auto r = bag::import_bag(req, log);
      std::printf("imported %s -> %s in %.1f s\n%s", req.bag.c_str(), req.out.c_str(), r.wall_s,
                  bag::format_summary(r.streams).c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
