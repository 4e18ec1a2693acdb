#include "core/matching/async_matcher.hpp"

#include <algorithm>
#include <exception>

namespace vti::matching {

const char* request_state_name(RequestState s) {
  switch (s) {
    case RequestState::kUnknown: return "unknown";
    case RequestState::kQueued: return "queued";
    case RequestState::kRunning: return "running";
    case RequestState::kDone: return "done";
    case RequestState::kDropped: return "dropped";
  }
  return "unknown";
}

MatchOutput run_match_pipeline(Matcher& matcher, const PairGeometry& geometry, const TriangulationOptions& tri,
                               const MatchRequest& request) {
  const double t0 = now_ms();
  MatchOutput out;
  out.keyframe_id = request.keyframe_id;
  out.t_ns = request.t_ns;
  const MatchSet set = matcher.match(request, geometry);
  out.candidates = set.candidates;
  out.candidate_fates = set.candidate_fates;
  out.tir_side_fates = set.tir_side_fates;
  out.grown = set.grown;
  triangulate_matches(set, geometry.rectifier, tri, &out.priors, &out.seeds);
  out.compute_ms = now_ms() - t0;
  return out;
}

AsyncMatcher::AsyncMatcher(std::unique_ptr<Matcher> matcher, std::shared_ptr<const PairGeometry> geometry,
                           TriangulationOptions triangulation, AsyncMatcherOptions options, LatencyRegistry* latency)
    : matcher_(std::move(matcher)),
      geometry_(std::move(geometry)),
      triangulation_(triangulation),
      options_(options),
      latency_(latency),
      queue_(static_cast<size_t>(std::max(1, options.queue_capacity))) {
  require(matcher_ != nullptr && geometry_ != nullptr, "AsyncMatcher needs a matcher and a pair geometry");
  worker_ = std::thread([this] { worker_loop(); });
}

AsyncMatcher::~AsyncMatcher() { shutdown(); }

bool AsyncMatcher::submit(MatchRequest request) {
  const double t = now_ms();
  std::lock_guard<std::mutex> lock(mutex_);
  if (stop_ || states_.count(request.keyframe_id)) return false;
  const int64_t id = request.keyframe_id;
  states_[id] = RequestState::kQueued;
  // Under mutex_, so that the evicted request's state changes together with the new one's.
  if (auto evicted = queue_.push_evicting({std::move(request), t})) {
    states_[evicted->request.keyframe_id] = RequestState::kDropped;
    ++dropped_;
  }
  ++submitted_;
  done_cv_.notify_all();  // a waiter on a now-dropped id wakes up
  return true;
}

void AsyncMatcher::worker_loop() {
  while (auto next = queue_.pop()) {
    Pending job = std::move(*next);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) {  // taken just as shutdown() drained the rest: dropped like them
        states_[job.request.keyframe_id] = RequestState::kDropped;
        ++dropped_;
        done_cv_.notify_all();
        return;
      }
      states_[job.request.keyframe_id] = RequestState::kRunning;
    }
    // Matching runs without the lock: submit() and poll() stay free for the caller.
    MatchOutput out;
    try {
      out = run_match_pipeline(*matcher_, *geometry_, triangulation_, job.request);
    } catch (const std::exception& e) {
      out = MatchOutput{};
      out.keyframe_id = job.request.keyframe_id;
      out.t_ns = job.request.t_ns;
      out.error = e.what();
    }
    out.latency_ms = now_ms() - job.submit_ms;
    if (latency_) {
      latency_->add("async_matching", out.latency_ms);
      latency_->add("matcher_compute", out.compute_ms);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      states_[out.keyframe_id] = RequestState::kDone;
      results_.push_back(std::move(out));
      ++completed_;
    }
    done_cv_.notify_all();
  }
}

std::optional<MatchOutput> AsyncMatcher::poll(int64_t keyframe_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = results_.begin(); it != results_.end(); ++it) {
    if (it->keyframe_id == keyframe_id) {
      MatchOutput out = std::move(*it);
      results_.erase(it);
      return out;
    }
  }
  return std::nullopt;
}

std::vector<MatchOutput> AsyncMatcher::poll_all() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<MatchOutput> out(std::make_move_iterator(results_.begin()), std::make_move_iterator(results_.end()));
  results_.clear();
  return out;
}

RequestState AsyncMatcher::state(int64_t keyframe_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = states_.find(keyframe_id);
  return it == states_.end() ? RequestState::kUnknown : it->second;
}

bool AsyncMatcher::wait(int64_t keyframe_id, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto current = [&] {
    auto it = states_.find(keyframe_id);
    return it == states_.end() ? RequestState::kUnknown : it->second;
  };
  done_cv_.wait_for(lock, timeout, [&] {
    const RequestState s = current();
    return stop_ || s == RequestState::kDone || s == RequestState::kDropped;
  });
  return current() == RequestState::kDone;
}

void AsyncMatcher::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_ && !worker_.joinable()) return;
    stop_ = true;
    for (const auto& p : queue_.drain()) {
      states_[p.request.keyframe_id] = RequestState::kDropped;
      ++dropped_;
    }
  }
  queue_.close();
  done_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

size_t AsyncMatcher::submitted() const { std::lock_guard<std::mutex> l(mutex_); return submitted_; }
size_t AsyncMatcher::dropped() const { std::lock_guard<std::mutex> l(mutex_); return dropped_; }
size_t AsyncMatcher::completed() const { std::lock_guard<std::mutex> l(mutex_); return completed_; }

}  // namespace vti::matching
