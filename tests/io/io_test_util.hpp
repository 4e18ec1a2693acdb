#pragma once
// Small helpers for the I/O tests: write a text fixture, and expect a vti::Error whose context
// names the file (and, when given, the line and the field).
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "core/common/error.hpp"

namespace vti::test {

inline std::string write_text_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
  return path;
}

/// Runs f, expects a vti::Error naming `file`; line 0 / empty field mean "not checked".
/// Returns the error's full message so callers can check words in it.
inline std::string expect_error(const std::function<void()>& f, const std::string& file, int line = 0,
                                const std::string& field_contains = "") {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.context().file, file) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.context().line, line) << e.what();
    }
    if (!field_contains.empty()) {
      EXPECT_NE(e.context().field.find(field_contains), std::string::npos) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << "message must name the file: " << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected vti::Error, got std::exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected a vti::Error for " << file;
  return {};
}

}  // namespace vti::test
