// The asynchronous service: submit never waits for a (deliberately stuck) matcher, the bounded
// queue drops the oldest requests, results come back by keyframe id, shutdown is clean.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "core/common/error.hpp"
#include "core/matching/async_matcher.hpp"
#include "synthetic_rig.hpp"

namespace vti::matching {
namespace {

// A matcher that blocks inside match() until the test opens its gate: if submit() waited for
// the matcher, the test would deadlock instead of passing, so no timing is needed to prove it.
class GateMatcher : public Matcher {
 public:
  std::string name() const override { return "gate"; }
  MatchSet match(const MatchRequest& req, const PairGeometry&) override {
    {
      std::unique_lock<std::mutex> lock(m_);
      ++entered_;
      cv_.notify_all();
      cv_.wait(lock, [&] { return open_; });
    }
    calls_.fetch_add(1);
    if (req.keyframe_id == 666) throw Error("matcher failure");
    MatchSet s;
    s.keyframe_id = req.keyframe_id;
    s.candidates = 7;
    return s;
  }
  void open() {
    std::lock_guard<std::mutex> lock(m_);
    open_ = true;
    cv_.notify_all();
  }
  void wait_entered(int n) {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [&] { return entered_ >= n; });
  }
  std::atomic<int> calls_{0};

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = false;
  int entered_ = 0;
};

std::shared_ptr<const PairGeometry> geometry() {
  return std::make_shared<PairGeometry>(test::make_pinhole("cam0", 64, 48, 50, 0.0),
                                        test::make_pinhole("cam3", 64, 48, 50, 0.3));
}

MatchRequest request(int64_t id) {
  MatchRequest r;
  r.keyframe_id = id;
  r.t_ns = id * 40'000'000;
  return r;
}

TEST(AsyncMatcher, SubmitNeverWaitsForTheMatcherAndDropsStaleFirst) {
  auto gate = std::make_unique<GateMatcher>();
  GateMatcher* g = gate.get();
  LatencyRegistry latency;
  AsyncMatcherOptions opt;
  opt.queue_capacity = 2;
  AsyncMatcher async(std::move(gate), geometry(), TriangulationOptions{}, opt, &latency);

  ASSERT_TRUE(async.submit(request(1)));
  g->wait_entered(1);  // keyframe 1 is now stuck inside the matcher
  EXPECT_EQ(async.state(1), RequestState::kRunning);
  // These all return although the matcher cannot make progress.
  for (int64_t id = 2; id <= 6; ++id) ASSERT_TRUE(async.submit(request(id)));
  EXPECT_FALSE(async.submit(request(4)));  // duplicate id
  EXPECT_EQ(async.state(2), RequestState::kDropped);
  EXPECT_EQ(async.state(3), RequestState::kDropped);
  EXPECT_EQ(async.state(4), RequestState::kDropped);
  EXPECT_EQ(async.state(5), RequestState::kQueued);
  EXPECT_EQ(async.state(6), RequestState::kQueued);
  EXPECT_EQ(async.dropped(), 3u);
  EXPECT_FALSE(async.poll(1).has_value());  // still running: poll does not block either

  g->open();
  ASSERT_TRUE(async.wait(6, std::chrono::seconds(10)));
  EXPECT_FALSE(async.wait(3, std::chrono::seconds(1)));  // dropped: never done
  for (int64_t id : {1, 5, 6}) {
    auto out = async.poll(id);
    ASSERT_TRUE(out.has_value()) << id;
    EXPECT_EQ(out->keyframe_id, id);
    EXPECT_EQ(out->candidates, 7);
    EXPECT_TRUE(out->error.empty());
    EXPECT_GE(out->latency_ms, out->compute_ms);
    EXPECT_FALSE(async.poll(id).has_value());  // collected once
  }
  EXPECT_EQ(g->calls_.load(), 3);
  EXPECT_EQ(latency.samples("async_matching").size(), 3u);
  EXPECT_EQ(latency.samples("matcher_compute").size(), 3u);
  EXPECT_EQ(async.completed(), 3u);
}

TEST(AsyncMatcher, MatcherExceptionsBecomeErrorResults) {
  auto gate = std::make_unique<GateMatcher>();
  gate->open();
  AsyncMatcher async(std::move(gate), geometry(), TriangulationOptions{});
  ASSERT_TRUE(async.submit(request(666)));
  ASSERT_TRUE(async.wait(666, std::chrono::seconds(10)));
  auto out = async.poll(666);
  ASSERT_TRUE(out.has_value());
  EXPECT_NE(out->error.find("matcher failure"), std::string::npos);
  // The worker survives and serves the next request.
  ASSERT_TRUE(async.submit(request(7)));
  ASSERT_TRUE(async.wait(7, std::chrono::seconds(10)));
  EXPECT_TRUE(async.poll(7)->error.empty());
}

TEST(AsyncMatcher, ShutdownDropsQueuedWorkAndJoins) {
  auto gate = std::make_unique<GateMatcher>();
  GateMatcher* g = gate.get();
  auto async = std::make_unique<AsyncMatcher>(std::move(gate), geometry(), TriangulationOptions{});
  ASSERT_TRUE(async->submit(request(1)));
  g->wait_entered(1);
  ASSERT_TRUE(async->submit(request(2)));
  ASSERT_TRUE(async->submit(request(3)));
  // Shut down from another thread while the job runs; it returns once the running job ends.
  std::thread closer([&] { async->shutdown(); });
  // shutdown() marks the queue dropped before it joins; only then let the running job finish.
  while (async->state(3) != RequestState::kDropped) std::this_thread::yield();
  g->open();
  closer.join();
  EXPECT_EQ(g->calls_.load(), 1);  // queued requests were dropped, not run
  EXPECT_EQ(async->state(2), RequestState::kDropped);
  EXPECT_EQ(async->state(1), RequestState::kDone);
  EXPECT_FALSE(async->submit(request(4)));
  async.reset();  // a second shutdown (the destructor) is a no-op
}

TEST(MatcherRegistry, CreatesByNameAndRejectsUnknownNames) {
  MatcherRegistry reg = builtin_matchers();
  const auto names = reg.names();
  EXPECT_NE(std::find(names.begin(), names.end(), "cpu-ngf2"), names.end());
  EXPECT_EQ(reg.create("cpu-ngf2")->name(), "cpu-ngf2");
  EXPECT_THROW(reg.create("minima"), Error);
  EXPECT_THROW(reg.create("cpu-goh"), Error);                             // a dropped descriptor
  EXPECT_THROW(reg.create("cpu-ngf2", {{"grid_cell_px", 1}}), Error);     // out of range
  EXPECT_THROW(reg.create("cpu-ngf2", {{"no_such_key", 1}}), Error);      // unknown key
  EXPECT_THROW(reg.create("cpu-ngf2", {{"second_view", "agree"}}), Error);  // a dropped option
  reg.add("gate", [](const nlohmann::json&) { return std::make_unique<GateMatcher>(); });
  EXPECT_EQ(reg.create("gate")->name(), "gate");
  EXPECT_THROW(reg.add("gate", nullptr), Error);
}

}  // namespace
}  // namespace vti::matching
