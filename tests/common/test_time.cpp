#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/common/time.hpp"

namespace vti {

TEST(Time, FormatsSecondsExactly) {
  EXPECT_EQ(format_seconds(1305031102175304000LL), "1305031102.175304000");
  EXPECT_EQ(format_seconds(0), "0.000000000");
  EXPECT_EQ(format_seconds(-1), "-0.000000001");
  EXPECT_EQ(format_seconds(40000000), "0.040000000");
}

TEST(Time, ParsesSecondsWithoutRoundOff) {
  int64_t t = 0;
  ASSERT_TRUE(parse_seconds("1305031102.175304", &t));
  EXPECT_EQ(t, 1305031102175304000LL);
  ASSERT_TRUE(parse_seconds("1403715273.262142976", &t));
  EXPECT_EQ(t, 1403715273262142976LL);
  ASSERT_TRUE(parse_seconds("12", &t));
  EXPECT_EQ(t, 12 * kNsPerSec);
  ASSERT_TRUE(parse_seconds("0.0000000015", &t));  // 10th digit rounds
  EXPECT_EQ(t, 2);
  EXPECT_FALSE(parse_seconds("abc", &t));
  EXPECT_FALSE(parse_seconds("1.2.3", &t));
  EXPECT_FALSE(parse_seconds("", &t));
  ASSERT_TRUE(parse_seconds("1.3e9", &t));
  EXPECT_EQ(t, 1300000000LL * kNsPerSec);
  // Past int64 nanoseconds (a fuzz finding: the cast was undefined behaviour).
  EXPECT_FALSE(parse_seconds("1.e000000015", &t));
  EXPECT_FALSE(parse_seconds("1e99999", &t));
  EXPECT_FALSE(parse_seconds("-1e300", &t));
}

TEST(Time, RoundTripsManyStamps) {
  for (int64_t t = 1; t < 4'000'000'000'000'000'000LL / 3; t = t * 7 + 13) {
    int64_t back = 0;
    ASSERT_TRUE(parse_seconds(format_seconds(t), &back));
    EXPECT_EQ(back, t);
  }
}

TEST(Error, NamesFileLineAndField) {
  Error e("value out of range", {"configs/a.json", 12, "tracker.huber"});
  EXPECT_STREQ(e.what(), "configs/a.json:12: field 'tracker.huber': value out of range");
  EXPECT_EQ(e.context().line, 12);
  EXPECT_THROW(require(false, "boom"), Error);
}

// A program's bad input ends in one line naming it and status 1, not an abort.
TEST(Error, ReportErrorsTurnsExceptionsIntoOneLineAndAStatus) {
  EXPECT_EQ(report_errors("prog", [] { return 7; }), 7);
  testing::internal::CaptureStderr();
  EXPECT_EQ(report_errors("prog", []() -> int { throw Error("no such folder", {"/x", 0, "sequence"}); }), 1);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "prog: error: /x: field 'sequence': no such folder\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(report_errors("prog", []() -> int { throw std::out_of_range("stoull"); }), 3);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "prog: internal error: stoull\n");
}

}  // namespace vti
