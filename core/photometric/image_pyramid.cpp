#include "core/photometric/image_pyramid.hpp"

#include "core/common/error.hpp"

namespace vti::photometric {

int pyramid_levels(int w, int h, int max_levels, int min_pixels) {
  int n = 1;
  while (n < max_levels && w % 2 == 0 && h % 2 == 0 && static_cast<long>(w) * h > min_pixels) {
    w /= 2;
    h /= 2;
    ++n;
  }
  return n;
}

IntensityImage IntensityImage::of(const cv::Mat& img) {
  require(img.type() == CV_32FC1 && img.isContinuous(), "IntensityImage::of expects a continuous CV_32FC1 image");
  return IntensityImage{img.cols, img.rows, img.ptr<float>(0)};
}

GradientImage make_gradient_image(const cv::Mat& img) {
  require(img.type() == CV_32FC1, "make_gradient_image expects CV_32FC1");
  const cv::Mat dense = img.isContinuous() ? img : img.clone();
  const IntensityImage view = IntensityImage::of(dense);
  GradientImage g;
  g.w = img.cols;
  g.h = img.rows;
  g.data.resize(static_cast<size_t>(g.w) * g.h);
  for (int y = 0; y < g.h; ++y) {
    Eigen::Vector3f* out = &g.data[static_cast<size_t>(y) * g.w];
    if (y == 0 || y == g.h - 1 || g.w < 3) {
      for (int x = 0; x < g.w; ++x) out[x] = view.at(x, y);
      continue;
    }
    // The row's inner pixels without at()'s edge tests (the same values).
    const float* row = view.data + static_cast<size_t>(y) * g.w;
    out[0] = view.at(0, y);
    for (int x = 1; x < g.w - 1; ++x) out[x] = IntensityImage::interior(row + x, g.w);
    out[g.w - 1] = view.at(g.w - 1, y);
  }
  return g;
}

ImagePyramid ImagePyramid::build(const cv::Mat& grey_f32, int max_levels, int min_pixels) {
  require(grey_f32.type() == CV_32FC1 && !grey_f32.empty(), "ImagePyramid::build expects a CV_32FC1 image");
  ImagePyramid p;
  const int n = pyramid_levels(grey_f32.cols, grey_f32.rows, max_levels, min_pixels);
  cv::Mat cur = grey_f32.isContinuous() ? grey_f32 : grey_f32.clone();
  for (int l = 0; l < n; ++l) {
    p.images_.push_back(cur);
    p.levels_.push_back(make_gradient_image(cur));
    if (l + 1 == n) break;
    cv::Mat next(cur.rows / 2, cur.cols / 2, CV_32FC1);
    for (int y = 0; y < next.rows; ++y) {
      const float* a = cur.ptr<float>(2 * y);
      const float* b = cur.ptr<float>(2 * y + 1);
      float* o = next.ptr<float>(y);
      for (int x = 0; x < next.cols; ++x)
        o[x] = 0.25f * (a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1]);
    }
    cur = next;
  }
  return p;
}

}  // namespace vti::photometric
