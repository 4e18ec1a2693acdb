#pragma once
// The native-input pieces most systems share: an EuRoC/ASL folder with the set-up's cameras
// renamed to native cam0/cam1, images linked rather than copied (TIR rescaled to 8 bits, which
// has to be written), and the IMU stream.
#include <optional>
#include <string>
#include <vector>

#include "baselines_adapters/baseline.hpp"
#include "baselines_adapters/common/tir_rescale.hpp"
#include "core/io/types.hpp"

namespace vti::baselines {

/// Stamps present in every camera of `labels` (a stereo system needs both images of a pair;
/// a TIR frame lost to a NUC has no row, so its pair is left out).
std::vector<int64_t> common_stamps(const io::Dataset& ds, const std::vector<std::string>& labels);

/// True if the camera's images are raw TIR counts that need the 8-bit window.
bool needs_tir_rescale(const CameraCalibration& cam);

/// The set-up's TIR window (nullopt when no camera needs one), computed once; adds a note.
std::optional<TirWindow> tir_window_for(const ExportContext& ctx, ExportResult* result);

/// Symlink `dst` -> absolute `src`; a hard link, then a copy, where symlinks are refused.
void link_or_copy(const std::string& src, const std::string& dst);

/// Writes `<data_dir>/<ns>.png` for each stamp of camera `label`: linked for 8-bit images,
/// rescaled and written for TIR (when `window` is given).
void export_images(const io::Dataset& ds, const std::string& label, const std::vector<int64_t>& stamps,
                   const std::string& data_dir, const std::optional<TirWindow>& window);

struct AslExport {
  std::string root;  ///< folder holding mav0/
  std::string mav0;
  std::vector<int64_t> stamps;
};

/// <root>/mav0/cam<i>/{data/<ns>.png, data.csv, sensor.yaml} for native camera i = the set-up's
/// i-th camera, and <root>/mav0/imu0/data.csv (linked to the sequence's file).
AslExport export_asl(const ExportContext& ctx, const std::string& root, const std::optional<TirWindow>& window);
/// What most adapters start with: the set-up's TIR window (noted in `result`), then the ASL
/// folder under ctx.work_dir.
AslExport export_setup_asl(const ExportContext& ctx, ExportResult* result);

/// The IMU stream with a sample linearly interpolated at every stamp in `stamps` that has none
/// (DM-VIO requires an IMU sample at each image time). Stamps outside the IMU span are skipped.
std::vector<ImuSample> imu_with_samples_at(const std::vector<ImuSample>& imu, const std::vector<int64_t>& stamps);

}  // namespace vti::baselines
