#pragma once
// A small strict CSV reader for the ASL files: every row must have the expected number of
// columns, every number must parse completely and be finite, and stamps must increase.
// Errors name the file, the 1-based line and the column.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace vti::io {

class CsvReader {
 public:
  /// Opens `path`; a missing or unreadable file is a vti::Error naming it.
  explicit CsvReader(std::string path);

  /// Advances to the next data row (skipping blank and '#' comment lines); false at the end.
  bool next();
  const std::vector<std::string>& fields() const { return fields_; }
  int line() const { return line_no_; }
  const std::string& path() const { return path_; }

  /// Requires a column count from `allowed` (e.g. {8, 17}); otherwise an error naming the counts.
  void require_columns(const std::vector<size_t>& allowed, const std::string& what) const;
  /// Column `i` (0-based) as a strictly parsed integer / finite double. `name` is used in errors.
  int64_t integer(size_t i, const std::string& name) const;
  double number(size_t i, const std::string& name) const;
  const std::string& text(size_t i) const { return fields_.at(i); }

 private:
  std::string path_;
  std::vector<std::string> lines_;
  size_t next_index_ = 0;
  int line_no_ = 0;
  bool seen_data_ = false;
  std::vector<std::string> fields_;
};

/// Checks that `t_ns` is strictly later than `previous` (which is ignored when `first`);
/// duplicates and decreasing stamps are errors naming file, line and the "timestamp" column.
void check_increasing(const CsvReader& csv, bool first, int64_t previous, int64_t t_ns);

/// The parent folder of a path ("" for a bare name).
std::string parent_dir(const std::string& path);
/// a + "/" + b unless a is empty or b is absolute.
std::string join_path(const std::string& a, const std::string& b);

/// Creates the parent folders of a file about to be written; errors name the file.
void ensure_parent_dir(const std::string& path);
/// Opens a file for writing (truncated), creating the parent folders; errors name the file.
std::ofstream open_for_writing(const std::string& path);

}  // namespace vti::io
