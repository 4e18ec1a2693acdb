#include "core/io/csv.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"

namespace fs = std::filesystem;

namespace vti::io {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string column_label(size_t i, const std::string& name) {
  return "column " + std::to_string(i + 1) + " (" + name + ")";
}
}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)) {
  require(fs::is_regular_file(path_), "file not found", {path_});
  std::ifstream in(path_);
  require(in.good(), "cannot open file", {path_});
  // The files are small enough (a few MB of IMU rows) to slurp; it keeps line numbers simple.
  std::string line;
  while (std::getline(in, line)) lines_.push_back(std::move(line));
}

bool CsvReader::next() {
  while (next_index_ < lines_.size()) {
    const std::string& raw = lines_[next_index_++];
    line_no_ = static_cast<int>(next_index_);
    const std::string t = trim(raw);
    if (t.empty() || t[0] == '#') continue;
    // Some exporters write the header without '#': a first row starting with a letter.
    if (!seen_data_ && std::isalpha(static_cast<unsigned char>(t[0]))) {
      const std::string first = t.substr(0, t.find(','));
      char* end = nullptr;
      std::strtod(first.c_str(), &end);
      if (end == first.c_str()) continue;  // not "nan"/"inf": a header
    }
    seen_data_ = true;
    fields_.clear();
    size_t start = 0;
    while (true) {
      const size_t comma = t.find(',', start);
      fields_.push_back(trim(t.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return true;
  }
  return false;
}

void CsvReader::require_columns(const std::vector<size_t>& allowed, const std::string& what) const {
  for (size_t n : allowed)
    if (fields_.size() == n) return;
  std::string expected;
  for (size_t k = 0; k < allowed.size(); ++k) expected += (k ? " or " : "") + std::to_string(allowed[k]);
  throw Error("expected " + expected + " columns (" + what + "), got " + std::to_string(fields_.size()),
              {path_, line_no_, "columns"});
}

int64_t CsvReader::integer(size_t i, const std::string& name) const {
  const std::string& s = fields_.at(i);
  int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size())
    throw Error("not an integer: '" + s + "'", {path_, line_no_, column_label(i, name)});
  return v;
}

double CsvReader::number(size_t i, const std::string& name) const {
  const std::string& s = fields_.at(i);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw Error("not a number: '" + s + "'", {path_, line_no_, column_label(i, name)});
  if (!std::isfinite(v)) throw Error("NaN or Inf value '" + s + "'", {path_, line_no_, column_label(i, name)});
  return v;
}

void check_increasing(const CsvReader& csv, bool first, int64_t previous, int64_t t_ns) {
  if (first) return;
  if (t_ns == previous)
    throw Error("duplicate timestamp " + std::to_string(t_ns), {csv.path(), csv.line(), "column 1 (timestamp)"});
  if (t_ns < previous)
    throw Error("non-monotonic timestamp " + std::to_string(t_ns) + " is earlier than the previous row's " +
                    std::to_string(previous),
                {csv.path(), csv.line(), "column 1 (timestamp)"});
}

std::string parent_dir(const std::string& path) { return fs::path(path).parent_path().string(); }

std::string join_path(const std::string& a, const std::string& b) {
  if (a.empty() || fs::path(b).is_absolute()) return b;
  return (fs::path(a) / b).string();
}

void ensure_parent_dir(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  require(!ec, "cannot create folder '" + parent.string() + "': " + ec.message(), {path});
}

std::ofstream open_for_writing(const std::string& path) {
  ensure_parent_dir(path);
  std::ofstream out(path, std::ios::trunc);
  require(out.good(), "cannot open file for writing", {path});
  return out;
}

}  // namespace vti::io
