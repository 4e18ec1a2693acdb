#include "core/estimator/prior_service.hpp"

#include <optional>


namespace vti::estimator {

PriorService::PriorService(const Rig& rig, const PriorOptions& options,
                           std::shared_ptr<const matching::PairGeometry> geometry, Mode mode, LatencyRegistry* latency)
    : rig_(rig),
      o_(options),
      geometry_(std::move(geometry)),
      mode_(mode),
      lat_(latency),
      tir_scale_(options.matching.fieldscale) {
  const matching::MatcherRegistry registry = matching::builtin_matchers();
  sync_matcher_ = matching::make_matcher(registry, o_.matching);
  if (mode_ == Mode::kRealtime)
    async_ = std::make_unique<matching::AsyncMatcher>(matching::make_matcher(registry, o_.matching), geometry_,
                                                      o_.matching.triangulation, o_.matching.async, lat_);
}

PriorService::~PriorService() { shutdown(); }

void PriorService::shutdown() {
  if (async_) async_->shutdown();
}

int PriorService::queue_dropped() const { return async_ ? static_cast<int>(async_->dropped()) : 0; }

bool PriorService::make_request(int kf_id, const PreparedFrame& frame, matching::MatchRequest* req) {
  // A NUC (no TIR frame) or a frozen TIR frame: no pair, no prior that involves it.
  if (!frame.valid(0) || !frame.valid(1) || frame.cams[0].source.empty() || frame.cams[1].source.empty()) return false;
  req->keyframe_id = kf_id;
  req->t_ns = frame.t_ns;
  req->rgb_grey = rig_.cams[0].matching_image(frame.cams[0].source, rgb_scale_);
  req->tir_8u = rig_.cams[1].matching_image(frame.cams[1].source, tir_scale_);
  return true;
}

matching::MatchOutput PriorService::match_now(int kf_id, const PreparedFrame& frame) {
  matching::MatchRequest req;
  if (!make_request(kf_id, frame, &req)) {
    matching::MatchOutput none;
    none.keyframe_id = kf_id;
    return none;
  }
  std::optional<ScopedTimer> timer;
  if (lat_) timer.emplace(*lat_, "async_matching");
  return matching::run_match_pipeline(*sync_matcher_, *geometry_, o_.matching.triangulation, req);
}

bool PriorService::submit(int kf_id, const PreparedFrame& frame) {
  matching::MatchRequest req;
  if (!make_request(kf_id, frame, &req)) return false;
  submit_ms_[kf_id] = now_ms();
  // Results older than the window are of no use: keep the bookkeeping bounded.
  while (submit_ms_.size() > 64) submit_ms_.erase(submit_ms_.begin());
  if (async_) return async_->submit(std::move(req));
  std::optional<ScopedTimer> timer;
  if (lat_) timer.emplace(*lat_, "async_matching");
  ready_.push_back(matching::run_match_pipeline(*sync_matcher_, *geometry_, o_.matching.triangulation, req));
  return true;
}

double PriorService::since_submit_ms(int64_t kf_id) const {
  const auto it = submit_ms_.find(kf_id);
  return it == submit_ms_.end() ? -1.0 : now_ms() - it->second;
}

std::vector<matching::MatchOutput> PriorService::collect() {
  if (async_) return async_->poll_all();
  // Blocking: the backend collects before it submits the new keyframe, so this is what was
  // matched at the previous keyframes.
  std::vector<matching::MatchOutput> out = std::move(ready_);
  ready_.clear();
  return out;
}

}  // namespace vti::estimator
