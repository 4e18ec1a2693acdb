#pragma once
// Progress output for long work: a redrawn bar on a terminal, periodic lines otherwise (CI logs).
#include <cstdio>
#include <string>

namespace vti {

class ProgressBar {
 public:
  /// `total` units of work; `label` prefixes each line. Writes to stderr; quiet=true prints nothing.
  ProgressBar(std::string label, size_t total, bool quiet = false);
  ~ProgressBar();
  /// Sets the number of finished units and redraws when useful (rate-limited).
  void update(size_t done, const std::string& note = "");
  void finish(const std::string& note = "");

 private:
  std::string label_;
  size_t total_;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  double start_ms_;
  double last_draw_ms_ = -1e18;
  int last_decile_ = -1;
};

}  // namespace vti
