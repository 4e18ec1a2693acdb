// Fault injection: `vti perturb` damages a copy of a short smoke DAY-OUT, `vti run` (stereo-rgb,
// blocking) runs on it, and each fault kind must end as docs/reliability.md promises: either one
// error line naming the damaged file (and line), or a finished run with finite poses and the
// documented status. Never a signal, never a hang.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/log.hpp"
#include "core/config/config.hpp"
#include "core/io/asl.hpp"
#include "core/io/image_io.hpp"
#include "core/io/tum.hpp"
#include "sequences/generate.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti {
namespace {

using vti::test::slurp;

struct Exit {
  bool signalled = false;
  int code = -1;
};

Exit run(const std::string& cmd) {
  std::fprintf(stderr, "$ %s\n", cmd.c_str());
  const int rc = std::system(cmd.c_str());
  Exit e;
  e.signalled = WIFSIGNALED(rc);
  e.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return e;
}

/// The 3 s smoke DAY-OUT, generated once per vti binary and shared by the cases (each is its own
/// process; a finished sequence is renamed into place, so parallel cases never see half of one).
std::string smoke_sequence() {
  const std::string stamp = std::to_string(fs::last_write_time(test::vti_binary()).time_since_epoch().count());
  const fs::path cache = fs::path(test::build_dir()) / "test_cache" / "faults" / stamp;
  const fs::path seq = cache / "DAY-OUT";
  if (fs::exists(seq / "sequence.json")) return seq.string();
  std::error_code ec;
  if (fs::is_directory(cache.parent_path()))
    for (const auto& e : fs::directory_iterator(cache.parent_path()))
      if (e.path().filename() != stamp) fs::remove_all(e.path(), ec);  // an older binary's copy
  const std::string tmp = test::process_temp_dir("faults_gen");
  auto spec = sequences::sequence_spec("DAY-OUT");
  auto profile = sequences::profile_by_name("smoke", "DAY-OUT");
  profile.max_duration_s = 3.0;  // ~75 frame sets: each run takes about a second
  const auto r = sequences::generate(spec, profile, tmp, 7, Logger::silent(), true);
  fs::create_directories(cache);
  fs::rename(r.path, seq, ec);  // fails only when another case got there first
  fs::remove_all(tmp);
  return seq.string();
}

enum class Outcome { kError, kFinished };

struct Case {
  const char* fault;
  Outcome outcome;
  std::set<std::string> statuses;  ///< kFinished: the statuses the run may end with
  int dropped_frames = 0, dropped_images = 0;
  const char* message = "";  ///< kFinished: a part of status.json's message
  bool realtime = false;     ///< --mode realtime (threads, camera-rate input) instead of blocking
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.fault; }

class Faults : public ::testing::TestWithParam<Case> {};

TEST_P(Faults, EndAsDocumented) {
  const Case& c = GetParam();
  const std::string source = smoke_sequence();
  const std::string dir = test::process_temp_dir("faults");
  const std::string seq = dir + "/seq", out = dir + "/run";
  ASSERT_EQ(run(test::vti_binary() + " perturb --sequence " + source + " --out " + seq + " --fault " + c.fault +
                " > " + dir + "/perturb.txt 2>&1")
                .code,
            0)
      << slurp(dir + "/perturb.txt");
  const auto damage = config::read_json_file(seq + "/perturbation.json");
  const std::string file = damage.at("file").get<std::string>();
  const int line = damage.at("line").get<int>();

  // The source is untouched: its counterpart of the damaged file still reads cleanly.
  const std::string original = source + file.substr(seq.size());
  if (file.size() > 4 && file.substr(file.size() - 4) == ".png") {
    EXPECT_NO_THROW(io::read_image(original)) << original;
  } else if (file.find("imu0") != std::string::npos) {
    EXPECT_NO_THROW(io::read_imu_csv(original)) << original;
  } else {
    EXPECT_NO_THROW(io::read_camera_csv(original)) << original;
  }
  EXPECT_NE(slurp(original), slurp(file)) << "perturb changed nothing in " << file;

  // timeout's 124 marks a hang; the run of a 3 s sequence takes a few seconds.
  const Exit e = run("timeout 120 " + test::vti_binary() + " run --sequence " + seq + " --config stereo-rgb --out " +
                     out + (c.realtime ? " --mode realtime" : "") + " --quiet > " + dir + "/stdout.txt 2> " + dir + "/stderr.txt");
  const std::string err = slurp(dir + "/stderr.txt");
  ASSERT_FALSE(e.signalled) << err;
  ASSERT_NE(e.code, 124) << "vti run hung: " << err;
  if (c.outcome == Outcome::kError) {
    EXPECT_EQ(e.code, 1) << err;
    const std::string where = line > 0 ? file + ":" + std::to_string(line) + ":" : file + ":";
    EXPECT_EQ(err.rfind("vti: error: " + where, 0), 0u) << "expected an error naming " << where << ", got: " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "not one line: " << err;
    return;
  }
  ASSERT_EQ(e.code, 0) << err;
  const auto st = config::read_json_file(out + "/status.json");
  const std::string status = st.at("status").get<std::string>();
  EXPECT_TRUE(c.statuses.count(status)) << c.fault << " ended as " << status << ": " << st.dump();
  EXPECT_NE(st.at("message").get<std::string>().find(c.message), std::string::npos) << st.dump();
  EXPECT_EQ(st.at("dropped_frames").get<int>(), c.dropped_frames) << st.dump();
  EXPECT_EQ(st.at("dropped_images").get<int>(), c.dropped_images) << st.dump();
  const auto traj = io::read_tum(out + "/trajectory.tum", {true, true});
  EXPECT_GT(traj.size(), 10u);
  for (const auto& p : traj) {
    ASSERT_TRUE(p.T_w_b.translation().allFinite());
    ASSERT_TRUE(p.T_w_b.rotation().allFinite());
  }
}

const std::set<std::string> kOk{"ok"};
Case error_case(const char* fault) { return Case{fault, Outcome::kError, {}}; }

// Measured outcomes on this sequence (docs/reliability.md has the table). A finished run's status
// is asserted exactly where the fault leaves enough data to track; IMU spikes may or may not push
// the bias check past its bound, and either ending is honest. A camera CSV cut mid-row usually
// leaves a row whose filename is cut short: that image is missing, the rest of the stream lost.
INSTANTIATE_TEST_SUITE_P(
    Kinds, Faults,
    ::testing::Values(Case{"drop-frames:count=10", Outcome::kFinished, kOk},
                      Case{"camera-silent:cam=cam1,seconds=1", Outcome::kFinished, kOk},
                      Case{"camera-silent:cam=cam0,seconds=0.5", Outcome::kFinished, kOk},
                      Case{"imu-gap:seconds=1", Outcome::kFinished, {"TF"}, 0, 0, "IMU stream has no sample"},
                      Case{"imu-spikes:count=5", Outcome::kFinished, {"ok", "TF"}},
                      error_case("imu-nan"),
                      error_case("duplicate-stamp:stream=imu"),
                      error_case("duplicate-stamp:stream=cam0"),
                      error_case("reorder-stamps:stream=imu"),
                      error_case("reorder-stamps:stream=cam1"),
                      Case{"corrupt-png:cam=cam0", Outcome::kFinished, kOk, 1, 1},
                      Case{"corrupt-png:cam=cam1", Outcome::kFinished, kOk, 0, 1},
                      Case{"truncated-png:cam=cam0", Outcome::kFinished, kOk, 1, 1},
                      Case{"missing-png:cam=cam0", Outcome::kFinished, kOk, 1, 1},
                      error_case("truncated-csv:stream=imu"),
                      Case{"truncated-csv:stream=cam0", Outcome::kFinished, kOk, 1, 1},
                      Case{"wrong-size:cam=cam0", Outcome::kFinished, kOk, 1, 1},
                      Case{"wrong-size:cam=cam1", Outcome::kFinished, kOk, 0, 1},
                      error_case("clock-offset:cam=cam1,ms=5"),
                      // Real time: the same endings with the threads on (a loaded machine may
                      // lose a track anywhere in real time, hence TF beside ok).
                      Case{"imu-gap:seconds=1", Outcome::kFinished, {"TF"}, 0, 0, "IMU stream has no sample", true},
                      Case{"corrupt-png:cam=cam0", Outcome::kFinished, {"ok", "TF"}, 1, 1, "", true}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string n = std::string(info.param.fault) + (info.param.realtime ? "_realtime" : "");
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

}  // namespace
}  // namespace vti
