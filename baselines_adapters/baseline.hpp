#pragma once
// The adapter interface for external VIO systems. An adapter knows three things about
// one system: how to write a sequence in its native input layout and configuration format
// (export), which file it writes its trajectory to and in which frame/unit (import), and which
// sensor set-ups it supports. Starting the process, the timeout and the run folder are shared
// (run_baseline.hpp), so every adapter stays a thin, format-only file.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "core/geometry/calibration.hpp"
#include "core/io/trajectory.hpp"

namespace vti::io {
class Dataset;
}

namespace vti::baselines {

/// The sensor set-ups of the paper's tables.
enum class Setup { kStereoRgb, kStereoTir, kMonoRgb, kRgbTir };

/// "stereo-rgb" | "stereo-tir" | "mono-rgb" | "rgb-tir"; throws vti::Error otherwise.
Setup parse_setup(const std::string& name);
std::string setup_name(Setup s);
/// The table column group: "Stereo RGB", "Stereo TIR", "Mono RGB", "Cross-spectral".
std::string setup_group(Setup s);
/// Our camera labels in native order (native cam0, cam1): stereo-rgb cam0+cam1, stereo-tir
/// cam2+cam3, mono-rgb cam0, rgb-tir cam0+cam3 (the same RGB-TIR pair as our `cross` config).
std::vector<std::string> setup_cameras(Setup s);

/// How 14-bit TIR counts become the 8-bit images most systems read. One fixed linear window per
/// sequence (both TIR cameras share it), computed once from a histogram of sampled frames:
/// out = clamp(round(255 * (v - lo) / (hi - lo)), 0, 255). Never per frame, so brightness
/// constancy in the raw data is kept in the 8-bit data.
struct TirRescaleOptions {
  double low_percentile = 1.0;    ///< lo = this percentile of the sampled raw counts
  double high_percentile = 99.0;  ///< hi = this percentile
  int sample_frames = 50;         ///< frames per camera, evenly spaced over the sequence

  template <class V>
  void visit(V& v) {
    v.field("low_percentile", low_percentile, "percentile of sampled raw counts mapped to 0", 0.0, 50.0);
    v.field("high_percentile", high_percentile, "percentile of sampled raw counts mapped to 255", 50.0, 100.0);
    v.field("sample_frames", sample_frames, "frames per TIR camera sampled for the window (evenly spaced)", 1, 100000);
  }
};

/// What an export produced: placeholder values for the command template, and the stamps given
/// to the system (for status classification and for snapping float stamps back to ns).
struct ExportResult {
  std::map<std::string, std::string> vars;  ///< e.g. config, input, times, calib ... (absolute paths)
  std::vector<int64_t> frame_stamps;        ///< camera stamps written to the native input [ns]
  std::vector<std::string> notes;           ///< facts worth a line in the run log (e.g. TIR window)
};

struct ExportContext {
  const io::Dataset* dataset = nullptr;
  Setup setup = Setup::kStereoRgb;
  std::string work_dir;  ///< absolute; the adapter writes everything below it
  TirRescaleOptions tir;
  Logger* log = &Logger::silent();
};

class Adapter {
 public:
  virtual ~Adapter() = default;
  /// Registry key, e.g. "vins-fusion".
  virtual std::string name() const = 0;
  /// The label the tables print, e.g. "VINS-Fusion" (status.json "method").
  virtual std::string method() const = 0;
  virtual std::vector<Setup> setups() const = 0;
  bool supports(Setup s) const;
  /// Output file formats the importer understands; the first is the default.
  virtual std::vector<std::string> output_formats() const = 0;

  /// Writes the native input and configuration under ctx.work_dir.
  virtual ExportResult export_inputs(const ExportContext& ctx) const = 0;

  /// Reads the native trajectory file and returns body (IMU) poses in the system's world frame,
  /// stamps in ns as written (no snapping). `calib`/`setup` give the extrinsics for systems that
  /// write camera poses. Malformed rows are a vti::Error naming file and line, except that a
  /// last line cut short (the process died while writing) is dropped.
  virtual Trajectory import_trajectory(const std::string& path, const std::string& format,
                                       const Calibration& calib, Setup setup) const = 0;
};

}  // namespace vti::baselines
