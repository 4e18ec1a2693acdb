// Parsing of "<kind>[:key=value,...]" fault specifications (perturb.hpp).
#include <cstdlib>
#include <map>
#include <set>

#include "core/common/error.hpp"
#include "sequences/perturb.hpp"

namespace vti::sequences {

namespace {

struct KindInfo {
  FaultKind kind;
  const char* name;
  std::set<std::string> keys;  ///< the parameters this kind takes
};

const std::vector<KindInfo>& kinds() {
  static const std::vector<KindInfo> k{
      {FaultKind::kDropFrames, "drop-frames", {"count", "at"}},
      {FaultKind::kCameraSilent, "camera-silent", {"cam", "seconds", "at"}},
      {FaultKind::kImuGap, "imu-gap", {"seconds", "at"}},
      {FaultKind::kImuSpikes, "imu-spikes", {"count", "at"}},
      {FaultKind::kImuNan, "imu-nan", {"at"}},
      {FaultKind::kDuplicateStamp, "duplicate-stamp", {"stream", "at"}},
      {FaultKind::kReorderStamps, "reorder-stamps", {"stream", "at"}},
      {FaultKind::kCorruptPng, "corrupt-png", {"cam", "at"}},
      {FaultKind::kTruncatedPng, "truncated-png", {"cam", "at"}},
      {FaultKind::kMissingPng, "missing-png", {"cam", "at"}},
      {FaultKind::kTruncatedCsv, "truncated-csv", {"stream", "at"}},
      {FaultKind::kWrongSize, "wrong-size", {"cam", "at"}},
      {FaultKind::kClockOffset, "clock-offset", {"cam", "ms"}},
  };
  return k;
}

double parse_number(const std::string& v, const std::string& key, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  require(!v.empty() && end == v.c_str() + v.size(), "'" + v + "' is not a number", {"--fault", 0, key});
  require(x >= lo && x <= hi, "'" + v + "' is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
          {"--fault", 0, key});
  return x;
}

bool valid_stream(const std::string& s) {
  if (s == "imu") return true;
  if (s.size() < 4 || s.compare(0, 3, "cam") != 0) return false;
  for (size_t i = 3; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

}  // namespace

std::vector<std::string> fault_kind_names() {
  std::vector<std::string> out;
  for (const auto& k : kinds()) out.push_back(k.name);
  return out;
}

std::string to_string(FaultKind kind) {
  for (const auto& k : kinds())
    if (k.kind == kind) return k.name;
  return "unknown";
}

FaultSpec parse_fault(const std::string& text) {
  const size_t colon = text.find(':');
  const std::string name = text.substr(0, colon);
  const KindInfo* info = nullptr;
  for (const auto& k : kinds())
    if (name == k.name) info = &k;
  if (!info) {
    std::string all;
    for (const auto& n : fault_kind_names()) all += (all.empty() ? "" : ", ") + n;
    throw Error("unknown fault kind '" + name + "' (one of: " + all + ")", {"--fault"});
  }
  FaultSpec f;
  f.kind = info->kind;
  // Defaults that differ by kind: the silent camera is the stereo partner, the cut-off CSV the IMU's.
  if (f.kind == FaultKind::kCameraSilent || f.kind == FaultKind::kClockOffset) f.stream = "cam1";
  if (f.kind == FaultKind::kTruncatedCsv || f.kind == FaultKind::kDuplicateStamp || f.kind == FaultKind::kReorderStamps)
    f.stream = "imu";
  if (f.kind == FaultKind::kImuSpikes) f.count = 5;
  if (colon == std::string::npos) return f;
  size_t start = colon + 1;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string kv = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t eq = kv.find('=');
    require(eq != std::string::npos, "expected key=value, got '" + kv + "'", {"--fault"});
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    require(info->keys.count(key) > 0, "fault '" + name + "' takes no parameter '" + key + "'", {"--fault", 0, key});
    if (key == "count") f.count = static_cast<int>(parse_number(value, key, 1, 1e6));
    else if (key == "seconds") f.seconds = parse_number(value, key, 1e-3, 1e6);
    else if (key == "ms") f.ms = parse_number(value, key, -1e6, 1e6);
    else if (key == "at") f.at = parse_number(value, key, 0, 1);
    else {
      require(valid_stream(value), "'" + value + "' is neither 'imu' nor a camera label (cam0, cam1, ...)",
              {"--fault", 0, key});
      require(key == "stream" || value != "imu", "parameter 'cam' needs a camera label, got 'imu'", {"--fault", 0, key});
      f.stream = value;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return f;
}

}  // namespace vti::sequences
