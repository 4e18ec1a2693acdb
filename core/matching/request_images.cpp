#include "core/matching/request_images.hpp"

#include <opencv2/imgproc.hpp>

#include "core/io/image_io.hpp"

namespace vti::matching {

cv::Mat read_grey_8u(const std::string& path) {
  cv::Mat m = io::read_image(path);
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  if (m.depth() != CV_8U) m.convertTo(m, CV_8U, 1.0 / 256.0);
  return m;
}

cv::Mat read_matcher_image(const std::string& path, Modality modality, thermal::Fieldscale& fieldscale) {
  return modality == Modality::kThermal ? fieldscale.process(io::read_image(path)) : read_grey_8u(path);
}

}  // namespace vti::matching
