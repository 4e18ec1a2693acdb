#pragma once
// Per-frame light that reaches the RGB optics besides the rendered radiance: how much of the sun's
// disc a camera sees, and the mains flicker of artificial light averaged over an exposure.
#include "core/geometry/lie.hpp"
#include "sequences/scene.hpp"

namespace vti::sequences {

/// Share of the sun's disc seen unobstructed from o_w (its centre and four points on its rim);
/// 0 at night or with the sun below the horizon.
double sun_visibility(const Scene& scene, const Vec3& o_w);

/// Percent flicker of magnetic-ballast discharge lamps (fluorescent, high-pressure sodium).
constexpr double kFlickerDepth = 0.35;

/// Light modulated as 1 + depth cos(4 pi mains_hz t + phase), averaged over an exposure centred
/// on t: the modulation survives short exposures and averages out over whole periods.
double flicker_scale(double t, double exposure_s, double mains_hz, double phase, double depth = kFlickerDepth);

}  // namespace vti::sequences
