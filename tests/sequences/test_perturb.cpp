// vti perturb's spec parser and its promise never to touch the source (hard links). The outcome
// of each fault on a real run is tests/integration/test_faults.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"
#include "sequences/perturb.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::sequences {
namespace {

using vti::test::slurp;

TEST(Perturb, ParsesKindsAndParameters) {
  const auto f = parse_fault("imu-gap:seconds=2.5,at=0.25");
  EXPECT_EQ(f.kind, FaultKind::kImuGap);
  EXPECT_DOUBLE_EQ(f.seconds, 2.5);
  EXPECT_DOUBLE_EQ(f.at, 0.25);
  EXPECT_EQ(parse_fault("camera-silent").stream, "cam1");
  EXPECT_EQ(parse_fault("truncated-csv").stream, "imu");
  EXPECT_EQ(parse_fault("corrupt-png:cam=cam2").stream, "cam2");
  for (const auto& n : fault_kind_names()) EXPECT_EQ(to_string(parse_fault(n).kind), n);
}

TEST(Perturb, RejectsUnknownKindsKeysAndValues) {
  EXPECT_THROW(parse_fault("imu-hole"), Error);
  EXPECT_THROW(parse_fault("imu-gap:count=3"), Error);      // a key the kind does not take
  EXPECT_THROW(parse_fault("imu-gap:seconds=abc"), Error);
  EXPECT_THROW(parse_fault("imu-gap:at=1.5"), Error);
  EXPECT_THROW(parse_fault("corrupt-png:cam=imu"), Error);
  EXPECT_THROW(parse_fault("corrupt-png:cam=left"), Error);
  EXPECT_THROW(parse_fault("drop-frames:count"), Error);
}

// A minimal sequence: cam0 with three rows and images, imu0 with ten rows.
fs::path tiny_sequence(const fs::path& root) {
  const fs::path mav0 = root / "mav0";
  fs::create_directories(mav0 / "cam0" / "data");
  fs::create_directories(mav0 / "imu0");
  std::ofstream cam(mav0 / "cam0" / "data.csv");
  cam << "#timestamp [ns],filename\n";
  for (int i = 0; i < 3; ++i) {
    const std::string t = std::to_string(1000000000 + i * 40000000);
    cam << t << "," << t << ".png\n";
    std::ofstream(mav0 / "cam0" / "data" / (t + ".png")) << std::string(1000, char('a' + i));
  }
  std::ofstream imu(mav0 / "imu0" / "data.csv");
  imu << "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n";
  for (int i = 0; i < 10; ++i) imu << 1000000000 + i * 5000000 << ",0,0,0,0,0,9.81\n";
  return root;
}

TEST(Perturb, NeverModifiesTheSource) {
  const fs::path dir = test::temp_dir("perturb_source");
  const fs::path src = tiny_sequence(dir / "src");
  const std::string imu_before = slurp(src / "mav0/imu0/data.csv");
  const std::string png_before = slurp(src / "mav0/cam0/data/1040000000.png");
  for (const char* f : {"imu-nan", "imu-gap:seconds=0.02", "truncated-png", "corrupt-png", "missing-png",
                        "drop-frames:count=1", "reorder-stamps:stream=cam0"}) {
    const fs::path out = dir / (std::string("out_") + f);
    const auto r = perturb(src.string(), out.string(), parse_fault(f));
    EXPECT_FALSE(r.description.empty()) << f;
    EXPECT_TRUE(fs::exists(out / "perturbation.json")) << f;
  }
  EXPECT_EQ(slurp(src / "mav0/imu0/data.csv"), imu_before);
  EXPECT_EQ(slurp(src / "mav0/cam0/data/1040000000.png"), png_before);
  EXPECT_THROW(perturb(src.string(), (dir / "out_imu-nan").string(), parse_fault("imu-nan")), Error)
      << "an existing output folder must be refused";
}

TEST(Perturb, ImuGapRemovesExactlyTheWindow) {
  const fs::path dir = test::temp_dir("perturb_gap");
  const fs::path src = tiny_sequence(dir / "src");
  // Rows at 1.000 .. 1.045 s; at=0.5 starts at row 4 (1.020 s), 0.012 s removes 1.020, 1.025, 1.030.
  const auto r = perturb(src.string(), (dir / "out").string(), parse_fault("imu-gap:seconds=0.012"));
  EXPECT_EQ(r.line, 6);
  EXPECT_EQ(r.t_ns, 1020000000);
  const std::string csv = slurp(dir / "out/mav0/imu0/data.csv");
  EXPECT_NE(csv.find("1015000000,"), std::string::npos);
  EXPECT_EQ(csv.find("1020000000,"), std::string::npos);
  EXPECT_EQ(csv.find("1030000000,"), std::string::npos);
  EXPECT_NE(csv.find("1035000000,"), std::string::npos);
}

}  // namespace
}  // namespace vti::sequences
