#include <gtest/gtest.h>

#include <set>

#include "core/common/error.hpp"
#include "core/common/run_status.hpp"
#include "eval/run_status.hpp"

namespace vti {

TEST(RunStatusTest, EveryStatusRoundTripsThroughItsWord) {
  std::set<std::string> words;
  for (const RunStatus s : all_run_statuses()) {
    const std::string w = to_string(s);
    EXPECT_TRUE(words.insert(w).second) << "two statuses share the word " << w;
    ASSERT_TRUE(run_status_from_string(w).has_value()) << w;
    EXPECT_EQ(*run_status_from_string(w), s) << w;
  }
  EXPECT_EQ(words, (std::set<std::string>{"ok", "TF", "IF", "crashed", "timeout", "n/a"}));
}

TEST(RunStatusTest, UnknownWordsAreRejectedWithFileAndField) {
  EXPECT_FALSE(run_status_from_string("OK").has_value());
  EXPECT_FALSE(run_status_from_string("crash").has_value());
  EXPECT_FALSE(run_status_from_string("").has_value());
  try {
    parse_run_status_word("fine", "run/status.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().file, "run/status.json");
    EXPECT_EQ(e.context().field, "status");
    EXPECT_NE(std::string(e.what()).find("fine"), std::string::npos) << e.what();
  }
}

TEST(RunStatusTest, StatusRecordWritesAndReadsTheEnum) {
  for (const RunStatus s : all_run_statuses()) {
    eval::StatusRecord r;
    r.status = s;
    r.sequence = "DAY-OUT";
    const eval::StatusRecord back = eval::parse_status_record(r.to_json(), "status.json");
    EXPECT_EQ(back.status, s);
    EXPECT_EQ(back.ok(), s == RunStatus::kOk);
  }
  EXPECT_THROW(eval::parse_status_record({{"status", "done"}}, "status.json"), Error);
}

}  // namespace vti
