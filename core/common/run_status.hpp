#pragma once
// The outcome of one run as status.json records it: one enum, one string mapping, shared by the
// estimator's writer, the evaluation, the harness, the tables and the baseline adapters.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vti {

enum class RunStatus {
  kOk,              ///< "ok": ran to the end with a trajectory
  kTrackingFailure, ///< "TF": initialised, then lost tracking
  kInitFailure,     ///< "IF": never initialised
  kCrashed,         ///< "crashed": the process failed (exception, signal, exit code)
  kTimeout,         ///< "timeout": killed at the time limit
  kNotAvailable,    ///< "n/a": not run (e.g. a baseline whose program is not installed)
};

/// The status.json word: "ok", "TF", "IF", "crashed", "timeout", "n/a".
const char* to_string(RunStatus status);
/// The inverse of to_string; nullopt for any other word.
std::optional<RunStatus> run_status_from_string(std::string_view word);
/// Like run_status_from_string, but an unknown word is a vti::Error naming `file` and `field`.
RunStatus parse_run_status_word(std::string_view word, const std::string& file, const std::string& field = "status");
/// Every status, in the order above.
const std::vector<RunStatus>& all_run_statuses();
/// "ok, TF, IF, crashed, timeout or n/a", for error messages.
std::string run_status_choices();

}  // namespace vti
