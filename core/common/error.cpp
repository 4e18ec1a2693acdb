#include "core/common/error.hpp"

namespace vti {

std::string format_error(const std::string& message, const ErrorContext& c) {
  std::string out;
  if (!c.file.empty()) {
    out += c.file;
    if (c.line > 0) out += ":" + std::to_string(c.line);
    out += ": ";
  }
  if (!c.field.empty()) out += "field '" + c.field + "': ";
  out += message;
  return out;
}

Error::Error(const std::string& message, ErrorContext context)
    : std::runtime_error(format_error(message, context)), message_(message), context_(std::move(context)) {}

}  // namespace vti
