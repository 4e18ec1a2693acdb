// PLACEHOLDER: replaced by the module that owns 'match-eval'. Until then the subcommand says so and fails.
#include "core/common/error.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_match_eval_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("match-eval", "(not built yet)");
  cmd->callback([action] { *action = []() -> int { throw Error("'vti match-eval' is not implemented in this build"); }; });
}

}  // namespace vti::cli
