#include "core/bag/bag_topics.hpp"

#include <filesystem>

#include "core/common/error.hpp"
#include "core/config/config.hpp"

namespace fs = std::filesystem;

namespace vti::bag {

std::vector<std::pair<std::string, std::string>> BagTopics::cameras() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [label, topic] : {std::pair<const char*, const std::string&>{"cam0", cam0}, {"cam1", cam1},
                                     {"cam2", cam2}, {"cam3", cam3}})
    if (!topic.empty()) out.emplace_back(label, topic);
  return out;
}

BagTopics read_bag_topics(const std::string& path) {
  BagTopics t;
  config::apply_json(t, config::read_json_file(path), path);
  require(!t.cameras().empty(), "no camera topic (cam0..cam3)", {path, 0, "cam0"});
  require(!t.imu0.empty(), "the IMU topic is required", {path, 0, "imu0"});
  require(t.groundtruth.empty() || t.groundtruth_tum.empty(), "give either a ground-truth topic or a TUM file, not both",
          {path, 0, "groundtruth_tum"});
  std::vector<std::string> seen = {t.imu0};
  for (const auto& [label, topic] : t.cameras()) {
    for (const auto& s : seen) require(s != topic, "topic " + topic + " is given twice", {path, 0, label});
    seen.push_back(topic);
  }
  if (!t.groundtruth_tum.empty() && fs::path(t.groundtruth_tum).is_relative())
    t.groundtruth_tum = (fs::path(path).parent_path() / t.groundtruth_tum).string();
  return t;
}

void write_bag_topics(const std::string& path, const BagTopics& topics) {
  config::write_json_file(path, config::to_json(topics));
}

}  // namespace vti::bag
