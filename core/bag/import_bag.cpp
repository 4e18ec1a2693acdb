#include "core/bag/import_bag.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>

#include "core/bag/import_streams.hpp"
#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/io/asl.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"

namespace fs = std::filesystem;

namespace vti::bag {

namespace {

// read_kalibr fills defaults for our extension keys; which ones the file states decides what
// the import infers from the images (modality, bit depth) and the stamps (rate).
StatedKeys stated_keys(const std::string& camchain, const std::string& label) {
  const YAML::Node cam = YAML::LoadFile(camchain)[label];
  auto has = [&](const char* key) { return cam[key].IsDefined() && !cam[key].IsNull(); };
  return {has("modality"), has("bit_depth"), has("rate_hz")};
}

std::map<std::string, std::string> bag_topics(const rosbag::Bag& bag) {
  std::map<std::string, std::string> out;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) out[c->topic] = c->datatype;
  return out;
}

void require_topic(const std::map<std::string, std::string>& present, const std::string& topic, const std::string& stream,
                   const std::string& bag) {
  if (present.count(topic)) return;
  std::string list;
  for (const auto& [name, type] : present) list += (list.empty() ? "" : ", ") + name;
  throw Error("topic " + topic + " (" + stream + ") is not in the bag (it has: " + (list.empty() ? "none" : list) + ")",
              {bag});
}

void prepare_out_dir(const std::string& out) {
  if (fs::exists(out))
    require(fs::is_directory(out) && fs::is_empty(out), "output folder exists and is not empty", {out});
  fs::create_directories(fs::path(out) / "mav0");
}

rosbag::Bag open_bag(const std::string& path) {
  require(fs::is_regular_file(path), "bag file not found", {path});
  try {
    return rosbag::Bag(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw Error(std::string("cannot read the bag: ") + e.what(), {path});
  }
}

// The harness evaluates against mav0/lidar_gt/data.tum; an imported reference goes there.
void write_groundtruth(const Trajectory& poses, StreamSummary summary, const std::string& mav0, BagImportResult* result) {
  fs::create_directories(mav0 + "/lidar_gt");
  io::write_tum(mav0 + "/lidar_gt/data.tum", poses);
  result->streams.push_back(std::move(summary));
}

// A camchain that states every key for exactly the imported cameras is copied: re-writing it
// would round the inverted extrinsics in the last bit, and a round trip would not run the same.
void write_calibration(const BagImportRequest& req, size_t camchain_cameras, const Calibration& used) {
  bool complete = camchain_cameras == used.cameras.size();
  for (const auto& c : used.cameras) {
    const StatedKeys k = stated_keys(req.camchain, c.label);
    complete = complete && k.modality && k.bit_depth && k.rate_hz;
  }
  const fs::path dir = fs::path(req.out) / "calib";
  if (!complete) {
    io::write_kalibr((dir / "camchain-imucam.yaml").string(), (dir / "imu.yaml").string(), used);
    return;
  }
  fs::create_directories(dir);
  fs::copy_file(req.camchain, dir / "camchain-imucam.yaml");
  fs::copy_file(req.imu_yaml, dir / "imu.yaml");
}

void log_inferred(const CameraCalibration& c, const StatedKeys& stated, Logger& log) {
  if (!stated.modality)
    log.info("{}: modality {} inferred from the images (the camchain states none)", c.label,
             c.modality == Modality::kThermal ? "tir" : "rgb");
  if (!stated.bit_depth) log.info("{}: bit_depth {} assumed (the camchain states none)", c.label, c.bit_depth);
  if (!stated.rate_hz) log.info("{}: rate_hz {:.3f} measured from the stamps", c.label, c.rate_hz);
}

struct Sinks {
  std::map<std::string, std::unique_ptr<CameraSink>> cameras;  ///< by topic
  std::unique_ptr<ImuSink> imu;
  std::unique_ptr<PoseSink> gt;
};

// One pass over the mapped topics in bag order; each message goes to its stream's sink.
void read_messages(const BagImportRequest& req, const rosbag::Bag& bag, Sinks* sinks) {
  std::vector<std::string> wanted = {req.topics.imu0};
  for (const auto& [label, topic] : req.topics.cameras()) wanted.push_back(topic);
  if (!req.topics.groundtruth.empty()) wanted.push_back(req.topics.groundtruth);
  rosbag::View view(bag, rosbag::TopicQuery(wanted));
  ProgressBar bar("import-bag", view.size(), req.quiet);
  std::map<std::string, size_t> index;
  size_t done = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::string& topic = m.getTopic();
    const size_t i = index[topic]++;
    if (topic == req.topics.imu0) sinks->imu->add(m, i, req.bag);
    else if (sinks->cameras.count(topic)) sinks->cameras[topic]->add(m, i, req.bag);
    else sinks->gt->add(m, i, req.bag);
    bar.update(++done);
  }
  bar.finish();
}

void convert(const BagImportRequest& req, const rosbag::Bag& bag, Calibration* used, const Trajectory& tum_gt,
             Logger& log, BagImportResult* result) {
  const std::string mav0 = req.out + "/mav0";
  const auto cameras = req.topics.cameras();
  Sinks sinks;
  for (size_t i = 0; i < cameras.size(); ++i)
    sinks.cameras[cameras[i].second] = std::make_unique<CameraSink>(
        cameras[i].second, &used->cameras[i], stated_keys(req.camchain, cameras[i].first), mav0);
  sinks.imu = std::make_unique<ImuSink>(req.topics.imu0, req.options.max_imu_gap_s);
  sinks.gt = std::make_unique<PoseSink>(req.topics.groundtruth);
  read_messages(req, bag, &sinks);

  for (size_t i = 0; i < cameras.size(); ++i) {
    sinks.cameras[cameras[i].second]->finish(req.bag);
    result->streams.push_back(sinks.cameras[cameras[i].second]->summary());
    log_inferred(used->cameras[i], stated_keys(req.camchain, cameras[i].first), log);
  }
  const ImuSink& imu = *sinks.imu;
  require(imu.samples().size() >= 2, "topic " + req.topics.imu0 + " (imu0) has fewer than 2 messages", {req.bag});
  io::write_imu_csv(mav0 + "/imu0/data.csv", imu.samples());
  result->streams.push_back(imu.summary());
  if (!req.topics.groundtruth.empty()) {
    const PoseSink& gt = *sinks.gt;
    require(!gt.poses().empty(), "topic " + req.topics.groundtruth + " (groundtruth) has no messages", {req.bag});
    write_groundtruth(gt.poses(), gt.summary(), mav0, result);
  } else if (!tum_gt.empty()) {
    StreamSummary s{"groundtruth", "", "TUM file"};
    for (const auto& p : tum_gt) s.add(p.t_ns);
    write_groundtruth(tum_gt, s, mav0, result);
  }
}

}  // namespace

BagImportResult import_bag(const BagImportRequest& req, Logger& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const Calibration calib = io::read_kalibr(req.camchain, req.imu_yaml);
  Calibration used;
  used.imu = calib.imu;
  for (const auto& [label, topic] : req.topics.cameras()) {
    require(calib.has_camera(label), "no entry " + label + " for the topic " + topic + " that the topics file maps to it",
            {req.camchain, 0, label});
    used.cameras.push_back(calib.camera(label));
  }
  Trajectory tum_gt;  // read before any output, so that a bad file fails early
  if (!req.topics.groundtruth_tum.empty()) tum_gt = io::read_tum(req.topics.groundtruth_tum);

  const rosbag::Bag bag = open_bag(req.bag);
  const auto present = bag_topics(bag);
  for (const auto& [label, topic] : req.topics.cameras()) require_topic(present, topic, label, req.bag);
  require_topic(present, req.topics.imu0, "imu0", req.bag);
  if (!req.topics.groundtruth.empty()) require_topic(present, req.topics.groundtruth, "groundtruth", req.bag);

  prepare_out_dir(req.out);
  BagImportResult result;
  try {
    convert(req, bag, &used, tum_gt, log, &result);
    write_calibration(req, calib.cameras.size(), used);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(req.out, ec);  // a failed import leaves no half sequence behind
    throw;
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace vti::bag
