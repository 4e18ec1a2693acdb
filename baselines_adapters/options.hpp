#pragma once
// Options for the baseline runner (configs/baselines.json). Per system: where its binary is, the
// command-line template, the file its trajectory lands in, and a timeout. The defaults below are
// each system's documented entry point (see the adapter READMEs); a user whose system ships only
// a ROS launcher points `binary` at a wrapper that honours the same arguments.
//
// Template placeholders (absolute paths): {binary} {config} {input} {output} {work} {sequence}
// {extra}, plus per-system ones listed in each adapter README ({times}, {images}, {calib},
// {imu}, {imu_calib}, {settings}, ...). A template is split on spaces first, then each word is
// substituted, so paths with spaces stay one argument. No shell is involved.
#include <string>
#include <vector>

#include "baselines_adapters/baseline.hpp"

namespace vti::baselines {

struct SystemOptions {
  std::string binary;    ///< "" = not configured -> status "n/a"
  std::string command;   ///< template, e.g. "{binary} {config} {input}"
  std::string output;    ///< template of the native trajectory file the system writes
  std::string format;    ///< "" = the adapter's default output format
  std::string extra;     ///< substituted for {extra} (ORB-SLAM3: path of ORBvoc.txt)
  double timeout_s = 3600.0;
  std::vector<std::string> setups;  ///< the set-ups `vti bench --baselines <name>` sweeps

  template <class V>
  void visit(V& v) {
    v.field("binary", binary, "executable (or wrapper); empty = not available (n/a); env VTI_<NAME>_BINARY overrides");
    v.field("command", command, "command-line template; words are substituted, no shell");
    v.field("output", output, "template of the native trajectory file to import");
    v.field("format", format, "native output format (adapter specific); empty = adapter default");
    v.field("extra", extra, "value of {extra} (ORB-SLAM3: ORBvoc.txt)");
    v.field("timeout_s", timeout_s, "wall-clock limit; the process group is killed after it", 1.0, 1e6);
    v.field("setups", setups, "set-ups the benchmark sweeps (each must be supported by the adapter)");
  }
};

/// How a finished run is classified (ARCHITECTURE.md status values).
struct StatusOptions {
  double max_gap_s = 1.0;          ///< a hole longer than this in the output = tracking lost (TF)
  double end_tolerance_s = 1.0;    ///< output ending earlier than this before the last frame = TF
  double snap_tolerance_ms = 1.0;  ///< float stamps within this of an input frame take its exact ns
  int min_poses = 2;               ///< fewer poses = never initialised (IF)

  template <class V>
  void visit(V& v) {
    v.field("max_gap_s", max_gap_s, "gap in the output that counts as tracking lost", 0.0, 1e6);
    v.field("end_tolerance_s", end_tolerance_s, "output may end this much before the last input frame", 0.0, 1e6);
    v.field("snap_tolerance_ms", snap_tolerance_ms, "snap output stamps to input frame stamps within this", 0.0, 1000.0);
    v.field("min_poses", min_poses, "fewer output poses than this = IF", 1, 1000000);
  }
};

/// One section per system, keyed by its registry name ("systems" in configs/baselines.json,
/// which `vti bench` also reads for the set-ups to sweep).
struct SystemsOptions {
  SystemOptions okvis2{"", "{binary} {config} {input}", "{input}/okvis2-vio_trajectory.csv", "", "", 3600.0,
                       {"stereo-rgb", "stereo-tir"}};
  SystemOptions openvins{"", "{binary} {config} {input} {output}", "{work}/ov_estimate.txt", "", "", 3600.0,
                         {"stereo-rgb", "stereo-tir"}};
  SystemOptions orbslam3{"", "{binary} {extra} {config} {input} {times} {work}/orbslam3", "{work}/orbslam3_frames.txt",
                         "", "", 3600.0, {"stereo-rgb", "stereo-tir"}};
  SystemOptions vins_fusion{"", "{binary} {config} {input}", "{work}/vio.csv", "", "", 3600.0,
                            {"stereo-rgb", "stereo-tir"}};
  SystemOptions dmvio{"",
                      "{binary} files={images} calib={calib} imuFile={imu} imuCalib={imu_calib} "
                      "settingsFile={settings} resultsPrefix={work}/ mode=1 use16Bit=0 preset=0 nogui=1 "
                      "quiet=1 useimu=1",
                      "{work}/resultScaled.txt", "", "", 3600.0, {"mono-rgb"}};
  SystemOptions rovtio{"", "{binary} {config} {input} {output}", "{work}/rovtio_odometry.tum", "", "", 3600.0,
                       {"rgb-tir"}};

  template <class V>
  void visit(V& v) {
    v.section("okvis2", okvis2, "OKVIS2 (okvis_app_synchronous)");
    v.section("openvins", openvins, "OpenVINS (ROS only: wrapper)");
    v.section("orbslam3", orbslam3, "ORB-SLAM3 (stereo_inertial_euroc)");
    v.section("vins-fusion", vins_fusion, "VINS-Fusion (ROS only: wrapper)");
    v.section("dmvio", dmvio, "DM-VIO (dmvio_dataset)");
    v.section("rovtio", rovtio, "ROVTIO (ROS only: wrapper)");
  }
};

struct BaselinesOptions {
  SystemsOptions systems;
  TirRescaleOptions tir;
  StatusOptions status;

  template <class V>
  void visit(V& v) {
    v.section("systems", systems, "per-system binary, command template, output, timeout, set-ups");
    v.section("tir", tir, "16->8-bit TIR rescaling for systems that read 8-bit images");
    v.section("status", status, "classification of finished runs");
  }

  /// The options of system `name` (registry key); throws vti::Error for an unknown name.
  SystemOptions& system(const std::string& name);
  const SystemOptions& system(const std::string& name) const;
};

}  // namespace vti::baselines
