#include "baselines_adapters/common/asl_export.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/common/error.hpp"
#include "core/io/asl.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"

namespace fs = std::filesystem;

namespace vti::baselines {

std::vector<int64_t> common_stamps(const io::Dataset& ds, const std::vector<std::string>& labels) {
  require(!labels.empty(), "no cameras selected");
  std::vector<int64_t> out;
  for (const auto& r : ds.frames(labels[0])) out.push_back(r.t_ns);
  for (size_t k = 1; k < labels.size(); ++k) {
    std::vector<int64_t> other;
    for (const auto& r : ds.frames(labels[k])) other.push_back(r.t_ns);
    std::vector<int64_t> both;
    std::set_intersection(out.begin(), out.end(), other.begin(), other.end(), std::back_inserter(both));
    out.swap(both);
  }
  return out;
}

bool needs_tir_rescale(const CameraCalibration& cam) { return cam.modality == Modality::kThermal || cam.bit_depth > 8; }

std::optional<TirWindow> tir_window_for(const ExportContext& ctx, ExportResult* result) {
  std::vector<std::string> tir;
  for (const auto& label : setup_cameras(ctx.setup))
    if (needs_tir_rescale(ctx.dataset->calibration().camera(label))) tir.push_back(label);
  if (tir.empty()) return std::nullopt;
  TirWindow w = compute_tir_window(*ctx.dataset, tir, ctx.tir);
  std::string cams;
  for (const auto& l : tir) cams += (cams.empty() ? "" : "+") + l;
  const std::string note = "TIR 16->8 bit: fixed window [" + std::to_string(w.lo) + ", " + std::to_string(w.hi) +
                           "] counts (percentiles " + std::to_string(ctx.tir.low_percentile) + "/" +
                           std::to_string(ctx.tir.high_percentile) + " of " + std::to_string(w.frames_sampled) +
                           " sampled frames of " + cams + ")";
  if (result) result->notes.push_back(note);
  ctx.log->info("{}", note);
  return w;
}

void link_or_copy(const std::string& src, const std::string& dst) {
  std::error_code ec;
  fs::remove(dst, ec);
  const fs::path abs = fs::absolute(src);
  fs::create_symlink(abs, dst, ec);
  if (!ec) return;
  fs::create_hard_link(abs, dst, ec);
  if (!ec) return;
  fs::copy_file(abs, dst, fs::copy_options::overwrite_existing, ec);
  require(!ec, "cannot link or copy " + abs.string() + ": " + ec.message(), {dst});
}

void export_images(const io::Dataset& ds, const std::string& label, const std::vector<int64_t>& stamps,
                   const std::string& data_dir, const std::optional<TirWindow>& window) {
  fs::create_directories(data_dir);
  std::map<int64_t, std::string> by_stamp;
  for (const auto& r : ds.frames(label)) by_stamp[r.t_ns] = r.path;
  const bool rescale = window.has_value() && needs_tir_rescale(ds.calibration().camera(label));
  for (const int64_t t : stamps) {
    auto it = by_stamp.find(t);
    require(it != by_stamp.end(), "camera has no frame at " + std::to_string(t), {ds.root(), 0, label});
    const std::string dst = (fs::path(data_dir) / (std::to_string(t) + ".png")).string();
    if (rescale) {
      io::write_png(dst, rescale_tir(io::read_image(it->second), *window));
    } else {
      link_or_copy(it->second, dst);
    }
  }
}

AslExport export_asl(const ExportContext& ctx, const std::string& root, const std::optional<TirWindow>& window) {
  const io::Dataset& ds = *ctx.dataset;
  const auto labels = setup_cameras(ctx.setup);
  AslExport out;
  out.root = root;
  out.mav0 = (fs::path(root) / "mav0").string();
  out.stamps = common_stamps(ds, labels);
  require(!out.stamps.empty(), "the set-up's cameras share no frame stamp", {ds.root()});
  for (size_t i = 0; i < labels.size(); ++i) {
    const std::string cam_dir = (fs::path(out.mav0) / ("cam" + std::to_string(i))).string();
    export_images(ds, labels[i], out.stamps, cam_dir + "/data", window);
    std::vector<ImageRecord> records;
    for (const int64_t t : out.stamps) records.push_back({t, std::to_string(t) + ".png"});
    io::write_camera_csv(cam_dir + "/data.csv", records);
    CameraCalibration cam = ds.calibration().camera(labels[i]);
    if (window && needs_tir_rescale(cam)) cam.bit_depth = 8;  // what the exported images hold
    io::write_asl_camera_yaml(cam_dir + "/sensor.yaml", cam);
  }
  const std::string imu_dir = (fs::path(out.mav0) / "imu0").string();
  fs::create_directories(imu_dir);
  const std::string src_imu = (fs::path(ds.root()) / "mav0" / "imu0" / "data.csv").string();
  if (fs::exists(src_imu))
    link_or_copy(src_imu, imu_dir + "/data.csv");
  else
    io::write_imu_csv(imu_dir + "/data.csv", ds.imu());
  return out;
}

std::vector<ImuSample> imu_with_samples_at(const std::vector<ImuSample>& imu, const std::vector<int64_t>& stamps) {
  std::vector<ImuSample> out = imu;
  for (const int64_t t : stamps) {
    auto hi = std::lower_bound(imu.begin(), imu.end(), t, [](const ImuSample& s, int64_t v) { return s.t_ns < v; });
    if (hi == imu.end() || hi == imu.begin()) {
      if (hi != imu.end() && hi->t_ns == t) continue;  // exact first sample
      continue;                                         // outside the IMU span
    }
    if (hi->t_ns == t) continue;
    const auto lo = hi - 1;
    const double a = static_cast<double>(t - lo->t_ns) / static_cast<double>(hi->t_ns - lo->t_ns);
    ImuSample s;
    s.t_ns = t;
    s.gyro = (1.0 - a) * lo->gyro + a * hi->gyro;
    s.accel = (1.0 - a) * lo->accel + a * hi->accel;
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const ImuSample& x, const ImuSample& y) { return x.t_ns < y.t_ns; });
  return out;
}

AslExport export_setup_asl(const ExportContext& ctx, ExportResult* result) {
  return export_asl(ctx, ctx.work_dir, tir_window_for(ctx, result));
}

}  // namespace vti::baselines
