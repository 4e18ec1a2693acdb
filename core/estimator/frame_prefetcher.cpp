#include "core/estimator/frame_prefetcher.hpp"

#include "core/common/thread_priority.hpp"

namespace vti::estimator {

FramePrefetcher::FramePrefetcher(Loader load, size_t count, size_t depth, int nice)
    : load_(std::move(load)), count_(count), depth_(depth < 1 ? 1 : depth), nice_(nice) {
  worker_ = std::thread([this] { run(); });
}

FramePrefetcher::~FramePrefetcher() {
  {
    std::lock_guard<std::mutex> lk(m_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void FramePrefetcher::run() {
  if (nice_ > 0) set_this_thread_nice(nice_);
  for (size_t i = 0; i < count_; ++i) {
    {
      std::unique_lock<std::mutex> lk(m_);
      cv_.wait(lk, [&] { return stop_ || ready_.size() < depth_; });
      if (stop_) return;
    }
    try {
      FrameSet f = load_(i);
      std::lock_guard<std::mutex> lk(m_);
      ready_.push_back(std::move(f));
    } catch (...) {
      std::lock_guard<std::mutex> lk(m_);
      error_ = std::current_exception();
      cv_.notify_all();
      return;
    }
    cv_.notify_all();
  }
}

std::optional<FrameSet> FramePrefetcher::next() {
  std::unique_lock<std::mutex> lk(m_);
  if (taken_ >= count_) return std::nullopt;
  cv_.wait(lk, [&] { return !ready_.empty() || error_; });
  if (ready_.empty()) std::rethrow_exception(error_);
  FrameSet f = std::move(ready_.front());
  ready_.pop_front();
  ++taken_;
  lk.unlock();
  cv_.notify_all();
  return f;
}

size_t FramePrefetcher::buffered() const {
  std::lock_guard<std::mutex> lk(m_);
  return ready_.size();
}

}  // namespace vti::estimator
