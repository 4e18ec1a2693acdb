// PLACEHOLDER: replaced by the module that owns 'run'. Until then the subcommand says so and fails.
#include "core/common/error.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_run_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("run", "(not built yet)");
  cmd->callback([action] { *action = []() -> int { throw Error("'vti run' is not implemented in this build"); }; });
}

}  // namespace vti::cli
