// vti perturb: a damaged copy of a sequence, for fault-injection tests. Parsing only; the work
// is in sequences/perturb.hpp.
#include <cstdio>
#include <memory>
#include <string>

#include "core/vti/commands.hpp"
#include "sequences/perturb.hpp"

namespace vti::cli {

void add_perturb_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("perturb", "Write a copy of a sequence with one injected fault");
  struct Args {
    std::string sequence, out, fault;
  };
  auto args = std::make_shared<Args>();
  std::string kinds;
  for (const auto& k : sequences::fault_kind_names()) kinds += (kinds.empty() ? "" : ", ") + k;
  cmd->add_option("--sequence", args->sequence, "sequence folder to copy (left unchanged)")->required();
  cmd->add_option("--out", args->out, "folder for the damaged copy (must not exist)")->required();
  cmd->add_option("--fault", args->fault,
                  "KIND[:key=value,...]; kinds: " + kinds +
                      "; keys: count, seconds, ms, at (0..1, where in the stream), cam/stream (camN or imu); "
                      "docs/reliability.md")
      ->required();
  cmd->callback([action, args] {
    *action = [args]() -> int {
      const auto spec = sequences::parse_fault(args->fault);  // before any copying
      const auto r = sequences::perturb(args->sequence, args->out, spec);
      std::printf("%s: %s (%s%s)\n", sequences::to_string(spec.kind).c_str(), r.description.c_str(), r.file.c_str(),
                  r.line > 0 ? (":" + std::to_string(r.line)).c_str() : "");
      return 0;
    };
  });
}

}  // namespace vti::cli
