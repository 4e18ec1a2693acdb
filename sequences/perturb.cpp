// Applies one fault to a copy of a sequence (perturb.hpp). CSV files are edited as text, so
// everything but the damaged rows keeps its bytes.
#include "sequences/perturb.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/common/error.hpp"
#include "core/io/image_io.hpp"

namespace fs = std::filesystem;

namespace vti::sequences {

namespace {

/// A data.csv as lines: the leading comment/blank lines, then one string per data row.
struct CsvText {
  std::string path;
  std::vector<std::string> head, rows;
  int line_of(size_t row) const { return static_cast<int>(head.size() + row + 1); }
};

CsvText read_csv_text(const std::string& path) {
  require(fs::is_regular_file(path), "file not found", {path});
  std::ifstream in(path);
  CsvText c;
  c.path = path;
  std::string line;
  while (std::getline(in, line)) {
    const bool data = !line.empty() && line[0] != '#';
    if (!data && c.rows.empty()) c.head.push_back(line);
    else if (data) c.rows.push_back(line);
  }
  require(!c.rows.empty(), "no data rows to damage", {path});
  return c;
}

/// Replaces the file (never writing through a hard link into the original).
void replace_file(const std::string& path, const std::string& bytes) {
  fs::remove(path);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  require(out.good(), "cannot open file for writing", {path});
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  require(out.good(), "write failed", {path});
}

void write_csv_text(const CsvText& c) {
  std::string s;
  for (const auto& l : c.head) s += l + "\n";
  for (const auto& l : c.rows) s += l + "\n";
  replace_file(c.path, s);
}

std::vector<std::string> split(const std::string& row) {
  std::vector<std::string> f;
  std::stringstream ss(row);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

std::string join(const std::vector<std::string>& f) {
  std::string s;
  for (size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + f[i];
  return s;
}

int64_t stamp(const CsvText& c, size_t row) {
  try {
    return std::stoll(split(c.rows[row]).at(0));
  } catch (const std::exception&) {
    throw Error("row has no integer timestamp", {c.path, c.line_of(row), "timestamp"});
  }
}

size_t row_at(const CsvText& c, double at) {
  return std::min(c.rows.size() - 1, static_cast<size_t>(at * static_cast<double>(c.rows.size() - 1)));
}

struct Paths {
  fs::path mav0;
  std::string csv(const std::string& stream) const {
    return (mav0 / (stream == "imu" ? "imu0" : stream) / "data.csv").string();
  }
  std::string image(const std::string& cam, const CsvText& c, size_t row) const {
    const auto f = split(c.rows[row]);
    require(f.size() >= 2, "camera row has no filename", {c.path, c.line_of(row), "filename"});
    return (mav0 / cam / "data" / f[1]).string();
  }
};

void copy_tree(const fs::path& from, const fs::path& to) {
  for (const auto& e : fs::recursive_directory_iterator(from)) {
    const fs::path dst = to / fs::relative(e.path(), from);
    if (e.is_directory()) {
      fs::create_directories(dst);
    } else if (e.is_regular_file()) {
      std::error_code ec;
      fs::create_hard_link(e.path(), dst, ec);
      if (ec) fs::copy_file(e.path(), dst);
    }
  }
}

// Rows whose stamp lies in [t0, t1) removed; returns how many.
int remove_window(CsvText* c, int64_t t0, int64_t t1, PerturbResult* r) {
  std::vector<std::string> kept;
  int removed = 0;
  for (size_t i = 0; i < c->rows.size(); ++i) {
    const int64_t t = stamp(*c, i);
    if (t >= t0 && t < t1) {
      if (removed++ == 0) {
        r->line = c->line_of(i);
        r->t_ns = t;
      }
    } else {
      kept.push_back(c->rows[i]);
    }
  }
  c->rows = std::move(kept);
  return removed;
}

PerturbResult drop_frames(const Paths& p, const FaultSpec& f) {
  // A driver that drops a frame set drops it for every (hardware-triggered) camera.
  const CsvText master = read_csv_text(p.csv("cam0"));
  std::vector<int64_t> gone;
  for (size_t i = row_at(master, f.at); i < master.rows.size() && static_cast<int>(gone.size()) < f.count; i += 2)
    gone.push_back(stamp(master, i));
  require(!gone.empty(), "no frames to drop", {master.path});
  PerturbResult r;
  r.file = master.path;
  r.t_ns = gone.front();
  for (const auto& e : fs::directory_iterator(p.mav0)) {
    const std::string label = e.path().filename().string();
    if (label.rfind("cam", 0) != 0 || !fs::is_regular_file(e.path() / "data.csv")) continue;
    CsvText c = read_csv_text((e.path() / "data.csv").string());
    std::vector<std::string> kept;
    for (size_t i = 0; i < c.rows.size(); ++i)
      if (!std::binary_search(gone.begin(), gone.end(), stamp(c, i))) kept.push_back(c.rows[i]);
    c.rows = std::move(kept);
    write_csv_text(c);
  }
  r.description = std::to_string(gone.size()) + " frame sets dropped from t=" + std::to_string(gone.front()) + " ns";
  return r;
}

PerturbResult stream_window(const Paths& p, const FaultSpec& f, const std::string& stream) {
  CsvText c = read_csv_text(p.csv(stream));
  const int64_t t0 = stamp(c, row_at(c, f.at));
  PerturbResult r;
  r.file = c.path;
  const int n = remove_window(&c, t0, t0 + static_cast<int64_t>(std::llround(f.seconds * 1e9)), &r);
  write_csv_text(c);
  r.description = std::to_string(n) + " rows of " + stream + " removed (" + std::to_string(f.seconds) + " s)";
  return r;
}

PerturbResult imu_rows(const Paths& p, const FaultSpec& f) {
  CsvText c = read_csv_text(p.csv("imu"));
  const size_t i0 = row_at(c, f.at);
  PerturbResult r{"", c.path, c.line_of(i0), stamp(c, i0)};
  if (f.kind == FaultKind::kImuNan) {
    auto fields = split(c.rows[i0]);
    require(fields.size() >= 7, "IMU row has fewer than 7 columns", {c.path, c.line_of(i0)});
    fields[4] = "nan";
    c.rows[i0] = join(fields);
    r.description = "a_RS_S_x = nan";
  } else {
    // Saturation of a typical MEMS IMU: +-2000 deg/s (35 rad/s) and +-16 g.
    int n = 0;
    for (size_t i = i0; i < c.rows.size() && n < f.count; i += 10, ++n) {
      auto fields = split(c.rows[i]);
      const double sign = n % 2 ? -1.0 : 1.0;
      for (int k = 1; k <= 3; ++k) fields[k] = std::to_string(sign * 35.0);
      for (int k = 4; k <= 6; ++k) fields[k] = std::to_string(sign * 16 * 9.81);
      c.rows[i] = join(fields);
    }
    r.description = std::to_string(n) + " IMU rows at saturation (every 10th row)";
  }
  write_csv_text(c);
  return r;
}

PerturbResult stamp_order(const Paths& p, const FaultSpec& f) {
  CsvText c = read_csv_text(p.csv(f.stream));
  require(c.rows.size() >= 2, "needs two rows", {c.path});
  const size_t i = std::min(row_at(c, f.at), c.rows.size() - 2);
  PerturbResult r;
  r.file = c.path;
  r.line = c.line_of(i + 1);  // the row a reader first finds out of order
  r.t_ns = stamp(c, i);
  if (f.kind == FaultKind::kDuplicateStamp) {
    c.rows.insert(c.rows.begin() + static_cast<std::ptrdiff_t>(i) + 1, c.rows[i]);
    r.description = "row " + std::to_string(r.line - 1) + " written twice";
  } else {
    std::swap(c.rows[i], c.rows[i + 1]);
    r.description = "rows " + std::to_string(r.line - 1) + " and " + std::to_string(r.line) + " swapped";
  }
  write_csv_text(c);
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

PerturbResult image_fault(const Paths& p, const FaultSpec& f) {
  const CsvText c = read_csv_text(p.csv(f.stream));
  const size_t i = row_at(c, f.at);
  PerturbResult r;
  r.file = p.image(f.stream, c, i);
  r.t_ns = stamp(c, i);
  std::string bytes = slurp(r.file);
  require(bytes.size() > 256, "image file too small to damage", {r.file});
  if (f.kind == FaultKind::kCorruptPng) {
    for (size_t k = 0; k < 64; ++k) bytes[bytes.size() / 2 + k] = static_cast<char>(0xa5 ^ (k * 37));
    replace_file(r.file, bytes);
    r.description = "64 bytes overwritten in the middle";
  } else if (f.kind == FaultKind::kTruncatedPng) {
    replace_file(r.file, bytes.substr(0, bytes.size() / 2));
    r.description = "cut to " + std::to_string(bytes.size() / 2) + " of " + std::to_string(bytes.size()) + " bytes";
  } else if (f.kind == FaultKind::kMissingPng) {
    fs::remove(r.file);
    r.description = "file deleted";
  } else {
    const cv::Mat m = cv::imdecode(std::vector<unsigned char>(bytes.begin(), bytes.end()), cv::IMREAD_UNCHANGED);
    require(!m.empty(), "cannot decode the image to resize", {r.file});
    cv::Mat half;
    cv::resize(m, half, cv::Size(m.cols / 2, m.rows / 2), 0, 0, cv::INTER_AREA);
    fs::remove(r.file);
    io::write_png(r.file, half);
    r.description = "written at " + std::to_string(half.cols) + "x" + std::to_string(half.rows);
  }
  return r;
}

PerturbResult truncate_csv(const Paths& p, const FaultSpec& f) {
  CsvText c = read_csv_text(p.csv(f.stream));
  const size_t i = row_at(c, f.at);
  PerturbResult r{"", c.path, c.line_of(i), stamp(c, i)};
  // A recorder killed mid-write: half of this row, no newline, nothing after it.
  std::string s;
  for (const auto& l : c.head) s += l + "\n";
  for (size_t k = 0; k < i; ++k) s += c.rows[k] + "\n";
  s += c.rows[i].substr(0, c.rows[i].size() / 2);
  replace_file(c.path, s);
  r.description = "cut in the middle of row " + std::to_string(r.line);
  return r;
}

PerturbResult clock_offset(const Paths& p, const FaultSpec& f) {
  CsvText c = read_csv_text(p.csv(f.stream));
  const auto dt = static_cast<int64_t>(std::llround(f.ms * 1e6));
  for (size_t i = 0; i < c.rows.size(); ++i) {
    auto fields = split(c.rows[i]);
    fields[0] = std::to_string(stamp(c, i) + dt);
    c.rows[i] = join(fields);
  }
  write_csv_text(c);
  PerturbResult r{"", c.path, 0, stamp(c, 0)};  // every row: the whole file is the damage
  r.description = "every stamp shifted by " + std::to_string(dt) + " ns";
  return r;
}

PerturbResult apply(const Paths& p, const FaultSpec& f) {
  switch (f.kind) {
    case FaultKind::kDropFrames: return drop_frames(p, f);
    case FaultKind::kCameraSilent: return stream_window(p, f, f.stream);
    case FaultKind::kImuGap: return stream_window(p, f, "imu");
    case FaultKind::kImuSpikes:
    case FaultKind::kImuNan: return imu_rows(p, f);
    case FaultKind::kDuplicateStamp:
    case FaultKind::kReorderStamps: return stamp_order(p, f);
    case FaultKind::kCorruptPng:
    case FaultKind::kTruncatedPng:
    case FaultKind::kMissingPng:
    case FaultKind::kWrongSize: return image_fault(p, f);
    case FaultKind::kTruncatedCsv: return truncate_csv(p, f);
    case FaultKind::kClockOffset: return clock_offset(p, f);
  }
  throw Error("unhandled fault kind");
}

}  // namespace

PerturbResult perturb(const std::string& sequence_dir, const std::string& out_dir, const FaultSpec& fault) {
  require(fs::is_directory(fs::path(sequence_dir) / "mav0"), "not a sequence folder (no mav0/)", {sequence_dir});
  require(!fs::exists(out_dir), "output folder exists already", {out_dir, 0, "--out"});
  require(fs::weakly_canonical(sequence_dir) != fs::weakly_canonical(out_dir), "output is the input", {out_dir});
  fs::create_directories(out_dir);
  copy_tree(sequence_dir, out_dir);
  const Paths p{fs::path(out_dir) / "mav0"};
  if (fault.stream != "imu")
    require(fs::is_directory(p.mav0 / fault.stream), "the sequence has no camera '" + fault.stream + "'",
            {sequence_dir, 0, "stream"});
  const PerturbResult r = apply(p, fault);
  const nlohmann::json j{{"source", fs::weakly_canonical(sequence_dir).string()},
                         {"fault", to_string(fault.kind)},
                         {"stream", fault.stream},
                         {"count", fault.count},
                         {"seconds", fault.seconds},
                         {"ms", fault.ms},
                         {"at", fault.at},
                         {"description", r.description},
                         {"file", r.file},
                         {"line", r.line},
                         {"t_ns", r.t_ns}};
  std::ofstream(fs::path(out_dir) / "perturbation.json") << j.dump(2) << "\n";
  return r;
}

}  // namespace vti::sequences
