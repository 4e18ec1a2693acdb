#pragma once
// EuRoC/ASL CSV files. Every reader validates: column count per row, finite numbers, strictly
// increasing timestamps; errors name the file, the line and the column.
#include <string>
#include <vector>

#include "core/io/types.hpp"

namespace vti::io {

/// cam*/data.csv: "#timestamp [ns],filename"; paths are joined with the folder's data/.
std::vector<ImageRecord> read_camera_csv(const std::string& csv_path);
void write_camera_csv(const std::string& csv_path, const std::vector<ImageRecord>& records);

/// imu0/data.csv: timestamp, w_RS_S_x/y/z, a_RS_S_x/y/z.
std::vector<ImuSample> read_imu_csv(const std::string& csv_path);
void write_imu_csv(const std::string& csv_path, const std::vector<ImuSample>& samples);

/// state_groundtruth_estimate0/data.csv: timestamp, p xyz, q wxyz, v xyz, bw xyz, ba xyz
/// (the last 9 columns optional on read).
std::vector<GroundTruthState> read_asl_groundtruth(const std::string& csv_path);
void write_asl_groundtruth(const std::string& csv_path, const std::vector<GroundTruthState>& states);

/// cam*/exposure.csv: timestamp [ns], exposure_us, gain (exposure > 0, gain > 0).
std::vector<ExposureRecord> read_exposure_csv(const std::string& csv_path);
void write_exposure_csv(const std::string& csv_path, const std::vector<ExposureRecord>& records);

/// cam2|3/nuc.csv: start [ns], end [ns]; start <= end, events ordered and not overlapping.
std::vector<NucEvent> read_nuc_csv(const std::string& csv_path);
void write_nuc_csv(const std::string& csv_path, const std::vector<NucEvent>& events);

/// cam2|3/frozen.csv: one timestamp [ns] per row, strictly increasing (ground truth only).
std::vector<int64_t> read_stamp_csv(const std::string& csv_path);
void write_stamp_csv(const std::string& csv_path, const std::vector<int64_t>& stamps, const std::string& header);

}  // namespace vti::io
