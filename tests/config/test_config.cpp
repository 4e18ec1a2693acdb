#include <gtest/gtest.h>

#include <fstream>

#include "core/config/config.hpp"
#include "tests/support/test_support.hpp"

namespace vti {

struct InnerOptions {
  int levels = 5;
  std::string mode = "fast";
  template <class V>
  void visit(V& v) {
    v.field("levels", levels, "pyramid levels", 1, 8);
    v.choice("mode", mode, "speed mode", {"fast", "slow"});
  }
};

struct OuterOptions {
  double huber = 9.0;
  bool enabled = true;
  std::vector<double> weights{1.0, 2.0};
  InnerOptions inner;
  template <class V>
  void visit(V& v) {
    v.field("huber", huber, "Huber threshold", 0.0, 100.0);
    v.field("enabled", enabled, "switch");
    v.field("weights", weights, "weights");
    v.section("inner", inner, "nested");
  }
};

static std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Config, DefaultsSurviveAnEmptyFile) {
  const auto dir = test::temp_dir("config_defaults");
  const auto cfg = config::load_file<OuterOptions>(write(dir, "a.json", "{}"));
  EXPECT_DOUBLE_EQ(cfg.huber, 9.0);
  EXPECT_EQ(cfg.inner.levels, 5);
}

TEST(Config, UnknownKeyNamesFullPathAndFile) {
  const auto dir = test::temp_dir("config_unknown");
  const auto path = write(dir, "a.json", R"({"inner": {"levelz": 3}})");
  try {
    config::load_file<OuterOptions>(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().field, "inner.levelz");
    EXPECT_EQ(e.context().file, path);
  }
}

TEST(Config, WrongTypeAndRangeAreErrors) {
  const auto dir = test::temp_dir("config_type");
  EXPECT_THROW(config::load_file<OuterOptions>(write(dir, "a.json", R"({"huber": "big"})")), Error);
  EXPECT_THROW(config::load_file<OuterOptions>(write(dir, "b.json", R"({"inner": {"levels": 9}})")), Error);
  EXPECT_THROW(config::load_file<OuterOptions>(write(dir, "c.json", R"({"inner": {"levels": 2.5}})")), Error);
  EXPECT_THROW(config::load_file<OuterOptions>(write(dir, "d.json", R"({"inner": {"mode": "medium"}})")), Error);
  EXPECT_THROW(config::load_file<OuterOptions>(write(dir, "e.json", R"({"enabled": 1})")), Error);
  EXPECT_THROW(config::load_file<OuterOptions>(write(dir, "f.json", R"({"huber": 1,})")), Error);
  // A number past every JSON number type is nlohmann's out_of_range, not a parse_error (fuzz_config).
  EXPECT_THROW(config::load_file<OuterOptions>(write(dir, "h.json", R"({"huber": 5e55555})")), Error);
  try {
    config::load_file<OuterOptions>(write(dir, "g.json", R"({"inner": {"levels": 0}})"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.context().field, "inner.levels");
  }
}

TEST(Config, ExtendsAppliesBaseThenOverride) {
  const auto dir = test::temp_dir("config_extends");
  write(dir, "base.json", R"({"huber": 5.0, "inner": {"levels": 3, "mode": "slow"}})");
  const auto child = write(dir, "child.json", R"({"extends": "base.json", "inner": {"levels": 4}})");
  const auto cfg = config::load_file<OuterOptions>(child);
  EXPECT_DOUBLE_EQ(cfg.huber, 5.0);
  EXPECT_EQ(cfg.inner.levels, 4);
  EXPECT_EQ(cfg.inner.mode, "slow");
  // An error in the base names the base file.
  write(dir, "bad_base.json", R"({"nope": 1})");
  const auto bad_child = write(dir, "bad_child.json", R"({"extends": "bad_base.json"})");
  try {
    config::load_file<OuterOptions>(bad_child);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(e.context().file.find("bad_base.json"), std::string::npos);
  }
  write(dir, "cyc1.json", R"({"extends": "cyc2.json"})");
  const auto cyc = write(dir, "cyc2.json", R"({"extends": "cyc1.json"})");
  EXPECT_THROW(config::load_file<OuterOptions>(cyc), Error);
}

TEST(Config, EffectiveConfigRoundTrips) {
  OuterOptions a;
  a.huber = 3.5;
  a.inner.mode = "slow";
  const auto j = config::to_json(a);
  EXPECT_DOUBLE_EQ(j["huber"].get<double>(), 3.5);
  OuterOptions b;
  config::apply_json(b, j, "<memory>");
  EXPECT_EQ(config::to_json(b), j);
  EXPECT_NE(config::markdown_doc(a).find("`inner.levels`"), std::string::npos);
}

}  // namespace vti
