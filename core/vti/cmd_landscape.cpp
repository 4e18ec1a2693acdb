// PLACEHOLDER: replaced by the module that owns 'landscape'. Until then the subcommand says so and fails.
#include "core/common/error.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_landscape_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("landscape", "(not built yet)");
  cmd->callback([action] { *action = []() -> int { throw Error("'vti landscape' is not implemented in this build"); }; });
}

}  // namespace vti::cli
