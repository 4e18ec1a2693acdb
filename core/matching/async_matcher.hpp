#pragma once
// Asynchronous matching service: the tracking thread submits each new keyframe pair and polls
// for results later; it never waits for the matcher. One worker thread owns the matcher.
//
// - submit() takes the queue lock only to push, never while matching runs;
// - the queue is a BoundedQueue: when full, the oldest queued request is evicted (stale keyframes
//   are worth least, since the window may already have marginalised them);
// - results are collected by keyframe id with poll();
// - latency (submit -> ready) goes to LatencyRegistry under "async_matching", the matcher's own
//   time under "matcher_compute";
// - shutdown() (and the destructor) drops what is queued, lets the running job finish, joins.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "core/common/bounded_queue.hpp"
#include "core/common/latency_stats.hpp"
#include "core/matching/matcher.hpp"
#include "core/matching/triangulation.hpp"

namespace vti::matching {

struct AsyncMatcherOptions {
  int queue_capacity = 2;  // pending requests kept besides the one running

  template <class V>
  void visit(V& v) {
    v.field("queue_capacity", queue_capacity, "pending requests kept; the oldest is dropped when full", 1, 1000);
  }
};

enum class RequestState { kUnknown, kQueued, kRunning, kDone, kDropped };
const char* request_state_name(RequestState s);

/// Runs the matcher and the triangulation for one request, synchronously (the worker's job;
/// also used directly by offline tools such as `vti match-eval`).
MatchOutput run_match_pipeline(Matcher& matcher, const PairGeometry& geometry, const TriangulationOptions& tri,
                               const MatchRequest& request);

class AsyncMatcher {
 public:
  AsyncMatcher(std::unique_ptr<Matcher> matcher, std::shared_ptr<const PairGeometry> geometry,
               TriangulationOptions triangulation, AsyncMatcherOptions options = {},
               LatencyRegistry* latency = nullptr);
  ~AsyncMatcher();
  AsyncMatcher(const AsyncMatcher&) = delete;
  AsyncMatcher& operator=(const AsyncMatcher&) = delete;

  /// Non-blocking. Returns false (and does nothing) after shutdown or for a duplicate id.
  bool submit(MatchRequest request);
  /// The finished result for this keyframe, once; nullopt while pending, dropped or unknown.
  std::optional<MatchOutput> poll(int64_t keyframe_id);
  /// Every finished result not yet collected, in completion order.
  std::vector<MatchOutput> poll_all();
  RequestState state(int64_t keyframe_id) const;

  /// Blocking by choice, for offline tools and tests: waits until the request is done or dropped.
  bool wait(int64_t keyframe_id, std::chrono::milliseconds timeout);

  void shutdown();

  size_t submitted() const;
  size_t dropped() const;
  size_t completed() const;

 private:
  struct Pending {
    MatchRequest request;
    double submit_ms;
  };
  void worker_loop();

  std::unique_ptr<Matcher> matcher_;
  std::shared_ptr<const PairGeometry> geometry_;
  TriangulationOptions triangulation_;
  AsyncMatcherOptions options_;
  LatencyRegistry* latency_;

  mutable std::mutex mutex_;
  std::condition_variable done_cv_;
  BoundedQueue<Pending> queue_;
  std::map<int64_t, RequestState> states_;
  std::deque<MatchOutput> results_;
  size_t submitted_ = 0, dropped_ = 0, completed_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace vti::matching
