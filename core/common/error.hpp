#pragma once
// One error type for bad input and broken invariants. It carries where the problem is
// (file, line, field) so the message a user sees names exactly what to fix.
#include <functional>
#include <stdexcept>
#include <string>

namespace vti {

struct ErrorContext {
  ErrorContext(std::string file_ = {}, int line_ = 0, std::string field_ = {})
      : file(std::move(file_)), line(line_), field(std::move(field_)) {}
  std::string file;   ///< path of the offending file, empty if not file-related
  int line = 0;       ///< 1-based line number, 0 if unknown
  std::string field;  ///< key path or column name, e.g. "tracker.huber" or "timestamp"
};

class Error : public std::runtime_error {
 public:
  Error(const std::string& message, ErrorContext context = {});

  const ErrorContext& context() const { return context_; }
  /// The bare message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  std::string message_;
  ErrorContext context_;
};

/// Builds "file:line: field: message" from the parts that are known.
std::string format_error(const std::string& message, const ErrorContext& context);

/// Throws vti::Error when cond is false. For input validation, not for internal asserts.
inline void require(bool cond, const std::string& message, ErrorContext context = {}) {
  if (!cond) throw Error(message, std::move(context));
}

/// A program's body with its errors reported as one line on stderr instead of an abort:
/// "<program>: error: <message>" and exit status 1 for a vti::Error (bad input), "internal
/// error" and 3 for any other exception. Returns the body's status otherwise.
int report_errors(const char* program, const std::function<int()>& body);

}  // namespace vti
