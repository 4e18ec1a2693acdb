#include "sequences/generate.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"
#include "core/common/progress.hpp"
#include "core/io/asl.hpp"
#include "core/io/csv.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"
#include "sequences/figures.hpp"
#include "sequences/frame_light.hpp"
#include "sequences/imu_sim.hpp"
#include "sequences/materials.hpp"
#include "sequences/motion_blur.hpp"
#include "sequences/noise.hpp"
#include "sequences/nuc.hpp"
#include "sequences/render.hpp"
#include "sequences/rgb_sensor.hpp"
#include "sequences/rig.hpp"
#include "sequences/route.hpp"
#include "sequences/scene.hpp"
#include "sequences/tir_sensor.hpp"
#include "sequences/trajectory.hpp"

namespace fs = std::filesystem;

namespace vti::sequences {

namespace {

constexpr int64_t kEpochNs = 1'000'000'000;  // stamps start at 1 s (no zero stamps)
constexpr int64_t kFrameNs = 40'000'000;     // 25 Hz hardware trigger

// Value at quantile q of a list, 0 when empty.
double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Mean of a list, 0 when empty.
double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

cv::Mat thermal_preview(const cv::Mat& counts16, cv::Size size) {
  cv::Mat f;
  counts16.convertTo(f, CV_32F);
  std::vector<float> v(f.begin<float>(), f.end<float>());
  std::sort(v.begin(), v.end());
  const float lo = v[v.size() / 100], hi = std::max(lo + 1.f, v[v.size() * 99 / 100]);
  cv::Mat g;
  f.convertTo(g, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  cv::equalizeHist(g, g);  // preview only: the cold sky would otherwise squeeze the scene
  cv::Mat bgr, out;
  cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
  cv::resize(bgr, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

// "LiDAR" ground truth: one pose every ~100 ms, stamped at the nearest camera trigger, with
// 1 cm per-axis translation noise and 0.06 deg per-axis rotation noise (about 0.1 deg in angle).
Trajectory lidar_groundtruth(const PlatformTrajectory& traj, uint64_t seed) {
  Trajectory out;
  SeqRng rng(hash_combine(seed, 0x11DA));
  int64_t last = -1;
  for (double t = 0; t <= traj.duration_s(); t += 0.1) {
    const int64_t k = std::llround(t / 0.04);
    if (k == last || k * 0.04 > traj.duration_s()) continue;
    last = k;
    const double tk = k * 0.04;
    SE3 T = traj.state(tk).T_w_b;
    const Vec3 dp(rng.normal(), rng.normal(), rng.normal());
    const Vec3 dr(rng.normal(), rng.normal(), rng.normal());
    T = SE3(T.so3() * so3::exp_quat(dr * (0.06 * M_PI / 180.0)), T.translation() + 0.01 * dp);
    out.push_back({kEpochNs + k * kFrameNs, T});
  }
  return out;
}

struct SegmentFigures {
  std::vector<double> saturated, dark_mean, low_texture_grad, textured_grad, stripe, all_grad;
};

// Camera poses at the kernel's knots, relative to the camera at the stamp t (T_c_ck).
std::vector<SE3> knot_poses(const PlatformTrajectory& traj, const SE3& T_b_c, double t, const TimeKernel& kernel) {
  const SE3 T_c_w = (traj.state(t).T_w_b * T_b_c).inverse();
  std::vector<SE3> out;
  for (double dt : MotionBlur::knot_times(kernel)) out.push_back(T_c_w * (traj.state(t + dt).T_w_b * T_b_c));
  return out;
}

// Frames the pipeline works on at once: enough to keep two cores busy around the in-order
// sensor stage, few enough to bound memory (about 25 MB each at 640x512).
constexpr int kFramesInFlight = 4;

// What is known about a frame before rendering: time, NUC state, segment.
struct FramePlan {
  double t = 0;
  bool in_nuc = false;          ///< thermal stream paused: no cam2/cam3 frame
  bool frozen = false;          ///< thermal frame repeats the last one before the NUC
  int epoch = 0;                ///< NUC epoch (FPN offsets re-drawn at each)
  double last_nuc_end_s = 0;    ///< drift restarts here
  const Segment* segment = nullptr;
};

std::vector<FramePlan> plan_frames(int n_frames, const std::vector<NucEvent>& nucs, const PlatformTrajectory& traj,
                                   const Route& route, const SequenceSpec& spec) {
  std::vector<FramePlan> plan(n_frames);
  bool had_tir = false;  // a frozen frame needs an earlier image to repeat
  for (int k = 0; k < n_frames; ++k) {
    FramePlan& p = plan[k];
    p.t = k * 0.04;
    bool frozen = false;
    for (const auto& e : nucs) {
      if (p.t >= e.start_s && p.t < e.end_s) p.in_nuc = true;
      if (p.t >= e.end_s && p.t < e.end_s + e.frozen_frames * 0.04 - 1e-9) frozen = true;
    }
    p.frozen = !p.in_nuc && frozen && had_tir;
    had_tir |= !p.in_nuc;
    p.epoch = nuc_epoch(nucs, p.t, &p.last_nuc_end_s);
    const RoutePoint rp = route.at(traj.route_s(p.t));
    p.segment = &spec.segments[std::min<int>(rp.segment, static_cast<int>(spec.segments.size()) - 1)];
  }
  return plan;
}

// Per-frame challenge figures, filled by the parallel write stage.
struct FrameFigures {
  std::optional<double> saturated, dark_mean, grad, stripe;
  std::optional<ThermalStats> tstats;
  double saturated_all = 0, contrast_loss = 0, snr = 0, exposure_ms = 0, gain = 1;
  double rgb_blur_px = 0, tir_blur_px = 0, angular_rate_dps = 0;
};

// Calibration figures of a group of frames (docs/sequences.md, the per-challenge table).
nlohmann::json group_figures(const std::vector<const FrameFigures*>& frames) {
  std::vector<double> sat, loss, snr, exp_ms, gain, blur, tblur, rate;
  for (const FrameFigures* f : frames) {
    sat.push_back(f->saturated_all), loss.push_back(f->contrast_loss), snr.push_back(f->snr);
    exp_ms.push_back(f->exposure_ms), gain.push_back(f->gain), blur.push_back(f->rgb_blur_px);
    rate.push_back(f->angular_rate_dps);
    if (f->tir_blur_px >= 0) tblur.push_back(f->tir_blur_px);
  }
  // Blur at the median angular rate: the frames whose rate lies between its 40th and 60th percentiles.
  const double r40 = quantile_of(rate, 0.4), r60 = quantile_of(rate, 0.6);
  std::vector<double> blur_mid, tblur_mid;
  for (const FrameFigures* f : frames)
    if (f->angular_rate_dps >= r40 && f->angular_rate_dps <= r60) {
      blur_mid.push_back(f->rgb_blur_px);
      if (f->tir_blur_px >= 0) tblur_mid.push_back(f->tir_blur_px);
    }
  return {{"frames", frames.size()},
          {"saturated_fraction_mean", mean_of(sat)},
          {"saturated_fraction_p90", quantile_of(sat, 0.9)},
          {"contrast_loss_median", quantile_of(loss, 0.5)},
          {"snr_median", quantile_of(snr, 0.5)},
          {"exposure_ms_median", quantile_of(exp_ms, 0.5)},
          {"exposure_ms_p90", quantile_of(exp_ms, 0.9)},
          {"gain_db_median", 20.0 * std::log10(std::max(1.0, quantile_of(gain, 0.5)))},
          {"angular_rate_dps_median", quantile_of(rate, 0.5)},
          {"rgb_blur_px_at_median_rate", quantile_of(blur_mid, 0.5)},
          {"rgb_blur_px_p90", quantile_of(blur, 0.9)},
          {"tir_blur_px_at_median_rate", quantile_of(tblur_mid, 0.5)},
          {"tir_blur_px_p90", quantile_of(tblur, 0.9)}};
}

// One frame set in flight. Reused through the pool so the big buffers are not reallocated.
struct FrameJob {
  int k = 0;
  RenderOutput ro[4];
  bool rendered[4] = {false, false, false, false};
  bool depth_frame = false;
  cv::Mat images[4];
  cv::Mat blurred[4];           ///< exposure-integrated radiance (motion blur, thermal lag)
  BlurStats blur[4];
  double sun_visible[2] = {0, 0};  ///< share of the sun's disc the RGB cameras see unobstructed
  std::string name, depth_name;
  double mean_rgb = 0;
  CaptureStats capture0;
  Exposure exposure;
};

class JobPool {
 public:
  FrameJob* get() {
    std::lock_guard<std::mutex> lock(m_);
    if (free_.empty()) {
      all_.push_back(std::make_unique<FrameJob>());
      return all_.back().get();
    }
    FrameJob* j = free_.back();
    free_.pop_back();
    return j;
  }
  void put(FrameJob* j) {
    std::lock_guard<std::mutex> lock(m_);
    free_.push_back(j);
  }

 private:
  std::mutex m_;
  std::vector<std::unique_ptr<FrameJob>> all_;
  std::vector<FrameJob*> free_;
};

}  // namespace

GenerateResult generate(const std::string& name, const std::string& profile, const std::string& out_root,
                        uint64_t seed, Logger& log, bool quiet) {
  return generate(sequence_spec(name), profile_by_name(profile, name), out_root, seed, log, quiet);
}

GenerateResult generate(const SequenceSpec& spec_full, const Profile& profile, const std::string& out_root,
                        uint64_t seed, Logger& log, bool quiet) {
  const double t_start_ms = now_ms();
  const SequenceSpec spec = scaled_spec(spec_full, profile);
  const Route route = Route::build(spec);
  const PlatformTrajectory traj(spec, profile, route, seed);
  const Scene scene = build_scene(spec, route, seed);
  const ImuNoise imu_noise;
  Calibration calib = make_rig(profile.image_scale, imu_noise);
  // The microbolometer's image is a thermal average of the past (TirSensorOptions::time_constant_s):
  // its content lags the stamp by the kernel's centroid, the camera-IMU time offset a Kalibr
  // calibration of this rig finds (timeshift_cam_imu: t_imu = t_cam + shift).
  if (spec.effects.tir_thermal_lag) {
    const double tau = (spec.fpn ? TirSensorOptions::strong_fpn() : TirSensorOptions()).time_constant_s;
    const auto shift = static_cast<Timestamp>(std::llround(TimeKernel::exponential(tau).centroid() * 1e9));
    for (auto& c : calib.cameras)
      if (c.modality == Modality::kThermal) c.time_offset_ns = shift;
  }
  const std::vector<NucEvent> nucs = schedule_nucs(profile, traj, seed);

  GenerateResult result;
  result.path = (fs::path(out_root) / spec.name).string();
  const fs::path root(result.path);
  std::error_code ec;
  fs::remove_all(root, ec);
  for (const char* d : {"calib", "mav0/cam0/data", "mav0/cam1/data", "mav0/cam2/data", "mav0/cam3/data", "mav0/imu0",
                        "mav0/state_groundtruth_estimate0", "mav0/lidar_gt", "mav0/depth/cam0/data",
                        "mav0/depth/cam2/data"}) {
    fs::create_directories(root / d, ec);
    require(!ec, "cannot create directory: " + ec.message(), {(root / d).string()});
  }
  log.info("generate {} ({} profile, seed {}): {:.1f} m route, {:.1f} s, {} primitives, {} lights, {} NUCs",
           spec.name, profile.name, seed, route.length(), traj.duration_s(), scene.primitives.size(),
           scene.lights.size(), nucs.size());

  // IMU and ground truth.
  const ImuSimulation imu = simulate_imu(traj, kEpochNs, imu_noise, seed);
  io::write_imu_csv((root / "mav0/imu0/data.csv").string(), imu.samples);
  io::write_asl_groundtruth((root / "mav0/state_groundtruth_estimate0/data.csv").string(), imu.groundtruth);
  io::write_tum((root / "mav0/lidar_gt/data.tum").string(), lidar_groundtruth(traj, seed));
  io::write_kalibr((root / "calib/camchain-imucam.yaml").string(), (root / "calib/imu.yaml").string(), calib);
  for (const auto& c : calib.cameras) io::write_asl_camera_yaml((root / "mav0" / c.label / "sensor.yaml").string(), c);

  // Sensors.
  std::vector<CameraRenderer> renderers;
  for (const auto& c : calib.cameras) renderers.emplace_back(c);
  const RgbSensorOptions rgb_opts;
  const RgbSensor rgb0(calib.cameras[0].model, rgb_opts), rgb1(calib.cameras[1].model, rgb_opts);
  const TirSensorOptions tir_opts = spec.fpn ? TirSensorOptions::strong_fpn() : TirSensorOptions();
  TirSensor tir2(calib.cameras[2].model, tir_opts, profile.image_scale, hash_combine(seed, 2));
  TirSensor tir3(calib.cameras[3].model, tir_opts, profile.image_scale, hash_combine(seed, 3));
  int tir_epoch = 0;
  const Effects& fx = spec.effects;
  std::vector<MotionBlur> blurs;
  for (const auto& c : calib.cameras) blurs.emplace_back(c);
  const double mains_phase = 2.0 * M_PI * hash_to_unit(hash_combine(seed, 0xF11C));

  const int n_frames = static_cast<int>(std::floor(traj.duration_s() / 0.04 + 1e-9)) + 1;
  const std::vector<FramePlan> plan = plan_frames(n_frames, nucs, traj, route, spec);
  std::vector<ImageRecord> rec[4], depth_rec[2];
  std::ofstream exposure_csv[2] = {io::open_for_writing((root / "mav0/cam0/exposure.csv").string()),
                                   io::open_for_writing((root / "mav0/cam1/exposure.csv").string())};
  for (auto& f : exposure_csv) f << "#timestamp [ns],exposure_us,gain\n";
  std::ofstream frozen_csv[2] = {io::open_for_writing((root / "mav0/cam2/frozen.csv").string()),
                                 io::open_for_writing((root / "mav0/cam3/frozen.csv").string())};
  for (auto& f : frozen_csv) f << "#timestamp [ns]\n";

  std::vector<int> sheet_frames;
  for (int i = 0; i < profile.contact_sheet_times; ++i)
    sheet_frames.push_back(std::min(n_frames - 1, static_cast<int>((i + 0.5) * n_frames / profile.contact_sheet_times)));
  std::vector<cv::Mat> sheet_rows;

  std::vector<FrameFigures> frame_figures(n_frames);
  Exposure exposure;
  cv::Mat last_tir[2];
  int supersampled = 0;
  std::atomic<int64_t> render_us{0}, write_us{0};
  double sensor_ms = 0;
  ProgressBar bar("generate " + spec.name, n_frames, quiet);
  JobPool pool;

  // Frames go through a pipeline so that both cores stay busy: rendering and writing run for
  // several frames at once; the sensor stage runs in frame order because auto-exposure reacts
  // to the previous frame and the thermal FPN changes at NUCs. Every random draw is keyed by the
  // frame index, so the bytes do not depend on the schedule.
  int next_k = 0;
  auto input = [&](tbb::flow_control& fc) -> FrameJob* {
    if (next_k >= n_frames) {
      fc.stop();
      return nullptr;
    }
    FrameJob* job = pool.get();
    job->k = next_k++;
    return job;
  };
  auto render = [&](FrameJob* job) -> FrameJob* {
    const double t0 = now_ms();
    const FramePlan& fp = plan[job->k];
    const BodyState st = traj.state(fp.t);
    const LightingContext lighting = make_lighting(scene, st.T_w_b.translation(), seed);
    job->depth_frame = job->k % profile.depth_every == 0;
    for (int c = 0; c < 4; ++c) {
      job->rendered[c] = !(c >= 2 && (fp.in_nuc || fp.frozen));
      // A thermal camera in a NUC still needs depth on depth frames: ground truth, not an image.
      const bool depth_only = !job->rendered[c] && job->depth_frame && c == 2;
      if (!job->rendered[c] && !depth_only) continue;
      const SE3 T_w_c = st.T_w_b * calib.cameras[c].T_b_c;
      renderers[c].render(scene, lighting, T_w_c, job->rendered[c] && profile.supersample, &job->ro[c]);
      if (c < 2) job->sun_visible[c] = fx.sun_veil ? sun_visibility(scene, T_w_c.translation()) : 0.0;
      job->blur[c] = BlurStats();
      if (c >= 2 && job->rendered[c] && fx.tir_thermal_lag) {
        // The microbolometer integrates the past with its thermal time constant.
        const TimeKernel kernel = TimeKernel::exponential(tir_opts.time_constant_s);
        blurs[c].apply(job->ro[c].radiance, job->ro[c].depth, knot_poses(traj, calib.cameras[c].T_b_c, fp.t, kernel),
                       kernel, &job->blurred[c], &job->blur[c]);
        std::swap(job->ro[c].radiance, job->blurred[c]);
      }
    }
    render_us += static_cast<int64_t>(1000 * (now_ms() - t0));
    return job;
  };
  auto sense = [&](FrameJob* job) -> FrameJob* {
    const double t0 = now_ms();
    const int k = job->k;
    const FramePlan& fp = plan[k];
    const int64_t t_ns = kEpochNs + k * kFrameNs;
    job->name = std::to_string(t_ns) + ".png";
    if (fp.epoch != tir_epoch) {
      tir2.nuc(fp.epoch);
      tir3.nuc(fp.epoch);
      tir_epoch = fp.epoch;
    }
    if (k == 0) {
      // The camera has been running before the recording starts: converge the exposure.
      for (int i = 0; i < 40; ++i)
        exposure = auto_exposure_step(exposure, rgb0.predicted_mean(job->ro[0].radiance, exposure), rgb_opts);
    }
    for (int c = 0; c < 4; ++c) supersampled += job->rendered[c] && c < 2 ? job->ro[c].supersampled_pixels : 0;
    const uint64_t key = hash3(seed, 0xF7A3E, static_cast<uint64_t>(k));
    const BodyState st = traj.state(fp.t);
    const bool artificial = scene.night || fp.segment->indoor;  // lamps are (nearly) all the light
    const cv::Mat* radiance[2] = {&job->ro[0].radiance, &job->ro[1].radiance};
    OpticsInput optics[2];
    for (int c = 0; c < 2; ++c) {
      const SE3 T_w_c = st.T_w_b * calib.cameras[c].T_b_c;
      if (fx.rgb_motion_blur) {
        // The exposure, centred on the stamp as the driver reports it, integrates along the trajectory.
        const TimeKernel kernel = TimeKernel::box(exposure.exposure_s);
        blurs[c].apply(job->ro[c].radiance, job->ro[c].depth, knot_poses(traj, calib.cameras[c].T_b_c, fp.t, kernel),
                       kernel, &job->blurred[c], &job->blur[c]);
        radiance[c] = &job->blurred[c];
      }
      optics[c].ghosts = fx.flare_ghosts;
      optics[c].smear = fx.column_smear;
      optics[c].sun_dir_c = T_w_c.rotation().transpose() * scene.sun_dir_w;
      optics[c].sun_irradiance = sun_lens_irradiance() * job->sun_visible[c];
      optics[c].light_scale =
          artificial && fx.mains_flicker ? flicker_scale(fp.t, exposure.exposure_s, fx.mains_hz, mains_phase) : 1.0;
    }
    job->exposure = exposure;
    job->images[0] = rgb0.capture(*radiance[0], exposure, hash_combine(key, 0), optics[0], &job->capture0);
    job->images[1] = rgb1.capture(*radiance[1], exposure, hash_combine(key, 1), optics[1]);
    frame_figures[k].angular_rate_dps = st.omega_b.norm() * 180.0 / M_PI;
    for (int c = 2; c < 4; ++c) {
      job->images[c].release();
      if (fp.in_nuc) continue;
      if (fp.frozen) {
        job->images[c] = last_tir[c - 2];
        frozen_csv[c - 2] << t_ns << '\n';
      } else {
        job->images[c] = (c == 2 ? tir2 : tir3).capture(job->ro[c].radiance, fp.t - fp.last_nuc_end_s, hash_combine(key, c));
        last_tir[c - 2] = job->images[c];
      }
    }
    for (int c = 0; c < 4; ++c)
      if (!job->images[c].empty()) rec[c].push_back({t_ns, job->name});
    for (int i = 0; i < 2; ++i)
      exposure_csv[i] << t_ns << ',' << fmt::format("{:.3f}", exposure.exposure_s * 1e6) << ','
                      << fmt::format("{:.4f}", exposure.gain) << '\n';
    if (job->depth_frame) {
      job->depth_name = std::to_string(t_ns) + ".exr";
      for (int i = 0; i < 2; ++i) depth_rec[i].push_back({t_ns, job->depth_name});
    }
    // Contact-sheet rows: the first frame at or after each chosen time that has a thermal image.
    if (sheet_rows.size() < sheet_frames.size() && k >= sheet_frames[sheet_rows.size()] &&
        (!job->images[2].empty() || k == n_frames - 1)) {
      const cv::Size sz(320, 256);
      cv::Mat left, right, row;
      cv::resize(job->images[0], left, sz, 0, 0, cv::INTER_AREA);
      right = job->images[2].empty() ? cv::Mat(sz, CV_8UC3, cv::Scalar(40, 0, 40)) : thermal_preview(job->images[2], sz);
      cv::hconcat(left, right, row);
      cv::putText(row, fmt::format("t={:.1f}s {}", fp.t, fp.segment->label), {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(0, 255, 255), 1);
      sheet_rows.push_back(row);
    }
    // Auto-exposure reacts to this frame for the next one (the lag).
    job->mean_rgb = mean_intensity(job->images[0]);
    exposure = auto_exposure_step(exposure, job->mean_rgb, rgb_opts);
    bar.update(k + 1);
    sensor_ms += now_ms() - t0;
    return job;
  };
  auto write = [&](FrameJob* job) {
    const double t0 = now_ms();
    const int k = job->k;
    const Segment& seg = *plan[k].segment;
    cv::parallel_for_(cv::Range(0, 4), [&](const cv::Range& r) {
      for (int c = r.start; c < r.end; ++c)
        if (!job->images[c].empty())
          io::write_png((root / "mav0" / calib.cameras[c].label / "data" / job->name).string(), job->images[c], io::kPngFast);
    });
    if (job->depth_frame)
      for (int i = 0; i < 2; ++i) {
        const int c = i == 0 ? 0 : 2;
        io::write_exr_depth((root / "mav0/depth" / calib.cameras[c].label / "data" / job->depth_name).string(),
                            job->ro[c].depth);
      }
    // Challenge figures, per segment kind (aggregated in frame order after the pipeline).
    FrameFigures& f = frame_figures[k];
    f.saturated_all = saturated_fraction(job->images[0]);
    if (seg.glare) f.saturated = f.saturated_all;
    f.contrast_loss = job->capture0.contrast_loss;
    f.snr = job->capture0.snr;
    f.exposure_ms = job->exposure.exposure_s * 1e3;
    f.gain = job->exposure.gain;
    f.rgb_blur_px = job->blur[0].median_path_px;
    f.tir_blur_px = job->rendered[2] ? job->blur[2].median_path_px : -1.0;
    if (seg.dark) f.dark_mean = job->mean_rgb;
    if (k % 5 == 0) f.grad = gradient_density(job->images[0]);
    if (k % 10 == 0 && !job->images[2].empty()) {
      f.stripe = column_stripe_amplitude(job->images[2]);
      if (k % 50 == 0) f.tstats = thermal_stats(job->images[2]);
    }
    for (auto& im : job->images) im.release();
    write_us += static_cast<int64_t>(1000 * (now_ms() - t0));
    pool.put(job);
  };
  tbb::parallel_pipeline(
      kFramesInFlight,
      tbb::make_filter<void, FrameJob*>(tbb::filter_mode::serial_in_order, input) &
          tbb::make_filter<FrameJob*, FrameJob*>(tbb::filter_mode::parallel, render) &
          tbb::make_filter<FrameJob*, FrameJob*>(tbb::filter_mode::serial_in_order, sense) &
          tbb::make_filter<FrameJob*, void>(tbb::filter_mode::parallel, write));
  bar.finish();
  const double render_ms = render_us.load() / 1000.0, write_ms = write_us.load() / 1000.0;

  SegmentFigures fig;
  std::vector<ThermalStats> tstats;
  for (int k = 0; k < n_frames; ++k) {
    const FrameFigures& f = frame_figures[k];
    const Segment& seg = *plan[k].segment;
    if (f.saturated) fig.saturated.push_back(*f.saturated);
    if (f.dark_mean) fig.dark_mean.push_back(*f.dark_mean);
    if (f.grad) {
      fig.all_grad.push_back(*f.grad);
      (seg.low_texture ? fig.low_texture_grad : fig.textured_grad).push_back(*f.grad);
    }
    if (f.stripe) fig.stripe.push_back(*f.stripe);
    if (f.tstats) tstats.push_back(*f.tstats);
  }

  {
    // Per-frame challenge figures of cam0 (and the cam2 blur), in frame order.
    auto f = io::open_for_writing((root / "frame_figures.csv").string());
    f << "#timestamp [ns],saturated_fraction,contrast_loss,snr,exposure_us,gain_db,rgb_blur_px,tir_blur_px,"
         "angular_rate_dps\n";
    for (int k = 0; k < n_frames; ++k) {
      const FrameFigures& r = frame_figures[k];
      f << kEpochNs + k * kFrameNs << ',' << fmt::format("{:.5f},{:.4f},{:.2f},{:.3f},{:.2f},{:.3f},{:.3f},{:.3f}", r.saturated_all,
                                                       r.contrast_loss, r.snr, r.exposure_ms * 1e3,
                                                       20.0 * std::log10(std::max(1.0, r.gain)), r.rgb_blur_px,
                                                       r.tir_blur_px, r.angular_rate_dps)
        << '\n';
    }
  }
  std::vector<const FrameFigures*> by_kind[3];  // glare, dark, nominal
  for (int k = 0; k < n_frames; ++k) {
    const Segment& seg = *plan[k].segment;
    by_kind[seg.glare ? 0 : (seg.dark ? 1 : 2)].push_back(&frame_figures[k]);
  }
  for (int c = 0; c < 4; ++c)
    io::write_camera_csv((root / "mav0" / calib.cameras[c].label / "data.csv").string(), rec[c]);
  for (int i = 0; i < 2; ++i)
    io::write_camera_csv((root / "mav0/depth" / (i == 0 ? "cam0" : "cam2") / "data.csv").string(), depth_rec[i]);
  for (const char* cam : {"cam2", "cam3"}) {
    auto f = io::open_for_writing((root / "mav0" / cam / "nuc.csv").string());
    f << "#start [ns],end [ns]\n";
    for (const auto& e : nucs)
      f << kEpochNs + std::llround(e.start_s * 1e9) << ',' << kEpochNs + std::llround(e.end_s * 1e9) << '\n';
  }
  if (!sheet_rows.empty()) {
    cv::Mat sheet;
    cv::vconcat(sheet_rows, sheet);
    io::write_png((root / "contact_sheet.png").string(), sheet, 3);
  }

  // sequence.json
  nlohmann::json figures;
  const Challenges ch = spec.challenges();
  if (!fig.saturated.empty()) figures["glare_saturated_fraction"] = mean_of(fig.saturated);
  if (!fig.dark_mean.empty()) figures["dark_mean_intensity"] = mean_of(fig.dark_mean);
  if (!fig.low_texture_grad.empty()) {
    figures["low_texture_gradient_density"] = mean_of(fig.low_texture_grad);
    figures["textured_gradient_density"] = mean_of(fig.textured_grad);  // the rest of the same sequence
  }
  figures["gradient_density"] = mean_of(fig.all_grad);
  const char* kinds[3] = {"glare", "dark", "nominal"};
  for (int i = 0; i < 3; ++i)
    if (!by_kind[i].empty()) figures["calibration"][kinds[i]] = group_figures(by_kind[i]);
  figures["tir_column_stripe_amplitude"] = mean_of(fig.stripe);
  if (!tstats.empty()) {
    ThermalStats m;
    for (const auto& s : tstats) {
      m.min += s.min, m.max += s.max, m.p1 += s.p1, m.p50 += s.p50, m.p99 += s.p99;
      m.grad_p50 += s.grad_p50, m.grad_p90 += s.grad_p90, m.grad_p99 += s.grad_p99;
      m.stripe_amplitude += s.stripe_amplitude;
    }
    const double n = static_cast<double>(tstats.size());
    m.min /= n, m.max /= n, m.p1 /= n, m.p50 /= n, m.p99 /= n, m.grad_p50 /= n, m.grad_p90 /= n, m.grad_p99 /= n;
    m.stripe_amplitude /= n;
    figures["tir_stats_cam2"] = m.to_json();
  }
  result.length_m = traj.travelled_length();
  result.duration_s = traj.duration_s();
  result.frames = n_frames;
  result.tir_frames = static_cast<int>(rec[2].size());
  result.figures = figures;

  nlohmann::json info;
  info["name"] = spec.name;
  info["length_m"] = result.length_m;
  info["route_length_m"] = route.length();
  info["table_length_m"] = spec.table_length_m;
  info["duration_s"] = result.duration_s;
  info["profile"] = profile.name;
  info["seed"] = seed;
  info["generator_version"] = kGeneratorVersion;
  info["platform"] = platform_name(spec.platform);
  info["speed_mps"] = spec.speed_mps;
  info["challenges"] = ch.to_json();
  info["effects"] = spec.effects.to_json();
  info["nuc_events"] = nlohmann::json::array();
  for (const auto& e : nucs)
    info["nuc_events"].push_back({{"start_ns", kEpochNs + std::llround(e.start_s * 1e9)},
                                  {"end_ns", kEpochNs + std::llround(e.end_s * 1e9)},
                                  {"frozen_frames", e.frozen_frames},
                                  {"in_fast_turn", e.in_fast_turn}});
  info["segments"] = nlohmann::json::array();
  for (int i = 0; i < static_cast<int>(spec.segments.size()); ++i) {
    const auto& s = spec.segments[i];
    // Times at which the platform enters and leaves the segment.
    double t_in = -1, t_out = traj.duration_s();
    for (double t = 0; t <= traj.duration_s(); t += 0.02) {
      const double s_t = traj.route_s(t);
      if (t_in < 0 && s_t >= route.segment_start(i) - 1e-9) t_in = t;
      if (s_t > route.segment_end(i)) { t_out = t; break; }
    }
    info["segments"].push_back({{"label", s.label},
                                {"length_m", s.length_m},
                                {"turn_deg", s.turn_deg},
                                {"indoor", s.indoor},
                                {"dark", s.dark},
                                {"glare", s.glare},
                                {"low_texture", s.low_texture},
                                {"start_ns", kEpochNs + std::llround(std::max(0.0, t_in) * 1e9)},
                                {"end_ns", kEpochNs + std::llround(t_out * 1e9)}});
  }
  info["figures"] = figures;
  info["rates_hz"] = {{"camera", 25}, {"imu", imu_noise.rate_hz}, {"lidar_gt", 10}};
  info["depth_every_n_frames"] = profile.depth_every;
  {
    auto f = io::open_for_writing((root / "sequence.json").string());
    f << info.dump(2) << '\n';
  }
  result.wall_s = (now_ms() - t_start_ms) / 1000.0;
  log.info("generate {}: {} frames ({} TIR), {:.1f} m, {:.1f} s wall ({:.1f} ms/frame set: render {:.1f}, sensor {:.1f}, "
           "write {:.1f}); {:.1f}% RGB pixels supersampled",
           spec.name, n_frames, result.tir_frames, result.length_m, result.wall_s, 1000.0 * result.wall_s / n_frames,
           render_ms / n_frames, sensor_ms / n_frames, write_ms / n_frames,
           100.0 * supersampled / (2.0 * n_frames * calib.cameras[0].model.width * calib.cameras[0].model.height));
  log.info("figures {}: {}", spec.name, figures.dump());
  return result;
}

}  // namespace vti::sequences
