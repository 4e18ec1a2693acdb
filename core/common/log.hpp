#pragma once
// Levelled logging. A Logger is an object, not a global setting: a run owns one that writes
// to its run folder, and the CLI owns one for the terminal. Thread-safe.
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <mutex>
#include <string>

namespace vti {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3, kOff = 4 };

/// Parses "debug|info|warn|error|off"; throws vti::Error otherwise.
LogLevel parse_log_level(const std::string& name);

class Logger {
 public:
  /// Writes to stderr at and above `console_level`.
  explicit Logger(LogLevel console_level = LogLevel::kInfo);
  /// Also writes every message at and above `file_level` to `path` (truncated).
  void open_file(const std::string& path, LogLevel file_level = LogLevel::kDebug);
  void set_console_level(LogLevel level) { console_level_ = level; }

  void log(LogLevel level, const std::string& message);

  template <typename... Args>
  void debug(fmt::format_string<Args...> f, Args&&... a) { log(LogLevel::kDebug, fmt::format(f, std::forward<Args>(a)...)); }
  template <typename... Args>
  void info(fmt::format_string<Args...> f, Args&&... a) { log(LogLevel::kInfo, fmt::format(f, std::forward<Args>(a)...)); }
  template <typename... Args>
  void warn(fmt::format_string<Args...> f, Args&&... a) { log(LogLevel::kWarn, fmt::format(f, std::forward<Args>(a)...)); }
  template <typename... Args>
  void error(fmt::format_string<Args...> f, Args&&... a) { log(LogLevel::kError, fmt::format(f, std::forward<Args>(a)...)); }

  /// A logger that drops everything (tests, library defaults).
  static Logger& silent();

 private:
  std::mutex mutex_;
  LogLevel console_level_;
  LogLevel file_level_ = LogLevel::kOff;
  std::unique_ptr<std::ofstream> file_;
};

}  // namespace vti
