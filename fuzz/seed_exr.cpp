// Writes a few small depth maps as seeds for fuzz_exr (scripts/fuzz): the generated sequences'
// maps are hundreds of KB, which slows OpenEXR under ASan to a few inputs per second.
#include <cstdio>
#include <opencv2/core.hpp>
#include <string>

#include "core/common/error.hpp"
#include "core/io/image_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: seed_exr <folder>\n");
    return 2;
  }
  return vti::report_errors("seed_exr", [&] {
    const std::string dir = argv[1];
    cv::Mat flat(6, 8, CV_32FC1, cv::Scalar(4.5f));
    cv::Mat ramp(12, 16, CV_32FC1);
    for (int y = 0; y < ramp.rows; ++y)
      for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = y < 3 ? 0.f : 1.f + 0.25f * x;  // sky rows: 0
    vti::io::write_exr_depth(dir + "/flat.exr", flat);
    vti::io::write_exr_depth(dir + "/ramp.exr", ramp);
    vti::io::write_exr_depth(dir + "/one.exr", cv::Mat(1, 1, CV_32FC1, cv::Scalar(2.f)));
    return 0;
  });
}
