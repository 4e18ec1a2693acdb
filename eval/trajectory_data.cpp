#include "eval/trajectory_data.hpp"

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/time.hpp"
#include "core/io/asl.hpp"
#include "core/io/tum.hpp"

namespace vti::eval {

std::vector<Vec3> TrajectoryData::positions() const {
  std::vector<Vec3> out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back(p.t);
  return out;
}

TrajectoryData TrajectoryData::subset(const std::vector<size_t>& ids) const {
  TrajectoryData out;
  out.path = path;
  out.format = format;
  out.t_ns.reserve(ids.size());
  out.t_s.reserve(ids.size());
  out.poses.reserve(ids.size());
  for (size_t i : ids) {
    out.t_ns.push_back(t_ns.at(i));
    out.t_s.push_back(t_s.at(i));
    out.poses.push_back(poses.at(i));
  }
  return out;
}

static TrajectoryData from_trajectory(const Trajectory& traj, const std::string& path, const std::string& format) {
  TrajectoryData d;
  d.path = path;
  d.format = format;
  d.t_ns.reserve(traj.size());
  d.t_s.reserve(traj.size());
  d.poses.reserve(traj.size());
  for (const auto& sp : traj) {
    d.t_ns.push_back(sp.t_ns);
    if (format == "asl") {
      d.t_s.push_back(static_cast<double>(sp.t_ns) / 1e9);
    } else {
      d.t_s.push_back(std::strtod(format_seconds(sp.t_ns).c_str(), nullptr));
    }
    d.poses.push_back({sp.T_w_b.rotation(), sp.T_w_b.translation()});
  }
  return d;
}

TrajectoryData from_tum_trajectory(const Trajectory& traj, const std::string& path) {
  return from_trajectory(traj, path, "tum");
}

TrajectoryData from_asl_trajectory(const Trajectory& traj, const std::string& path) {
  return from_trajectory(traj, path, "asl");
}

Trajectory to_trajectory(const TrajectoryData& data) {
  Trajectory out;
  out.reserve(data.size());
  for (size_t i = 0; i < data.size(); ++i) out.push_back({data.t_ns[i], SE3(data.poses[i].R, data.poses[i].t)});
  return out;
}

std::string detect_trajectory_format(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), "cannot open trajectory file", {path});
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    // ASL rows are comma-separated with an integer nanosecond stamp; TUM rows are
    // space-separated with a decimal-seconds stamp.
    const auto comma = line.find(',');
    if (comma != std::string::npos) {
      std::string stamp = line.substr(first, comma - first);
      while (!stamp.empty() && std::isspace(static_cast<unsigned char>(stamp.back()))) stamp.pop_back();
      bool digits = !stamp.empty();
      for (char c : stamp) digits = digits && std::isdigit(static_cast<unsigned char>(c));
      if (digits && stamp.size() >= 10) return "asl";
    }
    break;
  }
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".csv") return "asl";
  return "tum";
}

/// Line numbers of the data rows of a TUM file (the reader's rule: blank and '#' lines skipped).
static std::vector<int> tum_data_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<int> lines;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    lines.push_back(line_no);
  }
  return lines;
}

TrajectoryData load_trajectory(const std::string& path, const LoadOptions& options,
                               std::vector<std::string>* warnings) {
  require(std::filesystem::is_regular_file(path), "trajectory file does not exist", {path});
  const std::string format = detect_trajectory_format(path);
  if (format == "asl") {
    const auto states = io::read_asl_groundtruth(path);
    Trajectory traj;
    traj.reserve(states.size());
    for (const auto& s : states) traj.push_back({s.t_ns, s.T_w_b});
    require(!traj.empty(), "trajectory file holds no poses", {path});
    return from_asl_trajectory(traj, path);
  }
  if (!options.allow_duplicate_stamps) return from_tum_trajectory(io::read_tum(path), path);
  io::TumReadOptions ro;
  ro.require_sorted = false;
  const Trajectory traj = io::read_tum(path, ro);
  std::vector<int> lines;
  for (size_t i = 1; i < traj.size(); ++i) {
    if (traj[i].t_ns > traj[i - 1].t_ns) continue;
    if (lines.empty()) lines = tum_data_lines(path);
    const int line = i < lines.size() ? lines[i] : 0;
    if (traj[i].t_ns < traj[i - 1].t_ns)
      throw Error("timestamp " + format_seconds(traj[i].t_ns) + " is earlier than the previous row",
                  {path, line, "timestamp"});
    if (warnings)
      warnings->push_back(path + ":" + std::to_string(line) + ": duplicate timestamp " + format_seconds(traj[i].t_ns) +
                          " kept (the nearest-stamp search takes the first, as evo does)");
  }
  return from_tum_trajectory(traj, path);
}

}  // namespace vti::eval
