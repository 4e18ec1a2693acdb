#pragma once
// Damaged copies of a sequence for fault-injection tests (`vti perturb`): the faults a real
// recording has (dropped frames, a silent camera, IMU gaps, spikes and NaN rows, bad stamps,
// corrupt images, a cut-off CSV, a clock offset between cameras). docs/reliability.md lists the
// outcome `vti run` promises for each.
#include <cstdint>
#include <string>
#include <vector>

namespace vti::sequences {

enum class FaultKind {
  kDropFrames,      ///< `count` frame sets (every camera's row) removed, every other frame
  kCameraSilent,    ///< camera `cam` has no rows for `seconds`
  kImuGap,          ///< no IMU rows for `seconds`
  kImuSpikes,       ///< `count` IMU rows at saturation values (every 10th row)
  kImuNan,          ///< one IMU row with a NaN accelerometer value
  kDuplicateStamp,  ///< one row of `stream` written twice
  kReorderStamps,   ///< two neighbouring rows of `stream` swapped
  kCorruptPng,      ///< 64 bytes in the middle of one image of `cam` overwritten
  kTruncatedPng,    ///< one image of `cam` cut to half its size
  kMissingPng,      ///< one image file of `cam` deleted (its row kept)
  kTruncatedCsv,    ///< `stream`'s data.csv cut in the middle of a row, the rest lost
  kWrongSize,       ///< one image of `cam` at half the resolution
  kClockOffset,     ///< camera `cam`'s stamps shifted by `ms`
};

struct FaultSpec {
  FaultKind kind = FaultKind::kDropFrames;
  std::string stream = "cam0";  ///< cam / stream parameter: "imu" or a camera label
  int count = 10;
  double seconds = 1.0;
  double ms = 5.0;
  double at = 0.5;  ///< where the damage starts, as a fraction of the stream (0..1)
};

/// Parses "<kind>[:key=value,...]" (e.g. "imu-gap:seconds=1"); unknown kinds or keys, or a key
/// the kind does not take, are a vti::Error naming the field.
FaultSpec parse_fault(const std::string& text);
/// The kind names in declaration order ("drop-frames", "camera-silent", ...).
std::vector<std::string> fault_kind_names();
std::string to_string(FaultKind kind);

/// What was damaged: the file, and the 1-based line of the first damaged row (0: none/whole file).
struct PerturbResult {
  std::string description;
  std::string file;
  int line = 0;
  int64_t t_ns = -1;  ///< stamp of the first damaged row or image, -1 if none
};

/// Copies `sequence_dir` to `out_dir` (which must not exist) and applies the fault. Unchanged
/// files are hard links to the original where the file system allows (copies otherwise); a
/// damaged file is always a new file, so the original is never modified. Writes
/// <out_dir>/perturbation.json with the spec and the result.
PerturbResult perturb(const std::string& sequence_dir, const std::string& out_dir, const FaultSpec& fault);

}  // namespace vti::sequences
