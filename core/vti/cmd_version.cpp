#include <cstdio>

#include "core/vti/commands.hpp"
#include "core/vti/version.hpp"

namespace vti::cli {

void add_version_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("version", "Print the program version and build information");
  cmd->callback([action] {
    *action = [] {
      std::printf("vti %s (%s, built %s)\n", kVersion, kBuildType, __DATE__);
      return 0;
    };
  });
}

}  // namespace vti::cli
