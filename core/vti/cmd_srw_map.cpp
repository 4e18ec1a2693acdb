// PLACEHOLDER: replaced by the module that owns 'srw-map'. Until then the subcommand says so and fails.
#include "core/common/error.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_srw_map_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("srw-map", "(not built yet)");
  cmd->callback([action] { *action = []() -> int { throw Error("'vti srw-map' is not implemented in this build"); }; });
}

}  // namespace vti::cli
