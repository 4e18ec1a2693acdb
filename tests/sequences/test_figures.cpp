// Challenge figures land in their intended ranges, and synthetic thermal frames resemble the
// real raw frames in ../shared/data/thermal_raw.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/common/log.hpp"
#include "core/io/image_io.hpp"
#include "sequences/figures.hpp"
#include "sequences/generate.hpp"
#include "sequences/render.hpp"
#include "sequences/rig.hpp"
#include "sequences/route.hpp"
#include "sequences/scene.hpp"
#include "sequences/tir_sensor.hpp"
#include "sequences/trajectory.hpp"
#include "tests/support/test_support.hpp"

namespace vti::sequences {
namespace {

Profile small_profile() {
  Profile p;
  p.name = "test-figures";
  p.image_scale = 0.25;  // 160x128
  p.target_length_m = 2.4;
  p.turn_scale = 0.3;
  p.static_s = 0.2;
  p.ramp_s = 0.5;
  p.depth_every = 1000;
  p.nuc_startup_s = {0.4};
  p.nuc_period_s = 1e9;
  p.nuc_in_fast_turn = false;
  p.contact_sheet_times = 1;
  return p;
}

nlohmann::json figures_of(const std::string& name) {
  return generate(sequence_spec(name), small_profile(), test::temp_dir("fig_" + name), 3, Logger::silent(), true).figures;
}

TEST(Figures, ChallengeFactorsShowInTheImages) {
  const auto day = figures_of("DAY-OUT");
  const auto glare = figures_of("GLARE-OUT");
  const auto night = figures_of("NIGHT-OUT");
  const auto tir = figures_of("TIR-NOISE-IN");
  std::printf("DAY-OUT %s\nGLARE-OUT %s\nNIGHT-OUT %s\nTIR-NOISE-IN %s\n", day.dump().c_str(), glare.dump().c_str(),
              night.dump().c_str(), tir.dump().c_str());
  // Only the sequences with a factor report its figure.
  EXPECT_FALSE(day.contains("glare_saturated_fraction"));
  EXPECT_FALSE(day.contains("dark_mean_intensity"));
  ASSERT_TRUE(glare.contains("glare_saturated_fraction"));
  EXPECT_GT(glare["glare_saturated_fraction"].get<double>(), 0.04);
  ASSERT_TRUE(tir.contains("glare_saturated_fraction"));
  EXPECT_GT(tir["glare_saturated_fraction"].get<double>(), 0.02);
  ASSERT_TRUE(night.contains("dark_mean_intensity"));
  // Night: the auto-exposure runs into its ceiling (30 ms, gain near 48 dB) and reaches its target
  // brightness with an image at the sensor's noise floor: SNR far below the day's, not a dark image.
  const auto& nc = night["calibration"]["dark"];
  const auto& dc = day["calibration"]["nominal"];
  EXPECT_GT(nc["exposure_ms_median"].get<double>(), 25.0);
  EXPECT_GT(nc["gain_db_median"].get<double>(), 20.0);
  EXPECT_LT(nc["snr_median"].get<double>(), 0.2 * dc["snr_median"].get<double>());
  // FPN: column stripes well above the normal camera's.
  EXPECT_GT(tir["tir_column_stripe_amplitude"].get<double>(), 2.0 * day["tir_column_stripe_amplitude"].get<double>());
  EXPECT_GT(night["tir_column_stripe_amplitude"].get<double>(), 2.0 * day["tir_column_stripe_amplitude"].get<double>());
  // Low texture: well under the street's gradient density even at this test's 160x128, where
  // every edge covers a large share of the pixels (0.65x the street before the plain stretches
  // lost their clutter; about 0.45x now).
  ASSERT_TRUE(tir.contains("low_texture_gradient_density"));
  EXPECT_LT(tir["low_texture_gradient_density"].get<double>(), 0.6 * day["gradient_density"].get<double>());
  // ... and not featureless: edges of the room and the lamps remain to track.
  EXPECT_GT(tir["low_texture_gradient_density"].get<double>(), 0.05 * day["gradient_density"].get<double>());
  // Glare: the sun's scatter takes a large share of the light of the frames facing it.
  EXPECT_GT(glare["calibration"]["glare"]["contrast_loss_median"].get<double>(),
            3.0 * dc["contrast_loss_median"].get<double>());
}

TEST(Figures, SyntheticThermalResemblesRealRawFrames) {
  VTI_REQUIRE_SHARED_DATA(real_path, "thermal_raw/fieldscale/thermal_14bit.png");
  const cv::Mat real = io::read_image(real_path, {640, 512, CV_16U, 1});
  const ThermalStats r = thermal_stats(real);

  // Several instants of the quick DAY-OUT street (not one chosen view), averaged.
  const std::string name = "DAY-OUT";
  const Profile profile = profile_by_name("quick", name);
  const SequenceSpec spec = scaled_spec(sequence_spec(name), profile);
  const Route route = Route::build(spec);
  const PlatformTrajectory traj(spec, profile, route, 1);
  const Scene scene = build_scene(spec, route, 1);
  const Calibration calib = make_rig(1.0);
  CameraRenderer renderer(calib.cameras[2]);
  TirSensor sensor(calib.cameras[2].model, TirSensorOptions(), 1.0, 9);
  ThermalStats s;
  const std::vector<double> times = {4.0, 9.0, 14.0, 19.0};
  for (double t : times) {
    const SE3 T = traj.state(t).T_w_b * calib.cameras[2].T_b_c;
    RenderOutput out;
    renderer.render(scene, make_lighting(scene, T.translation(), 1), T, false, &out);
    const ThermalStats f = thermal_stats(sensor.capture(out.radiance, 5.0, static_cast<uint64_t>(t)));
    s.min += f.min / times.size(), s.max = std::max(s.max, f.max), s.p1 += f.p1 / times.size();
    s.p50 += f.p50 / times.size(), s.p99 += f.p99 / times.size();
    s.grad_p50 += f.grad_p50 / times.size(), s.grad_p90 += f.grad_p90 / times.size();
    s.grad_p99 += f.grad_p99 / times.size(), s.stripe_amplitude += f.stripe_amplitude / times.size();
  }
  std::printf("real      %s\nsynthetic %s\n", r.to_json().dump().c_str(), s.to_json().dump().c_str());
  EXPECT_LT(s.max, 16384);
  // Same radiometric range (the Planck constants of the real camera) ...
  EXPECT_GT(s.p1, 0.2 * r.p1);
  EXPECT_LT(s.p99, 2.0 * r.p99);
  EXPECT_GT(s.p50, 0.5 * r.p50);
  EXPECT_LT(s.p50, 2.0 * r.p50);
  // ... strong edges of the same size and stripes of the same order of magnitude. The median
  // gradient is only roughly matched (README): the real frame is a hotter scene with a quarter
  // of noisy cold sky; before the fine-scale thermal structure it was 0.24x the real one.
  EXPECT_GT(s.grad_p50, 0.3 * r.grad_p50);
  EXPECT_GT(s.grad_p90, 0.2 * r.grad_p90);
  EXPECT_GT(s.grad_p99, 0.25 * r.grad_p99);
  EXPECT_LT(s.grad_p99, 4.0 * r.grad_p99);
  EXPECT_GT(s.stripe_amplitude, 0.2 * r.stripe_amplitude);
  EXPECT_LT(s.stripe_amplitude, 5.0 * r.stripe_amplitude);
}

}  // namespace
}  // namespace vti::sequences
