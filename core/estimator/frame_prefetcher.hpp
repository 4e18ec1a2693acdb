#pragma once
// Decodes the input frames ahead of the estimator on a thread of its own, the way a camera
// driver hands over images: PNG decoding (~15 ms per stereo pair at 640x512) then no longer sits
// on the tracking thread. A BoundedQueue of `depth` frames sits between the two, frames come out
// in index order, and an exception thrown while loading frame i is rethrown by the next() that
// would have returned it, so a bad file stops the run at the same frame as a synchronous read would.
#include <cstddef>
#include <exception>
#include <functional>
#include <optional>
#include <thread>

#include "core/common/bounded_queue.hpp"
#include "core/estimator/frame.hpp"

namespace vti::estimator {

class FramePrefetcher {
 public:
  using Loader = std::function<FrameSet(size_t index)>;
  /// Loads frames 0..count-1 with `load`, at most `depth` (>= 1) ahead of the consumer. `nice` > 0
  /// lowers the loading thread's priority (Linux), so it runs in the consumer's idle time.
  FramePrefetcher(Loader load, size_t count, size_t depth, int nice = 0);
  ~FramePrefetcher();  ///< stops the loader and joins it, also when frames remain unread
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  /// The next frame in order (waits for it if it is still loading); nullopt after the last.
  std::optional<FrameSet> next();
  /// Frames loaded and not yet taken (for tests and diagnostics).
  size_t buffered() const { return queue_.size(); }

 private:
  struct Loaded {
    FrameSet frame;
    std::exception_ptr error;  ///< set instead of the frame when loading it threw
  };
  void run();

  Loader load_;
  size_t count_;
  int nice_;
  size_t taken_ = 0;          ///< consumer side only
  std::exception_ptr error_;  ///< consumer side: the load error already rethrown once
  BoundedQueue<Loaded> queue_;
  std::thread worker_;
};

}  // namespace vti::estimator
