// Configs load through core/config; the init state machine enforces its transitions.
#include <gtest/gtest.h>

#include "core/config/config.hpp"
#include "core/estimator/options.hpp"
#include "core/init/init_state_machine.hpp"
#include "core/common/source_dir.hpp"

namespace vti::estimator {
namespace {

const std::string kConfigs = vti::source_dir() + "/configs";

TEST(EstimatorConfig, DefaultFileListsEveryDefault) {
  // configs/default.json must be exactly the in-code defaults (so the file documents them).
  const auto file = config::read_json_file(kConfigs + "/default.json");
  auto expected = config::to_json(EstimatorOptions{});
  auto got = file;
  got.erase("$comment");
  EXPECT_EQ(got, expected) << "regenerate configs/default.json from the defaults";
}

TEST(EstimatorConfig, SensorConfigsChooseCamerasByLabel) {
  const auto mono = config::load_file<EstimatorOptions>(kConfigs + "/mono-rgb.json");
  const auto srgb = config::load_file<EstimatorOptions>(kConfigs + "/stereo-rgb.json");
  const auto stir = config::load_file<EstimatorOptions>(kConfigs + "/stereo-tir.json");
  EXPECT_EQ(mono.sensors.cameras, std::vector<std::string>{"cam0"});
  EXPECT_EQ(srgb.sensors.cameras, (std::vector<std::string>{"cam0", "cam1"}));
  EXPECT_EQ(stir.sensors.cameras, (std::vector<std::string>{"cam2", "cam3"}));
  EXPECT_EQ(stir.name, "stereo-tir");
  // Everything else is shared: no per-configuration tuning.
  auto a = config::to_json(srgb), b = config::to_json(stir);
  a.erase("sensors");
  b.erase("sensors");
  a.erase("name");
  b.erase("name");
  EXPECT_EQ(a, b);
}

// Each ablation extends cross.json and changes one switch: their effective configurations differ
// from cross's in that key alone (and the name).
TEST(EstimatorConfig, AblationsDifferFromCrossInOneSwitch) {
  const auto cross = config::to_json(config::load_file<EstimatorOptions>(kConfigs + "/cross.json"));
  EXPECT_EQ(cross["sensors"]["cameras"], config::json({"cam0", "cam3"}));
  EXPECT_TRUE(cross["srw"]["enabled"].get<bool>());
  EXPECT_TRUE(cross["priors"]["enabled"].get<bool>());
  EXPECT_TRUE(cross["cross"]["tir_residuals"].get<bool>());
  const std::vector<std::pair<std::string, std::string>> ablations{
      {"cross-no-srw", "/srw/enabled"}, {"cross-no-priors", "/priors/enabled"}, {"cross-rgb-only", "/cross/tir_residuals"}};
  for (const auto& [name, key] : ablations) {
    SCOPED_TRACE(name);
    const auto a = config::to_json(config::load_file<EstimatorOptions>(kConfigs + "/" + name + ".json"));
    EXPECT_EQ(a["name"], name);
    std::vector<std::string> differing;
    for (const auto& d : config::json::diff(cross, a))
      if (d["path"] != "/name") differing.push_back(d["path"].get<std::string>());
    EXPECT_EQ(differing, std::vector<std::string>{key});
  }
}

TEST(EstimatorConfig, UnknownKeyIsAnErrorNamingIt) {
  const std::string path = ::testing::TempDir() + "/bad_estimator.json";
  config::write_json_file(path, {{"window", {{"max_keyframez", 7}}}});
  try {
    config::load_file<EstimatorOptions>(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("window.max_keyframez"), std::string::npos) << e.what();
  }
}

TEST(InitStateMachine, StereoPathAndIllegalTransitions) {
  using init::InitState;
  init::InitStateMachine m;
  EXPECT_FALSE(m.initialised());
  EXPECT_THROW(m.transition(InitState::kRunning, 1, "skip"), Error);
  m.transition(InitState::kStereoBootstrap, 10, "gravity");
  m.transition(InitState::kVisualInertialRefinement, 20, "depth");
  EXPECT_TRUE(m.initialised());
  EXPECT_EQ(m.initialised_at(), 20);
  m.transition(InitState::kRunning, 30, "refined");
  EXPECT_EQ(m.history().size(), 3u);
  EXPECT_THROW(m.transition(InitState::kStereoBootstrap, 40, "back"), Error);
  m.transition(InitState::kFailed, 50, "lost");
  EXPECT_EQ(m.state(), InitState::kFailed);
}

}  // namespace
}  // namespace vti::estimator
