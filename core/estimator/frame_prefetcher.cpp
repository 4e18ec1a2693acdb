#include "core/estimator/frame_prefetcher.hpp"

#include "core/common/thread_priority.hpp"

namespace vti::estimator {

FramePrefetcher::FramePrefetcher(Loader load, size_t count, size_t depth, int nice)
    : load_(std::move(load)), count_(count), nice_(nice), queue_(depth < 1 ? 1 : depth) {
  worker_ = std::thread([this] { run(); });
}

FramePrefetcher::~FramePrefetcher() {
  queue_.close();
  worker_.join();
}

void FramePrefetcher::run() {
  if (nice_ > 0) set_this_thread_nice(nice_);
  for (size_t i = 0; i < count_; ++i) {
    // Decode only once the frame is wanted: `depth` bounds what is read ahead.
    if (!queue_.wait_for_room()) return;
    Loaded item;
    try {
      item.frame = load_(i);
    } catch (...) {
      item.error = std::current_exception();
    }
    const bool failed = item.error != nullptr;
    if (!queue_.push(std::move(item)) || failed) return;
  }
}

std::optional<FrameSet> FramePrefetcher::next() {
  if (taken_ >= count_) return std::nullopt;
  if (error_) std::rethrow_exception(error_);  // the loader stopped at that frame
  auto item = queue_.pop();
  if (!item) return std::nullopt;  // closed: the prefetcher is being destroyed
  if (item->error) {
    error_ = item->error;
    std::rethrow_exception(error_);
  }
  ++taken_;
  return std::move(item->frame);
}

}  // namespace vti::estimator
