// vti map --run RUN_DIR --out DIR [--voxel M] [--sequence SEQ] [--config JSON]: the run's
// temperature-aware 3D map (docs/map.md): map_tir.pcd/.ply, map_rgb.pcd/.ply (RGB-hosted points),
// map.png, map.json; with --sequence the ground truth drawn and the map scored.
#include <cstdio>

#include "core/config/config.hpp"
#include "core/vti/commands.hpp"
#include "eval/map/map.hpp"

namespace vti::cli {

void add_map_command(CLI::App& app, Action* action) {
  struct Args {
    map::MapRequest q;
    std::string config;
    double voxel = -1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("map", "Build the run's temperature-aware 3D map with PCL (docs/map.md)");
  cmd->add_option("--run", a->q.run_dir, "run folder written by vti run (with points.ply)")->required();
  cmd->add_option("--out", a->q.out_dir, "output folder")->required();
  cmd->add_option("--voxel", a->voxel, "voxel-grid leaf size [m] (default 0.05)");
  cmd->add_option("--sequence", a->q.sequence_dir, "the run's sequence: draws ground truth and scores the map");
  cmd->add_option("--config", a->config, "map options (JSON; keys of MapOptions)");
  cmd->callback([a, action] {
    *action = [a] {
      if (!a->config.empty()) a->q.options = config::load_file<map::MapOptions>(a->config);
      if (a->voxel >= 0) {
        require(a->voxel >= 0.001 && a->voxel <= 10.0, "voxel size must be in [0.001, 10] m", {"", 0, "--voxel"});
        a->q.options.voxel_m = a->voxel;
      }
      const auto j = map::build_map(a->q);
      std::printf("%s\n", j.dump(2).c_str());
      std::printf("wrote %s (map_tir.pcd/.ply, map.png, map.json; map_rgb.* when points have colour)\n", a->q.out_dir.c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
