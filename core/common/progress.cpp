#include "core/common/progress.hpp"

#include <unistd.h>

#include <algorithm>

#include "core/common/latency_stats.hpp"

namespace vti {

ProgressBar::ProgressBar(std::string label, size_t total, bool quiet)
    : label_(std::move(label)), total_(std::max<size_t>(total, 1)), quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0), start_ms_(now_ms()) {}

ProgressBar::~ProgressBar() {
  if (!finished_ && tty_ && !quiet_) std::fputc('\n', stderr);
}

void ProgressBar::update(size_t done, const std::string& note) {
  if (quiet_) return;
  const double t = now_ms();
  const double frac = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const double elapsed_s = (t - start_ms_) / 1000.0;
  const double eta_s = frac > 0 ? elapsed_s * (1.0 - frac) / frac : 0.0;
  if (tty_) {
    if (t - last_draw_ms_ < 100 && done < total_) return;
    last_draw_ms_ = t;
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %zu/%zu %5.1f%% %.0fs elapsed, ~%.0fs left %s\x1b[K", label_.c_str(),
                 bar.c_str(), done, total_, frac * 100.0, elapsed_s, eta_s, note.c_str());
  } else {
    // Non-terminal output (CI): one line per 10%, so logs stay short.
    const int decile = static_cast<int>(frac * 10.0);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s %zu/%zu (%.0f%%) %.0fs elapsed, ~%.0fs left %s\n", label_.c_str(), done, total_,
                 frac * 100.0, elapsed_s, eta_s, note.c_str());
  }
  std::fflush(stderr);
}

void ProgressBar::finish(const std::string& note) {
  if (finished_) return;
  update(total_, note);
  finished_ = true;
  if (!quiet_ && tty_) std::fputc('\n', stderr);
}

}  // namespace vti
