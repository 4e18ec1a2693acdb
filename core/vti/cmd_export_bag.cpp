// vti export-bag: a sequence as a ROS1 bag on the adapters' topics. Parsing only; the work is
// in core/bag.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/bag/export_bag.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_export_bag_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("export-bag", "Write a sequence as a ROS1 bag (docs/bags.md)");
  struct Args {
    std::string sequence, out, topics_out, compression = "none";
    std::vector<std::string> cameras;
    bool quiet = false, skip_missing = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--sequence", args->sequence, "sequence folder")->required();
  cmd->add_option("--out", args->out, "the .bag file to write")->required();
  cmd->add_option("--cameras", args->cameras, "cameras to export, renumbered /cam0.. in this order (default: all)")
      ->delimiter(',');
  cmd->add_option("--topics-out", args->topics_out, "also write the matching `vti import-bag --topics` file");
  cmd->add_option("--compression", args->compression, "none|lz4|bz2")->capture_default_str();
  cmd->add_flag("--skip-missing-images", args->skip_missing, "leave out data.csv rows whose image file is absent");
  cmd->add_flag("--quiet", args->quiet, "no progress output");
  cmd->callback([action, args] {
    *action = [args]() -> int {
      bag::BagExportRequest req;
      req.sequence = args->sequence;
      req.out = args->out;
      req.cameras = args->cameras;
      req.topics_out = args->topics_out;
      req.compression = bag::parse_bag_compression(args->compression);
      req.skip_missing_images = args->skip_missing;
      req.quiet = args->quiet;
      const auto r = bag::export_bag(req);
      std::printf("exported %s -> %s (%.1f MB) in %.1f s\n%s", req.sequence.c_str(), req.out.c_str(), r.bytes / 1e6,
                  r.wall_s, bag::format_summary(r.streams).c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
