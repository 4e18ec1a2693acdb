// The sensor and optics effects, each on a small render: motion blur follows the angular rate,
// the thermal lag trails the motion, the sun drives the auto-exposure down and its scatter lowers
// contrast, ghosts sit opposite the source, smear fills its column, flicker averages out over whole
// periods, lamp spectra keep luminance, and low light reaches the read-noise floor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "sequences/frame_light.hpp"
#include "sequences/materials.hpp"
#include "sequences/motion_blur.hpp"
#include "sequences/rgb_sensor.hpp"
#include "sequences/rig.hpp"
#include "sequences/route.hpp"
#include "sequences/scene.hpp"

namespace vti::sequences {
namespace {

// Vertical stripes of period 16 px (linear radiance 0.05 / 0.25) at a constant depth.
cv::Mat stripes(const CameraModel& m) {
  cv::Mat r(m.height, m.width, CV_32FC3);
  for (int v = 0; v < m.height; ++v)
    for (int u = 0; u < m.width; ++u) r.at<cv::Vec3f>(v, u) = cv::Vec3f::all((u / 8) % 2 ? 0.25f : 0.05f);
  return r;
}

// Camera at knot time t -> camera at the stamp for a yaw rate (rotation about the camera's y axis).
std::vector<SE3> yaw_knots(const TimeKernel& k, double rate) {
  std::vector<SE3> out;
  for (double t : MotionBlur::knot_times(k)) out.push_back(SE3(so3::exp_quat(Vec3(0, rate * t, 0)), Vec3::Zero()));
  return out;
}

// Mean squared horizontal difference of the green channel (stripe gradient energy; unlike the
// mean absolute difference it falls as soon as an edge is spread over more than one pixel).
double horizontal_contrast(const cv::Mat& img) {
  double s = 0;
  int n = 0;
  for (int v = 0; v < img.rows; v += 2)
    for (int u = 1; u < img.cols; ++u) {
      const double d = img.type() == CV_32FC3 ? img.at<cv::Vec3f>(v, u)[1] - img.at<cv::Vec3f>(v, u - 1)[1]
                                              : img.at<cv::Vec3b>(v, u)[1] - img.at<cv::Vec3b>(v, u - 1)[1];
      s += d * d;
      ++n;
    }
  return s / n;
}

double mean_grey(const cv::Mat& bgr, cv::Rect roi) {
  const cv::Scalar m = cv::mean(bgr(roi));
  return (m[0] + m[1] + m[2]) / 3.0;
}

TEST(Effects, MotionBlurGrowsWithTheAngularRate) {
  const Calibration calib = make_rig(0.5);
  const CameraCalibration& cam = calib.cameras[0];
  const MotionBlur blur(cam);
  const cv::Mat radiance = stripes(cam.model);
  const cv::Mat depth(cam.model.height, cam.model.width, CV_32F, cv::Scalar(6.0f));
  const TimeKernel box = TimeKernel::box(0.020);
  double last_contrast = 1e9, last_path = -1;
  for (double rate_dps : {0.0, 10.0, 40.0, 120.0}) {
    const double rate = rate_dps * M_PI / 180.0;
    cv::Mat out;
    BlurStats st;
    blur.apply(radiance, depth, yaw_knots(box, rate), box, &out, &st);
    const double contrast = horizontal_contrast(out);
    // The path is the focal length times the angle swept during the exposure (more off-axis).
    const double swept = cam.model.fx * rate * 0.020;
    EXPECT_GE(st.median_path_px, 0.98 * swept) << rate_dps;
    EXPECT_LE(st.median_path_px, 1.3 * swept + 1e-9) << rate_dps;
    if (rate_dps == 0.0) {
      EXPECT_EQ(cv::norm(out, radiance, cv::NORM_INF), 0.0);
    } else {
      EXPECT_GT(st.median_path_px, last_path);
      EXPECT_LT(contrast, 0.9 * last_contrast) << rate_dps;
    }
    last_contrast = contrast, last_path = st.median_path_px;
  }
}

TEST(Effects, ThermalLagTrailsTheMotion) {
  const Calibration calib = make_rig(0.5);
  const CameraCalibration& cam = calib.cameras[2];
  const MotionBlur blur(cam);
  // A step: bright on the left of the centre column.
  cv::Mat radiance(cam.model.height, cam.model.width, CV_32F);
  const int c0 = cam.model.width / 2;
  for (int v = 0; v < radiance.rows; ++v)
    for (int u = 0; u < radiance.cols; ++u) radiance.at<float>(v, u) = u < c0 ? 1.0f : 0.0f;
  const cv::Mat depth(cam.model.height, cam.model.width, CV_32F, cv::Scalar(0.0f));  // sky: rotation only
  const double tau = 0.010, rate = 60.0 * M_PI / 180.0;
  const TimeKernel lag = TimeKernel::exponential(tau);
  cv::Mat out;
  BlurStats st;
  blur.apply(radiance, depth, yaw_knots(lag, rate), lag, &out, &st);
  // The edge moves at fx * rate px/s; the half-level crossing trails the stamp's edge by
  // speed * tau * ln 2 (the exponential's median age), on the side the edge came from.
  const double speed = cam.model.fx * rate;
  const int v = radiance.rows / 2;
  double cross = -1;
  for (int u = 1; u < out.cols; ++u)
    if (out.at<float>(v, u - 1) >= 0.5f && out.at<float>(v, u) < 0.5f) cross = u - 0.5;
  ASSERT_GT(cross, 0);
  EXPECT_NEAR(std::abs(cross - (c0 - 0.5)), speed * tau * std::log(2.0), 1.0);
  EXPECT_GE(st.median_path_px, 0.98 * speed * 4 * tau);
  EXPECT_LE(st.median_path_px, 1.3 * speed * 4 * tau);
}

TEST(Effects, KernelCentroidIsTheContentTimeTheCamchainStates) {
  EXPECT_NEAR(TimeKernel::box(0.02).centroid(), 0.0, 1e-15) << "mid-exposure stamps";
  const TimeKernel lag = TimeKernel::exponential(0.010);
  double sw = 0, stw = 0;  // the weighted mean time, numerically
  for (int i = 0; i < 100000; ++i) {
    const double t = lag.t_begin + (i + 0.5) / 100000 * (lag.t_end - lag.t_begin);
    sw += lag.weight(t);
    stw += t * lag.weight(t);
  }
  EXPECT_NEAR(lag.centroid(), stw / sw, 1e-9);
  EXPECT_NEAR(lag.centroid(), -0.925 * 0.010, 1e-5);
}

// A facade-grey scene with the sun's disc (at its real irradiance) inside the frame or not.
struct SunScene {
  cv::Mat radiance;
  OpticsInput optics;
};
SunScene sun_scene(const CameraModel& m, bool sun_in_view, double uniform = -1) {
  SunScene s;
  s.radiance = uniform < 0 ? stripes(m) : cv::Mat(m.height, m.width, CV_32FC3, cv::Scalar::all(uniform));
  s.optics.ghosts = s.optics.smear = true;
  if (!sun_in_view) return s;
  const Vec2 sun_px(0.3 * m.width, 0.25 * m.height);
  Vec3 ray;
  m.unproject(sun_px, &ray);
  s.optics.sun_dir_c = ray.normalized();
  s.optics.sun_irradiance = sun_lens_irradiance();
  const double r = kSunDiscRadiusDeg * M_PI / 180.0 * m.fx;
  cv::circle(s.radiance, cv::Point(static_cast<int>(sun_px.x()), static_cast<int>(sun_px.y())), std::max(1, static_cast<int>(std::lround(r))),
             cv::Scalar::all(sun_disc_radiance()), cv::FILLED);
  return s;
}

Exposure converge(const RgbSensor& sensor, const SunScene& s, const RgbSensorOptions& o) {
  Exposure e;
  for (int i = 0; i < 40; ++i) {
    const cv::Mat img = sensor.capture(s.radiance, e, 7, s.optics);
    e = auto_exposure_step(e, cv::mean(img)[1], o);
  }
  return e;
}

TEST(Effects, SunInViewDrivesTheAutoExposureDownAndLowersContrast) {
  const Calibration calib = make_rig(0.5);
  const CameraModel& m = calib.cameras[0].model;
  const RgbSensorOptions o;
  const RgbSensor sensor(m, o);
  const SunScene clear = sun_scene(m, false), sunny = sun_scene(m, true);
  const Exposure e_clear = converge(sensor, clear, o), e_sun = converge(sensor, sunny, o);
  EXPECT_LT(e_sun.exposure_s, 0.85 * e_clear.exposure_s);
  CaptureStats st_clear, st_sun;
  const cv::Mat a = sensor.capture(clear.radiance, e_clear, 7, clear.optics, &st_clear);
  const cv::Mat b = sensor.capture(sunny.radiance, e_sun, 7, sunny.optics, &st_sun);
  // Away from the sun (the lower right quarter) the scene is darker and flatter.
  const cv::Rect far(m.width / 2, m.height / 2, m.width / 2, m.height / 2);
  EXPECT_LT(horizontal_contrast(b(far)), 0.8 * horizontal_contrast(a(far)));
  EXPECT_GT(st_sun.contrast_loss, 2.0 * st_clear.contrast_loss);
  EXPECT_GT(st_sun.contrast_loss, 0.05);
}

TEST(Effects, SunJustOutsideTheFrameStillVeilsIt) {
  const Calibration calib = make_rig(0.5);
  const CameraModel& m = calib.cameras[0].model;
  const RgbSensor sensor(m, RgbSensorOptions());
  SunScene s = sun_scene(m, false);
  const Exposure e;
  CaptureStats none, veiled;
  sensor.capture(s.radiance, e, 3, s.optics, &none);
  Vec3 ray;
  m.unproject(Vec2(m.width / 2.0, 0), &ray);
  // 5 degrees above the top edge.
  s.optics.sun_dir_c = (so3::exp_quat(Vec3(5.0 * M_PI / 180.0, 0, 0)) * ray.normalized()).normalized();
  s.optics.sun_irradiance = sun_lens_irradiance();
  sensor.capture(s.radiance, e, 3, s.optics, &veiled);
  EXPECT_GT(veiled.contrast_loss, none.contrast_loss + 0.05);
}

TEST(Effects, GhostsSitOppositeTheSourceAndSmearFillsItsColumn) {
  const Calibration calib = make_rig(0.5);
  const CameraModel& m = calib.cameras[0].model;
  const RgbSensor sensor(m, RgbSensorOptions());
  const SunScene s = sun_scene(m, true, 0.005);  // a dark, backlit scene around the sun: ghosts show
  Exposure e;
  e.exposure_s = 50e-6;
  OpticsInput off = s.optics;
  off.ghosts = off.smear = false;
  OpticsInput ghosts = off, smear = off;
  ghosts.ghosts = true;
  smear.smear = true;
  const cv::Mat base = sensor.capture(s.radiance, e, 5, off), g = sensor.capture(s.radiance, e, 5, ghosts),
                sm = sensor.capture(s.radiance, e, 5, smear);
  // The sun sits at (0.3 w, 0.25 h); a ghost of magnification -0.75 lies at c + 0.75 (c - p).
  const Vec2 c(m.cx, m.cy), p(0.3 * m.width, 0.25 * m.height), q = c + 0.75 * (c - p);
  const cv::Rect at_ghost(static_cast<int>(q.x()) - 3, static_cast<int>(q.y()) - 3, 7, 7);
  // Off the line through the sun and the centre, at the same distance from the sun: no ghost.
  const cv::Rect off_line(static_cast<int>(p.x()) - 3, static_cast<int>(q.y()) - 3, 7, 7);
  // The noise draw is the same in both captures, so the difference is the ghosts alone.
  const double d_at = mean_grey(g, at_ghost) - mean_grey(base, at_ghost);
  const double d_off = mean_grey(g, off_line) - mean_grey(base, off_line);
  EXPECT_GT(d_at, 1.0);
  EXPECT_LT(d_off, 0.3 * d_at);
  // Smear: the sun's column, far below it, is brighter than the rest of its row; without smear not.
  const int row = static_cast<int>(0.85 * m.height), col = static_cast<int>(p.x());
  const cv::Rect in_col(col - 1, row, 3, 5), off_col(col + 40, row, 3, 5);
  EXPECT_GT(mean_grey(sm, in_col), mean_grey(sm, off_col) + 20.0);
  EXPECT_LT(std::abs(mean_grey(base, in_col) - mean_grey(base, off_col)), 15.0);
}

TEST(Effects, FlickerShowsAtShortExposuresAndAveragesOutOverWholePeriods) {
  double spread_short = 0;
  for (double phase = 0; phase < 2 * M_PI; phase += 0.3)
    spread_short = std::max(spread_short, std::abs(flicker_scale(0.0, 0.5e-3, 50.0, phase) - 1.0));
  EXPECT_GT(spread_short, 0.9 * kFlickerDepth);
  for (double phase = 0; phase < 2 * M_PI; phase += 0.3)
    EXPECT_NEAR(flicker_scale(0.0, 0.030, 50.0, phase), 1.0, 1e-9);  // three whole 100 Hz periods
}

TEST(Effects, LampSpectraShiftColourAtTheSameLuminance) {
  SequenceSpec spec = scaled_spec(sequence_spec("NIGHT-OUT"), profile_by_name("quick", "NIGHT-OUT"));
  const Route route = Route::build(spec);
  const Scene tinted = build_scene(spec, route, 1);
  spec.effects.lamp_spectra = false;
  const Scene plain = build_scene(spec, route, 1);
  EXPECT_EQ(plain.street_lamp_tint, Vec3::Ones());
  const Vec3 y(0.2126, 0.7152, 0.0722), design(1.00, 0.80, 0.55);
  EXPECT_NEAR(y.dot(design.cwiseProduct(tinted.street_lamp_tint)), y.dot(design), 1e-9);
  const Vec3 sodium = design.cwiseProduct(tinted.street_lamp_tint);
  EXPECT_LT(sodium.z(), 0.05 * sodium.x());  // sodium light has almost no blue
  // The same street lamp in both scenes (the lights are placed identically).
  ASSERT_EQ(tinted.lights.size(), plain.lights.size());
  size_t street = 0;
  while (street < tinted.lights.size() && tinted.lights[street].indoor) ++street;
  ASSERT_LT(street, tinted.lights.size());
  EXPECT_LT(tinted.lights[street].intensity.z(), 0.1 * plain.lights[street].intensity.z());
}

TEST(Effects, LowLightReachesTheReadNoiseFloor) {
  const Calibration calib = make_rig(0.25);
  const CameraModel& m = calib.cameras[0].model;
  const RgbSensorOptions o;
  const RgbSensor sensor(m, o);
  // A night street (albedo 0.3 under 1e-4 ambient) at the longest exposure and the highest gain.
  const cv::Mat radiance(m.height, m.width, CV_32FC3, cv::Scalar::all(3e-5));
  Exposure e;
  e.exposure_s = o.max_exposure_s;
  e.gain = o.max_gain;
  CaptureStats st;
  const cv::Mat img = sensor.capture(radiance, e, 11, OpticsInput(), &st);
  const double electrons = 3e-5 * o.sensitivity * o.max_exposure_s;  // about 9 e-
  const double expected = electrons / std::sqrt(electrons + o.read_noise_e * o.read_noise_e +
                                                o.dark_current_e_s * o.max_exposure_s);
  EXPECT_NEAR(st.snr, expected, 0.25 * expected);
  cv::Scalar mean, sd;
  cv::meanStdDev(img, mean, sd);
  EXPECT_GT(sd[1], 0.15 * mean[1]);  // the noise is a large part of the image at this gain
}

TEST(Effects, SwitchesParseAndRejectUnknownNames) {
  Effects e;
  e.switch_off("sun_veil,column_smear");
  EXPECT_FALSE(e.sun_veil);
  EXPECT_FALSE(e.column_smear);
  EXPECT_TRUE(e.rgb_motion_blur);
  EXPECT_THROW(e.switch_off("blur"), Error);
  const Effects none = Effects::none();
  EXPECT_FALSE(none.rgb_motion_blur || none.tir_thermal_lag || none.sun_veil || none.flare_ghosts ||
               none.column_smear || none.mains_flicker || none.lamp_spectra);
}

}  // namespace
}  // namespace vti::sequences
