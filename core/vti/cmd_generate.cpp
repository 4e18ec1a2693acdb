// PLACEHOLDER: replaced by the module that owns 'generate'. Until then the subcommand says so and fails.
#include "core/common/error.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_generate_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("generate", "(not built yet)");
  cmd->callback([action] { *action = []() -> int { throw Error("'vti generate' is not implemented in this build"); }; });
}

}  // namespace vti::cli
