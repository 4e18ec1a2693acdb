// Images: PNG depth by content (not by name), TIFF 16-bit, OpenEXR float depth, expectations.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "core/common/error.hpp"
#include "core/common/source_dir.hpp"
#include "core/io/image_io.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace vti::io {
namespace {

using test::expect_error;
using test::write_text_file;

cv::Mat pattern(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(CV_MAT_DEPTH(type) == CV_16U ? 16383 : 255));
  return m;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(ImageIo, PngRoundTripsKeepEverySample) {
  const std::string dir = test::temp_dir("image_png");
  cv::theRNG().state = 42;
  for (int type : {CV_8UC1, CV_8UC3, CV_16UC1}) {
    const cv::Mat m = pattern(48, 64, type);
    const std::string f = dir + "/img" + std::to_string(type) + ".png";
    write_png(f, m, 0);
    EXPECT_TRUE(identical(read_image(f), m)) << type;
  }
}

TEST(ImageIo, DecodesByContentNotByName) {
  const std::string dir = test::temp_dir("image_content");
  const cv::Mat m = pattern(40, 30, CV_16UC1);
  write_png(dir + "/frame.tiff", m);  // a PNG named .tiff, like the shared thermal frames
  write_png(dir + "/frame.jpg", m);
  EXPECT_TRUE(identical(read_image(dir + "/frame.tiff"), m));
  EXPECT_TRUE(identical(read_image(dir + "/frame.jpg"), m));
  // And a real TIFF named .png.
  ASSERT_TRUE(cv::imwrite(dir + "/real.tiff", m));
  std::filesystem::rename(dir + "/real.tiff", dir + "/real.png");
  EXPECT_TRUE(identical(read_image(dir + "/real.png"), m));
}

TEST(ImageIo, ReadsTheRealThermalFrames) {
  VTI_REQUIRE_SHARED_DATA(png_tiff, "thermal_raw/fieldscale/video/0000.tiff");
  const cv::Mat a = read_image(png_tiff, {640, 512, CV_16U, 1});
  EXPECT_EQ(a.type(), CV_16UC1);
  VTI_REQUIRE_SHARED_DATA(png, "thermal_raw/fieldscale/thermal_14bit.png");
  const cv::Mat b = read_image(png, {640, 512, CV_16U, 1});
  double lo, hi;
  cv::minMaxLoc(b, &lo, &hi);
  EXPECT_EQ(lo, 73);  // MANIFEST: values 73-5331
  EXPECT_EQ(hi, 5331);
  VTI_REQUIRE_SHARED_DATA(tiff, "thermal_raw/flir_duo_pro_r/example_radiometric.tiff");
  const cv::Mat c = read_image(tiff, {640, 512, CV_16U, 1});
  cv::minMaxLoc(c, &lo, &hi);
  EXPECT_EQ(lo, 6743);  // MANIFEST: values 6743-7077
  EXPECT_EQ(hi, 7077);
  const cv::Mat f = read_grey_float(tiff);
  EXPECT_EQ(f.type(), CV_32FC1);
  cv::minMaxLoc(f, &lo, &hi);
  EXPECT_EQ(hi, 7077);  // counts kept, not rescaled
}

TEST(ImageIo, ReadsRealEurocImage) {
  VTI_REQUIRE_SHARED_DATA(f, "euroc/V1_01_micro/mav0/cam0/data/1403715273262142976.png");
  const cv::Mat m = read_image(f, {752, 480, CV_8U, 1});
  EXPECT_EQ(m.type(), CV_8UC1);
}

TEST(ImageIo, GreyFloatConvertsColourAndKeepsCounts) {
  const std::string dir = test::temp_dir("image_grey");
  cv::Mat bgr(4, 4, CV_8UC3, cv::Scalar(10, 20, 30));
  write_png(dir + "/bgr.png", bgr);
  const cv::Mat g = read_grey_float(dir + "/bgr.png");
  ASSERT_EQ(g.type(), CV_32FC1);
  EXPECT_NEAR(g.at<float>(0, 0), 0.114 * 10 + 0.587 * 20 + 0.299 * 30, 1.0);
  cv::Mat counts(4, 4, CV_16UC1, cv::Scalar(12345));
  write_png(dir + "/counts.png", counts);
  EXPECT_FLOAT_EQ(read_grey_float(dir + "/counts.png").at<float>(2, 3), 12345.f);
  // A channel expectation is the file's (3 here), not the grey result's.
  EXPECT_EQ(read_grey_float(dir + "/bgr.png", {0, 0, -1, 3}).channels(), 1);
  expect_error([&] { read_grey_float(dir + "/bgr.png", {0, 0, -1, 1}); }, dir + "/bgr.png", 0, "channels");
}

TEST(ImageIo, ExrDepthRoundTripIsBitExact) {
  const std::string dir = test::temp_dir("image_exr");
  cv::Mat d(37, 53, CV_32FC1);
  cv::randu(d, 0.1f, 80.f);
  d.at<float>(0, 0) = 0.f;  // "no surface"
  d.at<float>(5, 7) = 1e-7f;
  write_exr_depth(dir + "/depth.exr", d);
  const cv::Mat r = read_exr_depth(dir + "/depth.exr");
  EXPECT_TRUE(identical(r, d));
  expect_error([&] { read_image(dir + "/depth.exr"); }, dir + "/depth.exr");
}

TEST(ImageIoBadInput, MissingAndUndecodableFiles) {
  const std::string dir = test::temp_dir("image_bad");
  expect_error([&] { read_image(dir + "/none.png"); }, dir + "/none.png");
  expect_error([&] { read_exr_depth(dir + "/none.exr"); }, dir + "/none.exr");
  const std::string junk = write_text_file(dir + "/junk.png", "this is not an image");
  expect_error([&] { read_image(junk); }, junk);
  expect_error([&] { read_exr_depth(junk); }, junk);
  // A truncated PNG: valid magic, cut body.
  write_png(dir + "/full.png", pattern(64, 64, CV_8UC1), 0);
  std::ifstream in(dir + "/full.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = write_text_file(dir + "/cut.png", bytes.substr(0, 60));
  expect_error([&] { read_image(cut); }, cut);
  // An 83-byte EXR whose attribute claims 1.9 GB (fuzz_exr): refused before OpenEXR allocates it.
  const std::string huge = vti::source_dir() + "/tests/io/fuzz_regressions/exr/attribute_size_past_file.exr";
  try {
    read_exr_depth(huge);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("attribute runs past the end"), std::string::npos) << e.what();
  }
  // A truncated header, and a valid one cut in the middle of its pixel data.
  write_exr_depth(dir + "/full.exr", cv::Mat(12, 16, CV_32FC1, cv::Scalar(3.f)));
  std::ifstream ein(dir + "/full.exr", std::ios::binary);
  const std::string exr((std::istreambuf_iterator<char>(ein)), std::istreambuf_iterator<char>());
  expect_error([&] { read_exr_depth(write_text_file(dir + "/head.exr", exr.substr(0, 20))); }, dir + "/head.exr");
  expect_error([&] { read_exr_depth(write_text_file(dir + "/cut.exr", exr.substr(0, exr.size() - 8))); }, dir + "/cut.exr");
}

TEST(ImageIoBadInput, WrongSizeBitDepthOrChannels) {
  const std::string dir = test::temp_dir("image_expect");
  write_png(dir + "/rgb8.png", cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::string f = dir + "/rgb8.png";
  expect_error([&] { read_image(f, {640, 0, -1, 0}); }, f, 0, "width");
  expect_error([&] { read_image(f, {64, 512, -1, 0}); }, f, 0, "height");
  std::string msg = expect_error([&] { read_image(f, {64, 48, CV_16U, 0}); }, f, 0, "bit depth");
  EXPECT_NE(msg.find("16-bit"), std::string::npos) << msg;
  expect_error([&] { read_image(f, {64, 48, CV_8U, 1}); }, f, 0, "channels");
  EXPECT_NO_THROW(read_image(f, {64, 48, CV_8U, 3}));
  expect_error([&] { read_grey_float(f, {0, 0, CV_16U, 0}); }, f, 0, "bit depth");
  // Writers refuse what PNG/EXR cannot hold.
  expect_error([&] { write_png(dir + "/f.png", cv::Mat(4, 4, CV_32FC1)); }, dir + "/f.png", 0, "bit depth");
  expect_error([&] { write_exr_depth(dir + "/d.exr", cv::Mat(4, 4, CV_16UC1)); }, dir + "/d.exr");
}

}  // namespace
}  // namespace vti::io
