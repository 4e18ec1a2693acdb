// The `vti srw-map` and `vti landscape` commands end to end (skipped when vti is not built).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/test_support.hpp"

namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) { return std::system((cmd + " > /dev/null 2>&1").c_str()); }

TEST(SrwCli, RawFramePictureIsWritten) {
  if (!fs::exists(vti::test::vti_binary())) GTEST_SKIP() << "vti not built";
  VTI_REQUIRE_SHARED_DATA(raw, "thermal_raw/fieldscale/thermal_14bit.png");
  const std::string out = vti::test::temp_dir("srw_cli") + "/fig.png";
  ASSERT_EQ(run(vti::test::vti_binary() + " srw-map --raw " + raw + " --out " + out), 0);
  EXPECT_GT(fs::file_size(out), 10000u);
  // Bad input is one clear error, exit code 1.
  EXPECT_NE(run(vti::test::vti_binary() + " srw-map --raw /nonexistent.png --out " + out), 0);
}

TEST(SrwCli, SyntheticLandscapeHasItsMinimumAtZero) {
  if (!fs::exists(vti::test::vti_binary())) GTEST_SKIP() << "vti not built";
  const std::string dir = vti::test::temp_dir("landscape_cli");
  ASSERT_EQ(run(vti::test::vti_binary() + " landscape --synthetic --pairs 1 --steps 13 --yaw-range 3 --out " + dir), 0);
  std::ifstream f(dir + "/landscape.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  for (const char* n : {"rgb", "tir", "naive", "srw"})
    EXPECT_LE(std::abs(j["curves"][n]["argmin_deg"].get<double>()), 0.5 + 1e-9) << n;
  EXPECT_TRUE(fs::exists(dir + "/landscape.csv"));
  EXPECT_TRUE(fs::exists(dir + "/landscape.png"));
  EXPECT_NE(run(vti::test::vti_binary() + " landscape --synthetic --steps 12 --out " + dir), 0);  // even steps
}

}  // namespace
