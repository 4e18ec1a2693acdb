#include "core/estimator/run_sequence.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/common/run_status.hpp"
#include "core/common/thread_priority.hpp"
#include "core/config/config.hpp"
#include "core/estimator/frame_prefetcher.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"

namespace vti::estimator {

namespace fs = std::filesystem;

double peak_rss_mb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return 0;
}

namespace {

Timestamp stamp_of(Timestamp t) { return t; }
Timestamp stamp_of(const ImageRecord& r) { return r.t_ns; }

/// An image the camera 'driver' could not deliver (missing, undecodable, or not the calibrated
/// size and depth) is empty, with the reason appended to `why`: the frame goes on without it.
cv::Mat load_image(const std::string& path, const io::ImageExpectation& expect, std::string* why) {
  try {
    return io::read_grey_image(path, expect);
  } catch (const Error& e) {
    *why += (why->empty() ? "" : "; ") + std::string(e.what());
    return {};
  }
}

/// The frame list is camera 0's; other cameras join by exact stamp (hardware trigger). A missing
/// row in another camera (thermal NUC) leaves its image empty for that frame set.
struct FrameIndex {
  const std::vector<ImageRecord>* master = nullptr;
  std::vector<std::map<Timestamp, std::string>> others;
  std::vector<io::ImageExpectation> expect;  ///< per camera: its calibrated size and depth
  /// Camera 0's timeshift_cam_imu: its image content is at stamp + shift in IMU time (Kalibr's
  /// convention), and so is the frame set's state. Other cameras' shifts: `partner_shift_ns`.
  Timestamp shift_ns = 0;
  std::vector<Timestamp> partner_shift_ns;
};

FrameIndex index_frames(const io::Dataset& ds, const std::vector<std::string>& labels, const std::string& config_path) {
  for (const auto& l : labels)
    require(ds.calibration().has_camera(l), "sequence has no camera '" + l + "'", {config_path, 0, "sensors.cameras"});
  FrameIndex idx;
  idx.master = &ds.frames(labels[0]);
  idx.others.resize(labels.size());
  for (const auto& l : labels) idx.expect.push_back(io::image_expectation(ds.calibration().camera(l)));
  idx.shift_ns = ds.calibration().camera(labels[0]).time_offset_ns;
  for (const auto& l : labels) idx.partner_shift_ns.push_back(ds.calibration().camera(l).time_offset_ns - idx.shift_ns);
  for (size_t c = 1; c < labels.size(); ++c) {
    size_t shared = 0;
    for (const auto& r : ds.frames(labels[c])) {
      idx.others[c][r.t_ns] = r.path;
      shared += std::binary_search(idx.master->begin(), idx.master->end(), r.t_ns,
                                   [](const auto& a, const auto& b) { return stamp_of(a) < stamp_of(b); });
    }
    // Not one frame set would have this camera's image: the streams are not on one trigger.
    require(shared > 0 || idx.others[c].empty() || idx.master->empty(),
            "no stamp of " + labels[c] + " equals one of " + labels[0] + " (the cameras must share trigger stamps; "
            "a clock offset between them?)",
            {(fs::path(ds.mav0_dir()) / labels[c] / "data.csv").string(), 0, "timestamp"});
  }
  return idx;
}

/// What one replay of the sequence through the estimator produced.
struct Replay {
  Trajectory traj;
  std::vector<StampedPose> keyframes;
  std::vector<io::MapPointRecord> points;
  EstimatorStatus status;
  std::string crash;  ///< the exception that stopped the estimator, if any
  int frames = 0;
  int dropped_frames = 0;  ///< frame sets skipped: camera 0's image could not be read
  int dropped_images = 0;  ///< every unreadable image (camera 0's included)
  std::string first_drop;  ///< why the first one was dropped
};

/// Feeds IMU samples and frame sets in time order (at the camera rate in real time) and collects
/// the poses, with the replay's latency figures in `lat`.
Replay replay(const io::Dataset& ds, const FrameIndex& idx, const EstimatorOptions& opts, const RunOptions& ro,
              const std::string& seq_name, Logger& log, LatencyRegistry& lat) {
  Replay out;
  const auto& master = *idx.master;
  const auto& imu = ds.imu();
  Estimator est(ds.calibration(), opts, ro.mode, &log, &lat);
  const size_t n = ro.max_frames > 0 ? std::min<size_t>(master.size(), ro.max_frames) : master.size();
  ProgressBar bar("vti run " + seq_name + " " + opts.name, n, !ro.progress);
  size_t imu_i = 0;
  double last_out_ms = -1;
  // Real time: this thread tracks every frame as it arrives and must win a core the moment it
  // wakes (TrackingOptions::fifo_priority); restored when the run ends.
  std::optional<ScopedFifoPriority> fifo;
  if (ro.mode == Mode::kRealtime && opts.tracking.fifo_priority > 0) {
    fifo.emplace(opts.tracking.fifo_priority);
    if (!fifo->active())
      log.warn("tracking.fifo_priority {}: SCHED_FIFO not permitted here (needs CAP_SYS_NICE or RLIMIT_RTPRIO); "
               "tracking runs under normal scheduling",
               opts.tracking.fifo_priority);
  }
  const auto t_start = std::chrono::steady_clock::now();
  auto due = t_start;  // real time: when the current frame 'arrived'
  // The camera 'driver' decodes up to 4 frames ahead at a lower priority: PNG decoding is an
  // artefact of the dataset, and the tracking thread must get a core when a frame is due.
  constexpr int kDecoderNice = 8;
  // The estimator works on intensities only, so the driver delivers grey, as a camera set to
  // mono8 would (the same grey values, read_grey_image).
  // An unreadable image is dropped as a camera driver drops a bad frame; load_errors[i] (written
  // by the loader before frame i is queued, read after it is taken) says why.
  std::vector<std::string> load_errors(n);
  std::vector<int> unreadable(n, 0);
  FramePrefetcher frames(
      [&](size_t i) {
        FrameSet f;
        f.t_ns = master[i].t_ns + idx.shift_ns;
        f.images.push_back(load_image(master[i].path, idx.expect[0], &load_errors[i]));
        for (size_t c = 1; c < idx.others.size(); ++c) {
          auto it = idx.others[c].find(master[i].t_ns);
          const bool listed = it != idx.others[c].end();
          f.images.push_back(listed ? load_image(it->second, idx.expect[c], &load_errors[i]) : cv::Mat());
          unreadable[i] += listed && f.images.back().empty();
        }
        unreadable[i] += f.images[0].empty();
        return f;
      },
      n, 4, kDecoderNice);
  try {
    for (size_t i = 0; i < n; ++i) {
      const Timestamp t = master[i].t_ns + idx.shift_ns;  // IMU time of the frame set
      if (ro.mode == Mode::kRealtime) {
        // Frames arrive at the camera rate: wait for this frame's wall-clock time.
        due = t_start + std::chrono::nanoseconds(master[i].t_ns - master[0].t_ns);
        std::this_thread::sleep_until(due);
        // How late the replay's own wake-up was: what the estimator cannot make up for.
        lat.add("frame_arrival_delay",
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - due).count());
      }
      while (imu_i < imu.size() && imu[imu_i].t_ns <= t) est.add_imu(imu[imu_i++]);
      // One sample past the frame lets the IMU be interpolated exactly at the stamp.
      if (imu_i < imu.size()) est.add_imu(imu[imu_i]);
      FrameSet fsets;
      {
        // Time spent waiting for the decoded frame (decoding itself runs ahead).
        ScopedTimer timer(lat, "image_io");
        fsets = std::move(*frames.next());
      }
      out.frames = static_cast<int>(i + 1);
      if (unreadable[i] > 0) {
        log.warn("frame t={}: {} image(s) dropped: {}", format_seconds(t), unreadable[i], load_errors[i]);
        out.dropped_images += unreadable[i];
        if (out.first_drop.empty()) out.first_drop = load_errors[i];
        if (fsets.images[0].empty()) {  // no image of the camera that hosts the map: no frame set
          ++out.dropped_frames;
          bar.update(i + 1, "dropped");
          continue;
        }
      }
      const FrameEstimate e = est.add_frame(fsets);
      if (e.valid) {
        out.traj.push_back({t, e.T_w_b});
        const double now = now_ms();
        if (last_out_ms >= 0) lat.add("pose_output_period", now - last_out_ms);
        last_out_ms = now;
        if (ro.mode == Mode::kRealtime)  // now_ms() is steady_clock time as well
          lat.add("pose_latency", now - std::chrono::duration<double, std::milli>(due.time_since_epoch()).count());
      }
      bar.update(i + 1, e.valid ? (e.tracked ? "tracking" : "imu") : "no pose");
    }
  } catch (const std::exception& ex) {
    // Recorded as a crash in status.json (the harness tables it), with the files written.
    out.crash = ex.what();
    log.error("estimator crashed: {}", out.crash);
  }
  out.keyframes = est.finish();
  if (out.crash.empty()) {
    try {
      out.points = est.take_points();
    } catch (const std::exception& ex) {  // the map is an extra: the run's own outputs stand
      log.warn("map export failed, points.ply is empty: {}", ex.what());
    }
  }
  out.status = est.status();
  bar.finish();
  return out;
}

void classify(const Replay& r, RunSummary* sum) {
  if (!r.crash.empty()) {
    sum->status = RunStatus::kCrashed;
    sum->message = r.crash;
  } else if (!r.status.initialised) {
    sum->status = RunStatus::kInitFailure;
    sum->message = r.status.message.empty() ? "never initialised" : r.status.message;
    if (r.frames > 0 && r.dropped_frames == r.frames) sum->message = "every frame set was dropped: " + r.first_drop;
  } else if (r.status.tracking_lost) {
    sum->status = RunStatus::kTrackingFailure;
    sum->message = r.status.message;
  } else {
    sum->status = RunStatus::kOk;
    sum->message = r.status.message;
  }
}

config::json seeds_json(const SeedCounters& c) {
  return {{"received", c.received}, {"unusable", c.unusable},       {"sent", c.sent},
          {"narrowed", c.narrowed}, {"created", c.created},         {"disagreeing", c.disagreeing},
          {"host_gone", c.host_gone}};
}

config::json priors_json(const PriorCounters& c) {
  return {{"pairs_submitted", c.pairs_submitted},   {"pairs_skipped", c.pairs_skipped},
          {"results", c.results},                   {"results_late", c.results_late},
          {"queue_dropped", c.queue_dropped},       {"received", c.priors_received},
          {"injected", c.injected},                 {"attached", c.attached},
          {"dropped_marginalised", c.dropped_marginalised}, {"dropped_not_metric", c.dropped_not_metric},
          {"rejected_outside", c.rejected_outside}, {"rejected_disagreeing", c.rejected_disagreeing},
          {"rejected_after_solve", c.rejected_after_solve}, {"start_priors", c.start_priors},
          {"seeds", seeds_json(c.seeds)}};
}

config::json status_json(const RunSummary& sum, const EstimatorStatus& st, const std::string& seq_name,
                         const std::string& config_name) {
  return {{"status", to_string(sum.status)},
          {"initialised", st.initialised},
          {"init_time_s", st.init_time_s ? config::json(*st.init_time_s) : config::json(nullptr)},
          {"tracking_lost", st.tracking_lost},
          {"lost_time_s", st.lost_time_s ? config::json(*st.lost_time_s) : config::json(nullptr)},
          {"frames_processed", sum.frames},
          {"sequence", seq_name},
          {"config", config_name},
          {"message", sum.message},
          {"poses", sum.poses},
          {"keyframes", sum.keyframes},
          {"tracking_failures", st.tracking_failures},
          {"imu_coasted_frames", st.coasted_frames},
          {"frozen_frames", st.frozen_frames},
          {"dropped_frames", sum.dropped_frames},
          {"dropped_images", sum.dropped_images},
          {"frames_tracked_while_window_busy", st.frames_tracked_while_window_busy},
          {"start", to_string(st.start)},
          {"nuc_fallback_frames", st.nuc_fallback_frames},
          {"frames_aligned_with_tir", st.frames_aligned_with_tir},
          {"marginalised_out_of_order", st.marginalised_out_of_order},
          {"priors", priors_json(st.priors)}};
}

config::json stats_json(const RunSummary& sum, const LatencyRegistry& lat, Mode mode) {
  config::json latency = config::json::object();
  const auto summaries = lat.summaries();
  // window_optimisation is the keyframe job after keyframe_preprocess (the pyramids of the cameras
  // tracking does not use); the window_* entries after it are its parts.
  for (const char* k : {"preprocess", "frontend_tracking", "window_optimisation", "async_matching", "pose_output_period",
                        "pose_latency", "frame_arrival_delay", "image_io", "keyframe_preprocess", "window_new_points",
                        "window_solve", "window_marginalisation", "window_optimisation_cpu", "immature_tracing",
                        "matcher_compute", "prior_injection_lag"}) {
    auto it = summaries.find(k);
    latency[k] = it == summaries.end() ? LatencySummary{}.to_json() : it->second.to_json();
  }
  return {{"latency", latency},
          {"fps", sum.fps},
          {"peak_rss_mb", peak_rss_mb()},
          {"wall_s", sum.wall_s},
          {"mode", mode == Mode::kBlocking ? "blocking" : "realtime"}};
}

}  // namespace

RunSummary run_sequence(const RunOptions& ro) {
  require(!ro.out_dir.empty(), "an output folder is required", {"", 0, "--out"});
  const std::string config_path = config::resolve_config(ro.config, ro.config_dir);
  const auto opts = config::load_file<EstimatorOptions>(config_path);
  const io::Dataset ds = io::Dataset::open(ro.sequence_dir);
  fs::create_directories(ro.out_dir);
  Logger log(ro.console_level);
  log.open_file((fs::path(ro.out_dir) / "log.txt").string(), LogLevel::kDebug);
  const std::string seq_name = ds.info().value("name", fs::path(ro.sequence_dir).filename().string());
  log.info("vti run: sequence {} config {} ({}) mode {}", seq_name, opts.name, config_path,
           ro.mode == Mode::kBlocking ? "blocking" : "realtime");
  const FrameIndex idx = index_frames(ds, opts.sensors.cameras, config_path);
  if (idx.shift_ns != 0)
    log.info("{} timeshift_cam_imu {:.2f} ms: frame sets and poses are at stamp + shift (IMU time)",
             opts.sensors.cameras[0], 1e-6 * static_cast<double>(idx.shift_ns));
  for (size_t c = 1; c < idx.partner_shift_ns.size(); ++c)
    if (idx.partner_shift_ns[c] != 0)
      log.warn("{}'s image content is {:.2f} ms off {}'s (timeshift_cam_imu); the estimator treats the frame set "
               "as one instant", opts.sensors.cameras[c], 1e-6 * static_cast<double>(idx.partner_shift_ns[c]),
               opts.sensors.cameras[0]);

  LatencyRegistry lat;
  const double wall0 = now_ms();
  const Replay r = replay(ds, idx, opts, ro, seq_name, log, lat);
  RunSummary sum;
  sum.frames = r.frames;
  sum.wall_s = (now_ms() - wall0) / 1000.0;
  sum.fps = sum.wall_s > 0 ? sum.frames / sum.wall_s : 0;
  sum.poses = static_cast<int>(r.traj.size());
  sum.keyframes = static_cast<int>(r.keyframes.size());
  sum.dropped_frames = r.dropped_frames;
  sum.dropped_images = r.dropped_images;
  classify(r, &sum);

  const fs::path out(ro.out_dir);
  io::write_tum((out / "trajectory.tum").string(), r.traj);
  io::write_tum((out / "keyframes.tum").string(), r.keyframes);
  io::write_map_points_ply((out / "points.ply").string(), r.points);
  config::write_json_file((out / "status.json").string(), status_json(sum, r.status, seq_name, opts.name));
  sum.stats = stats_json(sum, lat, ro.mode);
  config::write_json_file((out / "stats.json").string(), sum.stats);
  config::write_json_file((out / "config.json").string(), config::to_json(opts));
  fs::create_directories(out / "calibration");
  io::write_kalibr((out / "calibration" / "camchain-imucam.yaml").string(), (out / "calibration" / "imu.yaml").string(),
                   ds.calibration());
  log.info("finished: status {} frames {} poses {} keyframes {} wall {:.1f} s ({:.1f} fps)", to_string(sum.status), sum.frames,
           sum.poses, sum.keyframes, sum.wall_s, sum.fps);
  return sum;
}

}  // namespace vti::estimator
