// The libdeflate PNG decoder: the same pixels as OpenCV's on every layout it takes, every PNG
// filter undone (hand-built files), and everything else left to OpenCV.
#include <gtest/gtest.h>
#include <libdeflate.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/io/image_io.hpp"
#include "core/io/png_decode.hpp"
#include "core/common/error.hpp"
#include "tests/support/test_support.hpp"

namespace vti::io {
namespace {

using Bytes = std::vector<unsigned char>;

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// What read_image makes of OpenCV's decode (alpha dropped).
cv::Mat opencv_decode(const Bytes& png) {
  cv::Mat m = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  return m;
}

// Smooth ramps plus noise: the filters predict well, so an adaptive encoder uses all of them.
cv::Mat test_image(int type, uint32_t seed) {
  const int rows = 37, cols = 53;
  const double top = CV_MAT_DEPTH(type) == CV_16U ? 65535.0 : 255.0;
  cv::Mat m(rows, cols, type);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  const int ch = CV_MAT_CN(type);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      for (int c = 0; c < ch; ++c) {
        const double v = top * std::clamp(0.5 + 0.4 * std::sin(0.11 * x * (c + 1) + 0.07 * y) + noise(rng), 0.0, 1.0);
        if (CV_MAT_DEPTH(type) == CV_16U)
          m.ptr<uint16_t>(y)[x * ch + c] = static_cast<uint16_t>(v);
        else
          m.ptr<uint8_t>(y)[x * ch + c] = static_cast<uint8_t>(v);
      }
  return m;
}

TEST(PngFastDecoder, EqualsOpenCvOnEveryLayoutAndEncoderSetting) {
  const std::vector<std::vector<int>> settings = {
      {},                                                                  // OpenCV's speed path (SUB, level 1)
      {cv::IMWRITE_PNG_COMPRESSION, 9},                                    // libpng's adaptive filter per row
      {cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY}};  // the sequence writer's
  int checked = 0;
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4})
    for (const auto& params : settings) {
      Bytes png;
      ASSERT_TRUE(cv::imencode(".png", test_image(type, 7 + checked), png, params));
      const std::optional<cv::Mat> fast = decode_png_fast(png);
      ASSERT_TRUE(fast.has_value()) << "type " << type << " setting " << checked % 3;
      EXPECT_TRUE(identical(*fast, opencv_decode(png))) << "type " << type << " setting " << checked % 3;
      ++checked;
    }
  EXPECT_EQ(checked, 18);
}

TEST(PngFastDecoder, GreyOutputIsOpenCvsColourToGrey) {
  // Every 8-bit colour once (4096 x 4096 pixels), then noise with alpha.
  for (int type : {CV_8UC3, CV_8UC4}) {
    cv::Mat colour(type == CV_8UC3 ? 4096 : 64, type == CV_8UC3 ? 4096 : 96, type);
    if (type == CV_8UC3) {
      for (int i = 0; i < 4096 * 4096; ++i)
        for (int c = 0; c < 3; ++c) colour.data[3 * i + c] = static_cast<unsigned char>(i >> (8 * c));
    } else {
      cv::randu(colour, cv::Scalar::all(0), cv::Scalar::all(256));
    }
    Bytes png;
    ASSERT_TRUE(cv::imencode(".png", colour, png));
    cv::Mat expected;
    cv::cvtColor(opencv_decode(png), expected, cv::COLOR_BGR2GRAY);
    const std::optional<cv::Mat> grey = decode_png_fast(png, true);
    ASSERT_TRUE(grey.has_value()) << type;
    EXPECT_TRUE(identical(*grey, expected)) << type;
  }
  // 16-bit colour and grey files are not converted by the decoder (read_grey_image does it).
  Bytes png16;
  ASSERT_TRUE(cv::imencode(".png", test_image(CV_16UC3, 9), png16));
  const std::optional<cv::Mat> colour16 = decode_png_fast(png16, true);
  ASSERT_TRUE(colour16.has_value());
  EXPECT_EQ(colour16->channels(), 3);
  Bytes grey8;
  ASSERT_TRUE(cv::imencode(".png", test_image(CV_8UC1, 10), grey8));
  EXPECT_TRUE(identical(*decode_png_fast(grey8, true), opencv_decode(grey8)));
}

TEST(ImageIo, ReadGreyImageConvertsEveryFormatAsOpenCvDoes) {
  const std::string dir = test::temp_dir("image_read_grey");
  cv::Mat colour8(40, 50, CV_8UC3), colour16 = test_image(CV_16UC3, 11);
  cv::randu(colour8, cv::Scalar::all(0), cv::Scalar::all(256));
  const std::vector<std::pair<std::string, cv::Mat>> files = {
      {"c8.png", colour8}, {"c16.png", colour16}, {"c8.tiff", colour8}, {"g16.png", test_image(CV_16UC1, 12)}};
  for (const auto& [name, image] : files) {
    const std::string path = dir + "/" + name;
    ASSERT_TRUE(cv::imwrite(path, image)) << name;
    cv::Mat expected = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (expected.channels() == 3) cv::cvtColor(expected, expected, cv::COLOR_BGR2GRAY);
    const cv::Mat grey = read_grey_image(path);
    EXPECT_EQ(grey.channels(), 1) << name;
    EXPECT_TRUE(identical(grey, expected)) << name;
  }
  EXPECT_THROW(read_grey_image(dir + "/missing.png"), Error);
}

void put32(Bytes& b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
}

void add_chunk(Bytes& png, const char* type, const Bytes& data) {
  put32(png, static_cast<uint32_t>(data.size()));
  Bytes typed(type, type + 4);
  typed.insert(typed.end(), data.begin(), data.end());
  png.insert(png.end(), typed.begin(), typed.end());
  put32(png, libdeflate_crc32(0, typed.data(), typed.size()));
}

Bytes zlib_compress(const Bytes& raw) {
  libdeflate_compressor* c = libdeflate_alloc_compressor(6);
  Bytes out(libdeflate_zlib_compress_bound(c, raw.size()));
  out.resize(libdeflate_zlib_compress(c, raw.data(), raw.size(), out.data(), out.size()));
  libdeflate_free_compressor(c);
  return out;
}

struct HandMade {
  uint32_t width = 19, height = 11;
  int bit_depth = 8, colour_type = 2, interlace = 0;
  Bytes extra_chunk_type, extra_chunk;  // one chunk before IDAT, when its type is set
};

int bytes_per_pixel(const HandMade& h) { return (h.colour_type == 2 ? 3 : 1) * h.bit_depth / 8; }

// Predictor of the PNG spec (section 9.2) from left a, up b and upper-left c.
int predict(int filter, int a, int b, int c) {
  switch (filter) {
    case 1: return a;
    case 2: return b;
    case 3: return (a + b) / 2;
    case 4: {
      const int p = a + b - c;
      const int da = std::abs(p - a), db = std::abs(p - b), dc = std::abs(p - c);
      return da <= db && da <= dc ? a : (db <= dc ? b : c);
    }
    default: return 0;
  }
}

// Rows of random samples, row y filtered with filter y % 5; returns the PNG file.
Bytes build_png(const HandMade& h, const Bytes& samples) {
  const size_t bpp = static_cast<size_t>(bytes_per_pixel(h)), row = h.width * bpp;
  Bytes filtered;
  for (uint32_t y = 0; y < h.height; ++y) {
    const int filter = static_cast<int>(y % 5);
    filtered.push_back(static_cast<unsigned char>(filter));
    for (size_t i = 0; i < row; ++i) {
      const int a = i >= bpp ? samples[y * row + i - bpp] : 0;
      const int b = y > 0 ? samples[(y - 1) * row + i] : 0;
      const int c = y > 0 && i >= bpp ? samples[(y - 1) * row + i - bpp] : 0;
      filtered.push_back(static_cast<unsigned char>(samples[y * row + i] - predict(filter, a, b, c)));
    }
  }
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  put32(ihdr, h.width);
  put32(ihdr, h.height);
  for (int v : {h.bit_depth, h.colour_type, 0, 0, h.interlace}) ihdr.push_back(static_cast<unsigned char>(v));
  add_chunk(png, "IHDR", ihdr);
  if (!h.extra_chunk_type.empty())
    add_chunk(png, reinterpret_cast<const char*>(h.extra_chunk_type.data()), h.extra_chunk);
  add_chunk(png, "IDAT", zlib_compress(filtered));
  add_chunk(png, "IEND", {});
  return png;
}

Bytes random_samples(const HandMade& h, uint32_t seed) {
  std::mt19937 rng(seed);
  Bytes s(h.width * h.height * static_cast<size_t>(bytes_per_pixel(h)));
  for (auto& v : s) v = static_cast<unsigned char>(rng());
  return s;
}

// The image the samples mean, built directly (PNG order RGB, big-endian 16-bit).
cv::Mat expected_image(const HandMade& h, const Bytes& s) {
  if (h.bit_depth == 16) {
    cv::Mat m(static_cast<int>(h.height), static_cast<int>(h.width), CV_16UC1);
    for (int i = 0; i < static_cast<int>(m.total()); ++i)
      m.ptr<uint16_t>()[i] = static_cast<uint16_t>(s[2 * i] << 8 | s[2 * i + 1]);
    return m;
  }
  cv::Mat m(static_cast<int>(h.height), static_cast<int>(h.width), CV_8UC3);
  for (int i = 0; i < static_cast<int>(m.total()); ++i)
    for (int c = 0; c < 3; ++c) m.ptr<uint8_t>()[3 * i + c] = s[3 * i + 2 - c];
  return m;
}

TEST(PngFastDecoder, UndoesEachOfTheFiveFiltersInHandBuiltFiles) {
  for (const auto& [depth, colour] : {std::pair{8, 2}, std::pair{16, 0}}) {
    HandMade h;
    h.bit_depth = depth;
    h.colour_type = colour;
    const Bytes samples = random_samples(h, 3);
    const Bytes png = build_png(h, samples);
    const cv::Mat truth = expected_image(h, samples);
    const std::optional<cv::Mat> fast = decode_png_fast(png);
    ASSERT_TRUE(fast.has_value()) << depth;
    EXPECT_TRUE(identical(*fast, truth)) << depth;
    EXPECT_TRUE(identical(opencv_decode(png), truth)) << depth << ": the hand-built file itself is wrong";
  }
}

TEST(PngFastDecoder, LeavesOtherPngsAndBrokenStreamsToOpenCv) {
  HandMade plain;
  const Bytes samples = random_samples(plain, 5);
  const Bytes good = build_png(plain, samples);
  ASSERT_TRUE(decode_png_fast(good).has_value());

  HandMade interlaced = plain;
  interlaced.interlace = 1;
  EXPECT_FALSE(decode_png_fast(build_png(interlaced, samples)).has_value());
  HandMade transparent = plain;
  transparent.extra_chunk_type = {'t', 'R', 'N', 'S'};
  transparent.extra_chunk = {0, 1, 0, 2, 0, 3};
  EXPECT_FALSE(decode_png_fast(build_png(transparent, samples)).has_value());
  HandMade palette = plain;  // colour type 3: one byte per pixel, as grey
  palette.colour_type = 0;
  const Bytes indices = random_samples(palette, 5);
  palette.colour_type = 3;
  EXPECT_FALSE(decode_png_fast(build_png(palette, indices)).has_value());
  HandMade annotated = plain;  // metadata chunks are skipped
  annotated.extra_chunk_type = {'t', 'E', 'X', 't'};
  annotated.extra_chunk = {'k', 0, 'v'};
  EXPECT_TRUE(decode_png_fast(build_png(annotated, samples)).has_value());

  // IDAT sits after the 8-byte signature and IHDR's 25 bytes: length, type, then its data.
  const size_t idat_data = 8 + 25 + 8;
  Bytes bad_crc = good;
  bad_crc[idat_data + 5] ^= 0x10;
  EXPECT_FALSE(decode_png_fast(bad_crc).has_value());
  const Bytes truncated(good.begin(), good.end() - 20);
  EXPECT_FALSE(decode_png_fast(truncated).has_value());
  // A stream that inflates to the wrong size, with a valid chunk CRC: the header promises one
  // more row than the data holds.
  Bytes short_stream = build_png(plain, samples);
  short_stream[8 + 8 + 7] = static_cast<unsigned char>(plain.height + 1);
  const uint32_t crc = libdeflate_crc32(0, &short_stream[8 + 4], 17);
  for (int k = 0; k < 4; ++k) short_stream[8 + 8 + 13 + k] = static_cast<unsigned char>(crc >> (24 - 8 * k));
  EXPECT_FALSE(decode_png_fast(short_stream).has_value());

  // read_image keeps OpenCV's verdict on what the fast path refuses.
  const std::string dir = test::temp_dir("png_fast_fallback");
  const std::string broken = dir + "/truncated.png";
  std::ofstream(broken, std::ios::binary).write(reinterpret_cast<const char*>(truncated.data()),
                                                static_cast<std::streamsize>(truncated.size()));
  EXPECT_THROW(read_image(broken), Error);
  const std::string fine = dir + "/fine.png";
  std::ofstream(fine, std::ios::binary).write(reinterpret_cast<const char*>(good.data()),
                                              static_cast<std::streamsize>(good.size()));
  EXPECT_TRUE(identical(read_image(fine), expected_image(plain, samples)));
}

TEST(PngFastDecoder, RealSensorFilesDecodeAsOpenCvDecodesThem) {
  const std::vector<std::string> files = {
      test::shared_data("thermal_raw/fieldscale/thermal_14bit.png"),
      test::shared_data("euroc/V1_01_micro/mav0/cam0/data/1403715273262142976.png")};
  int checked = 0;
  for (const auto& f : files) {
    if (f.empty()) continue;
    std::ifstream in(f, std::ios::binary);
    const Bytes png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::optional<cv::Mat> fast = decode_png_fast(png);
    ASSERT_TRUE(fast.has_value()) << f;
    EXPECT_TRUE(identical(*fast, opencv_decode(png))) << f;
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "../shared/data not found";
}

}  // namespace
}  // namespace vti::io
