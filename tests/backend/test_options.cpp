// Every options struct of the IMU/backend modules round-trips through the config system.
#include <gtest/gtest.h>

#include "core/backend/marginalization.hpp"
#include "core/backend/state_prior_factor.hpp"
#include "core/config/config.hpp"
#include "core/imu/gravity_alignment.hpp"
#include "core/imu/imu_initializer.hpp"
#include "core/imu/preintegration.hpp"

namespace vti {
namespace {

template <class T>
void round_trip_keys(const T& defaults) {
  const auto j = config::to_json(defaults);
  EXPECT_FALSE(j.empty());
  T loaded{};
  config::apply_json(loaded, j, "<test>");
  EXPECT_EQ(config::to_json(loaded), j);
}

TEST(BackendOptions, RoundTripThroughConfig) {
  round_trip_keys(imu::PreintegrationOptions{});
  round_trip_keys(imu::GravityAlignmentOptions{});
  round_trip_keys(imu::ImuInitializerOptions{});
  round_trip_keys(backend::MarginalizationOptions{});
  round_trip_keys(backend::StatePriorSigmas{});
}

TEST(BackendOptions, OutOfRangeIsAnError) {
  imu::ImuInitializerOptions o;
  EXPECT_THROW(config::apply_json(o, config::json{{"min_keyframes", 1}}, "cfg.json"), Error);
  backend::StatePriorSigmas s;
  EXPECT_THROW(config::apply_json(s, config::json{{"yaw", -1.0}}, "cfg.json"), Error);
}

}  // namespace
}  // namespace vti
