// PLACEHOLDER: replaced by the module that owns 'baseline'. Until then the subcommand says so and fails.
#include "core/common/error.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_baseline_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("baseline", "(not built yet)");
  cmd->callback([action] { *action = []() -> int { throw Error("'vti baseline' is not implemented in this build"); }; });
}

}  // namespace vti::cli
