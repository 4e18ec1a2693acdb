// Replays every input in tests/io/fuzz_regressions/<target>/ through its fuzz target
// (fuzz/targets.hpp): each was a crash, hang or non-vti::Error exception that scripts/fuzz found
// and that is fixed. In the sanitizer suite (scripts/test --sanitize) memory errors fail too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/common/source_dir.hpp"
#include "fuzz/targets.hpp"

namespace fs = std::filesystem;

namespace vti::fuzz {
namespace {

std::vector<uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(FuzzRegressions, EveryFolderNamesATarget) {
  const fs::path dir = fs::path(source_dir()) / "tests" / "io" / "fuzz_regressions";
  ASSERT_TRUE(fs::is_directory(dir));
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory()) {
      EXPECT_TRUE(targets().count(e.path().filename().string())) << e.path();
    }
  }
}

TEST(FuzzRegressions, PastFindingsAreCleanErrors) {
  const fs::path dir = fs::path(source_dir()) / "tests" / "io" / "fuzz_regressions";
  int replayed = 0;
  for (const auto& [name, target] : targets()) {
    if (!fs::is_directory(dir / name)) continue;
    for (const auto& e : fs::directory_iterator(dir / name)) {
      if (!e.is_regular_file() || e.path().extension() == ".md") continue;
      const auto bytes = read_bytes(e.path());
      EXPECT_NO_THROW(target(bytes.data(), bytes.size())) << e.path();
      ++replayed;
    }
  }
  std::printf("replayed %d past fuzz findings\n", replayed);
}

// The targets themselves accept junk and empty input (what every fuzz run starts with).
TEST(FuzzRegressions, TargetsTakeEmptyAndJunkInput) {
  const std::vector<uint8_t> junk{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R', ',', '#'};
  for (const auto& [name, target] : targets()) {
    EXPECT_NO_THROW(target(nullptr, 0)) << name;
    EXPECT_NO_THROW(target(junk.data(), junk.size())) << name;
  }
}

}  // namespace
}  // namespace vti::fuzz
