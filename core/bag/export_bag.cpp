#include "core/bag/export_bag.hpp"

#include <rosbag/bag.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <tuple>

#include "core/bag/bag_topics.hpp"
#include "core/bag/ros_messages.hpp"
#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/io/ros_topics.hpp"
#include "core/io/tum.hpp"

namespace fs = std::filesystem;

namespace vti::bag {

namespace {

/// One message to write: streams 0..n-1 cameras, n the IMU, n+1 ground truth.
struct Event {
  int64_t t_ns;
  size_t stream, index;
  bool operator<(const Event& o) const { return std::tie(t_ns, stream, index) < std::tie(o.t_ns, o.stream, o.index); }
};

struct CameraOut {
  std::string label, topic;
};

std::vector<CameraOut> camera_outputs(const io::Dataset& ds, const std::vector<std::string>& chosen) {
  std::vector<CameraOut> out;
  if (chosen.empty()) {
    for (const auto& label : ds.camera_labels()) out.push_back({label, io::camera_topic(label)});
    return out;
  }
  for (size_t i = 0; i < chosen.size(); ++i) {
    require(ds.calibration().has_camera(chosen[i]) && !ds.frames(chosen[i]).empty(),
            "the sequence has no camera '" + chosen[i] + "'", {ds.root(), 0, "--cameras"});
    out.push_back({chosen[i], io::camera_topic("cam" + std::to_string(i))});
  }
  return out;
}

void write_topics_file(const std::string& path, const std::vector<CameraOut>& cams, bool has_gt) {
  BagTopics t;
  std::string* slots[] = {&t.cam0, &t.cam1, &t.cam2, &t.cam3};
  for (const auto& c : cams) {
    const int i = c.label.size() == 4 ? c.label[3] - '0' : -1;
    require(i >= 0 && i < 4, "a topics file maps cam0..cam3 only, not " + c.label, {path});
    *slots[i] = c.topic;
  }
  t.imu0 = io::kImuTopic;
  if (has_gt) t.groundtruth = io::kGroundTruthTopic;
  write_bag_topics(path, t);
}

rosbag::compression::CompressionType ros_compression(BagCompression c) {
  switch (c) {
    case BagCompression::kLz4: return rosbag::compression::LZ4;
    case BagCompression::kBz2: return rosbag::compression::BZ2;
    case BagCompression::kNone: break;
  }
  return rosbag::compression::Uncompressed;
}

Trajectory reference_poses(const io::Dataset& ds) {
  // The reference the harness evaluates against; EuRoC-style folders have only the ASL file.
  if (const auto path = ds.lidar_gt_path()) return io::read_tum(*path);
  Trajectory gt;
  for (const auto& s : ds.groundtruth()) gt.push_back({s.t_ns, s.T_w_b});
  return gt;
}

std::vector<Event> events_in_time_order(const io::Dataset& ds, const std::vector<CameraOut>& cams, const Trajectory& gt) {
  std::vector<Event> events;
  for (size_t c = 0; c < cams.size(); ++c)
    for (size_t i = 0; i < ds.frames(cams[c].label).size(); ++i) events.push_back({ds.frames(cams[c].label)[i].t_ns, c, i});
  for (size_t i = 0; i < ds.imu().size(); ++i) events.push_back({ds.imu()[i].t_ns, cams.size(), i});
  for (size_t i = 0; i < gt.size(); ++i) events.push_back({gt[i].t_ns, cams.size() + 1, i});
  std::sort(events.begin(), events.end());
  return events;
}

rosbag::Bag open_for_writing(const BagExportRequest& req) {
  if (fs::path(req.out).has_parent_path()) fs::create_directories(fs::path(req.out).parent_path());
  rosbag::Bag bag;
  try {
    bag.open(req.out, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw Error(std::string("cannot write the bag: ") + e.what(), {req.out});
  }
  bag.setCompression(ros_compression(req.compression));
  return bag;
}

}  // namespace

BagCompression parse_bag_compression(const std::string& name) {
  if (name == "none") return BagCompression::kNone;
  if (name == "lz4") return BagCompression::kLz4;
  if (name == "bz2") return BagCompression::kBz2;
  throw Error("unknown bag compression '" + name + "' (none, lz4, bz2)", {"", 0, "--compression"});
}

BagExportResult export_bag(const BagExportRequest& req) {
  const auto t0 = std::chrono::steady_clock::now();
  const io::Dataset ds = io::Dataset::open(
      req.sequence, {req.skip_missing_images ? io::MissingImages::kDrop : io::MissingImages::kError, true});
  const auto cams = camera_outputs(ds, req.cameras);
  const Trajectory gt = reference_poses(ds);
  const std::vector<Event> events = events_in_time_order(ds, cams, gt);

  BagExportResult result;
  for (const auto& c : cams) result.streams.push_back({c.label, c.topic, kImageType});
  result.streams.push_back({"imu0", io::kImuTopic, kImuType});
  result.streams.push_back({"groundtruth", io::kGroundTruthTopic, kPoseStampedType});
  rosbag::Bag bag = open_for_writing(req);
  ProgressBar bar("export-bag", events.size(), req.quiet);
  for (size_t k = 0; k < events.size(); ++k) {
    const Event& e = events[k];
    StreamSummary& s = result.streams[e.stream];
    // A bag's index holds no time before ros::TIME_MIN (1 ns); stamp 0 cannot be stored.
    require(e.t_ns > 0, s.stream + ": stamp " + std::to_string(e.t_ns) + " ns; a bag needs positive stamps", {req.sequence});
    const ros::Time t = ros_time(e.t_ns, s.stream);
    const auto seq = static_cast<uint32_t>(e.index);
    if (e.stream < cams.size()) {
      const std::string& label = cams[e.stream].label;
      bag.write(s.topic, t, image_msg(ds.read_frame(label, e.index), e.t_ns, label, seq));
    } else if (e.stream == cams.size()) {
      bag.write(s.topic, t, imu_msg(ds.imu()[e.index], "imu0", seq));
    } else {
      bag.write(s.topic, t, pose_msg(gt[e.index], "world", seq));
    }
    s.add(e.t_ns);
    bar.update(k + 1);
  }
  bag.close();
  bar.finish();
  if (gt.empty()) result.streams.pop_back();
  if (!req.topics_out.empty()) write_topics_file(req.topics_out, cams, !gt.empty());
  result.bytes = fs::file_size(req.out);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace vti::bag
