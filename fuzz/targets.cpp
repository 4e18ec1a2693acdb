#include "fuzz/targets.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <vector>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/estimator/options.hpp"
#include "core/io/asl.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/png_decode.hpp"
#include "core/io/tum.hpp"

namespace vti::fuzz {

namespace {

// The readers take paths (their errors name the file): each input is written to a per-process
// file, on the RAM disk where there is one.
std::string input_file(const std::string& name, const std::string& bytes) {
  const char* tmp = std::getenv("TMPDIR");
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp ? tmp : "/tmp");
  const std::string path = dir + "/vti_fuzz_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const vti::Error&) {
  }
}

std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

void asl(const uint8_t* data, size_t size) {
  const std::string p = input_file("data.csv", text(data, size));
  expect_clean([&] { io::read_camera_csv(p); });
  expect_clean([&] { io::read_imu_csv(p); });
  expect_clean([&] { io::read_asl_groundtruth(p); });
  expect_clean([&] { io::read_exposure_csv(p); });
  expect_clean([&] { io::read_nuc_csv(p); });
  expect_clean([&] { io::read_stamp_csv(p); });
}

// The camchain file, optionally followed by "\n#---imu---\n" and the imu.yaml (else a valid one).
void kalibr(const uint8_t* data, size_t size) {
  const std::string in = text(data, size), marker = "\n#---imu---\n";
  const size_t split = in.find(marker);
  const std::string imu = split == std::string::npos
                              ? "imu0:\n  accelerometer_noise_density: 0.002\n  accelerometer_random_walk: 0.0003\n"
                                "  gyroscope_noise_density: 0.00017\n  gyroscope_random_walk: 0.00002\n"
                                "  update_rate: 200.0\n  rostopic: /imu0\n"
                              : in.substr(split + marker.size());
  const std::string cam_path = input_file("camchain.yaml", in.substr(0, split));
  const std::string imu_path = input_file("imu.yaml", imu);
  expect_clean([&] { io::read_kalibr(cam_path, imu_path); });
  expect_clean([&] { io::read_asl_camera_yaml(cam_path, "cam0"); });
  expect_clean([&] { io::read_asl_imu_yaml(cam_path); });
}

void tum(const uint8_t* data, size_t size) {
  const std::string p = input_file("traj.tum", text(data, size));
  expect_clean([&] { io::read_tum(p); });
  expect_clean([&] { io::read_tum(p, {false, true, true}); });
}

// With the estimator's options: every section and range check. "extends" may name any file.
void config(const uint8_t* data, size_t size) {
  const std::string p = input_file("config.json", text(data, size));
  expect_clean([&] { config::load_file<estimator::EstimatorOptions>(p); });
}

// The own decoder on raw bytes (colour and grey paths), then the reader around it (sniffing,
// OpenCV's fallback, the expectation check).
void png(const uint8_t* data, size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  for (bool grey : {false, true}) {
    const auto m = io::decode_png_fast(bytes, grey);
    if (m && !m->empty()) {  // a decoded image is a whole matrix: touch its last byte
      volatile unsigned char last = m->data[m->total() * m->elemSize() - 1];
      (void)last;
    }
  }
  const std::string p = input_file("image.png", text(data, size));
  expect_clean([&] { io::read_grey_image(p, {320, 256, CV_8U, 0}); });
}

void exr(const uint8_t* data, size_t size) {
  const std::string p = input_file("depth.exr", text(data, size));
  expect_clean([&] { io::read_exr_depth(p); });
}

}  // namespace

const std::map<std::string, Target>& targets() {
  static const std::map<std::string, Target> t{{"asl", asl}, {"kalibr", kalibr}, {"tum", tum},
                                               {"config", config}, {"png", png}, {"exr", exr}};
  return t;
}

}  // namespace vti::fuzz
