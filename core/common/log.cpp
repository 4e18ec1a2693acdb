#include "core/common/log.hpp"

#include <chrono>
#include <cstdio>

#include "core/common/error.hpp"

namespace vti {

LogLevel parse_log_level(const std::string& name) {
  if (name == "debug") return LogLevel::kDebug;
  if (name == "info") return LogLevel::kInfo;
  if (name == "warn") return LogLevel::kWarn;
  if (name == "error") return LogLevel::kError;
  if (name == "off") return LogLevel::kOff;
  throw Error("unknown log level '" + name + "' (expected debug, info, warn, error or off)");
}

Logger::Logger(LogLevel console_level) : console_level_(console_level) {}

void Logger::open_file(const std::string& path, LogLevel file_level) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto f = std::make_unique<std::ofstream>(path, std::ios::trunc);
  require(f->good(), "cannot open log file for writing", {path});
  file_ = std::move(f);
  file_level_ = file_level;
}

static const char* level_tag(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
    default: return "";
  }
}

void Logger::log(LogLevel level, const std::string& message) {
  if (level < console_level_ && level < file_level_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (level >= console_level_) std::fprintf(stderr, "[%s] %s\n", level_tag(level), message.c_str());
  if (file_ && level >= file_level_) {
    const auto now = std::chrono::duration_cast<std::chrono::milliseconds>(
                         std::chrono::steady_clock::now().time_since_epoch()).count();
    *file_ << now << " [" << level_tag(level) << "] " << message << '\n';
    file_->flush();
  }
}

Logger& Logger::silent() {
  static Logger logger(LogLevel::kOff);  // never reconfigured: stateless in effect
  return logger;
}

}  // namespace vti
