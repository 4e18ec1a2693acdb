#pragma once
// Where the matcher's priors go: each prior of a finished match becomes a metric inverse-depth
// prior of an RGB-hosted point of its keyframe (a new point at the matched pixel, or the point
// already there if its photometric depth agrees), or is dropped and counted: the keyframe left
// the window, the window is not metric yet, the pixel is unusable, the depths disagree.
#include <vector>

#include "core/estimator/camera_stream.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_data.hpp"
#include "core/estimator/window.hpp"
#include "core/matching/types.hpp"

namespace vti::estimator {

/// A prior's point on the host camera's level 0 (`host`: the RGB host camera), or false (counted
/// as rejected_outside) when the matched pixel is unusable.
bool prior_point(const CameraStream& host, const photometric::GradientImage& L0, const matching::MatchPoint& m,
                 const EstimatorOptions& o, MapPoint* p, PriorCounters* n);

/// Places one finished match's priors in `window` (`metric`: the window is metric and
/// gravity-aligned); every prior is counted in `n` by its fate.
void place_priors(SlidingWindow& window, const CameraStream& host, const matching::MatchOutput& r, bool metric,
                  const EstimatorOptions& o, PriorCounters* n);

/// The finished match's seeds that bound a depth, as intervals for the tracer (rho_hat +-
/// priors.seed_sigmas sigma, clipped to the searched range). Only matches the rectified geometry
/// accepts and whose depth is merely imprecise (disparity or depth out of the prior's range)
/// qualify; the keyframe must still be in a metric window. Counted in n->seeds.
std::vector<DepthSeed> seed_intervals(const SlidingWindow& window, const CameraStream& host,
                                      const matching::MatchOutput& r, bool metric, const EstimatorOptions& o,
                                      PriorCounters* n);

}  // namespace vti::estimator
