// End-to-end through the `vti` program, when it has been built alongside the tests.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "tests/support/test_support.hpp"

namespace vti::eval {

static int run(const std::string& cmd, std::string* out) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen((cmd + " 2>&1").c_str(), "r"), pclose);
  char buf[4096];
  out->clear();
  while (size_t n = fread(buf, 1, sizeof(buf), p.get())) out->append(buf, n);
  const int status = pclose(p.release());
  return WEXITSTATUS(status);
}

TEST(EvalCli, JsonOnGoldenDataAndOneLineErrors) {
  VTI_REQUIRE_SHARED_DATA(dir, "trajectories/tum_fr2_desk");
  const std::string vti = vti::test::vti_binary();
  if (!std::filesystem::exists(vti)) GTEST_SKIP() << "vti program not built: " << vti;
  std::string out;
  ASSERT_EQ(run(vti + " eval --gt " + dir + "/fr2_desk_groundtruth.txt --est " + dir + "/fr2_desk_ORB.txt --json", &out), 0)
      << out;
  EXPECT_NE(out.find("\"ate_trans_rmse_m\": 0.00811"), std::string::npos) << out;
  EXPECT_NE(out.find("\"n_matched_poses\": 2174"), std::string::npos) << out;
  EXPECT_NE(out.find("\"delta_unit\": \"m\""), std::string::npos) << out;
  EXPECT_EQ(run(vti + " eval --gt " + dir + "/fr2_desk_groundtruth.txt --est " + dir + "/missing.txt", &out), 1) << out;
  EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
}

}  // namespace vti::eval
