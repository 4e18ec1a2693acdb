// Timing figures for reading sensor PNGs (printed, never asserted): OpenCV's decoder against
// the libdeflate one read_image uses (core/io/png_decode.hpp), interleaved on the same files in
// the same run, every frame checked for identical pixels.
// Usage: bench_image_io <camera data folder>... [--frames N=60] [--rounds R=5]
// Prints per folder the median over rounds of the mean ms per image, and the ratio.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "core/common/allocator.hpp"
#include "core/io/png_decode.hpp"

namespace fs = std::filesystem;

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  vti::keep_freed_memory_in_process();
  std::vector<std::string> folders;
  size_t frames = 60;
  int rounds = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      frames = static_cast<size_t>(std::atoi(argv[++i]));
    } else if (a == "--rounds" && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else {
      folders.push_back(a);
    }
  }
  if (folders.empty()) {
    std::fprintf(stderr, "usage: bench_image_io <camera data folder>... [--frames N] [--rounds R]\n");
    return 2;
  }
  cv::setNumThreads(1);
  for (const auto& folder : folders) {
    std::vector<std::string> paths;
    for (const auto& e : fs::directory_iterator(folder))
      if (e.path().extension() == ".png") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
    if (paths.size() > frames) paths.resize(frames);
    if (paths.empty()) {
      std::fprintf(stderr, "%s: no PNG files\n", folder.c_str());
      return 2;
    }
    std::vector<std::vector<unsigned char>> files;
    for (const auto& p : paths) {
      std::ifstream in(p, std::ios::binary);
      files.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    int mismatches = 0, refused = 0;
    std::vector<double> opencv_ms, fast_ms;
    for (int r = 0; r < rounds; ++r) {
      double t0 = now_ms();
      std::vector<cv::Mat> reference;
      for (const auto& f : files) reference.push_back(cv::imdecode(f, cv::IMREAD_UNCHANGED));
      double t1 = now_ms();
      for (size_t k = 0; k < files.size(); ++k) {
        const auto fast = vti::io::decode_png_fast(files[k]);
        if (!fast) {
          ++refused;
        } else if (r == 0 && (fast->size() != reference[k].size() || fast->type() != reference[k].type() ||
                              cv::norm(*fast, reference[k], cv::NORM_INF) != 0)) {
          ++mismatches;
        }
      }
      double t2 = now_ms();
      opencv_ms.push_back((t1 - t0) / files.size());
      fast_ms.push_back((t2 - t1) / files.size());
    }
    const cv::Mat first = cv::imdecode(files[0], cv::IMREAD_UNCHANGED);
    std::printf("%s: %zu images %dx%d, %d channel(s), %d-bit\n", folder.c_str(), files.size(), first.cols,
                first.rows, first.channels(), first.depth() == CV_16U ? 16 : 8);
    std::printf("  cv::imdecode     %.2f ms/image (median of %d rounds)\n", median(opencv_ms), rounds);
    std::printf("  decode_png_fast  %.2f ms/image   ratio %.2f   refused %d, pixel mismatches %d\n", median(fast_ms),
                median(opencv_ms) / median(fast_ms), refused, mismatches);
    if (mismatches > 0) return 1;
  }
  return 0;
}
