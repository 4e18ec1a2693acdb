#include "core/io/image_io.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/common/error.hpp"
#include "core/io/csv.hpp"
#include "core/io/png_decode.hpp"

namespace fs = std::filesystem;

namespace vti::io {

namespace {

enum class Format { kPng, kJpeg, kTiff, kExr, kUnknown };

Format sniff(const std::vector<unsigned char>& b) {
  auto starts = [&](std::initializer_list<unsigned char> m) {
    if (b.size() < m.size()) return false;
    size_t i = 0;
    for (unsigned char c : m)
      if (b[i++] != c) return false;
    return true;
  };
  if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return Format::kPng;
  if (starts({0xff, 0xd8, 0xff})) return Format::kJpeg;
  if (starts({'I', 'I', 0x2a, 0x00}) || starts({'M', 'M', 0x00, 0x2a})) return Format::kTiff;
  if (starts({0x76, 0x2f, 0x31, 0x01})) return Format::kExr;
  return Format::kUnknown;
}

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "8-bit";
    case CV_16U: return "16-bit";
    case CV_32F: return "32-bit float";
    default: return "depth code " + std::to_string(depth);
  }
}

std::vector<unsigned char> slurp(const std::string& path) {
  require(fs::is_regular_file(path), "image file not found", {path});
  std::ifstream in(path, std::ios::binary);
  require(in.good(), "cannot open image file", {path});
  // One read of the file's size (a byte-wise stream iterator cost a few % of a real-time run).
  std::vector<unsigned char> bytes(static_cast<size_t>(fs::file_size(path)));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  require(in.gcount() == static_cast<std::streamsize>(bytes.size()), "cannot read image file", {path});
  return bytes;
}

void check_expectation(const std::string& path, const cv::Mat& m, const ImageExpectation& e) {
  if (e.width > 0 && m.cols != e.width)
    throw Error("image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", expected width " +
                    std::to_string(e.width),
                {path, 0, "width"});
  if (e.height > 0 && m.rows != e.height)
    throw Error("image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", expected height " +
                    std::to_string(e.height),
                {path, 0, "height"});
  if (e.depth >= 0 && m.depth() != e.depth)
    throw Error("image is " + depth_name(m.depth()) + ", expected " + depth_name(e.depth), {path, 0, "bit depth"});
  if (e.channels > 0 && m.channels() != e.channels)
    throw Error("image has " + std::to_string(m.channels()) + " channels, expected " + std::to_string(e.channels),
                {path, 0, "channels"});
}

// The file's samples, 1 or 3 channels (alpha dropped); with `to_grey` the fast PNG path may
// already deliver 8-bit colour as grey.
cv::Mat decode_file(const std::string& path, bool to_grey) {
  const std::vector<unsigned char> bytes = slurp(path);
  const Format f = sniff(bytes);
  if (f == Format::kUnknown) throw Error("unrecognised image content (not PNG, JPEG or TIFF)", {path});
  if (f == Format::kExr) throw Error("an OpenEXR file; read it with read_exr_depth", {path});
  // imdecode decides the codec from the bytes, so a PNG named .tiff decodes as the PNG it is.
  // Sensor PNGs take the faster decoder first (same pixels; png_decode.hpp).
  std::optional<cv::Mat> fast;
  if (f == Format::kPng) fast = decode_png_fast(bytes, to_grey);
  cv::Mat m = fast ? std::move(*fast) : cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw Error("cannot decode image (corrupt or truncated file)", {path});
  if (m.depth() != CV_8U && m.depth() != CV_16U)
    throw Error("unsupported sample type " + depth_name(m.depth()) + " (8- or 16-bit expected)", {path, 0, "bit depth"});
  if (m.channels() == 4) {
    cv::Mat bgr;
    cv::cvtColor(m, bgr, cv::COLOR_BGRA2BGR);  // alpha carries nothing for us
    m = bgr;
  } else if (m.channels() != 1 && m.channels() != 3) {
    throw Error("unsupported channel count " + std::to_string(m.channels()), {path, 0, "channels"});
  }
  return m;
}

// 3-channel (BGR) samples to one grey channel; grey passes through.
cv::Mat to_grey(const cv::Mat& m) {
  if (m.channels() != 3) return m;
  cv::Mat g;
  cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
  return g;
}

// OpenEXR allocates what an attribute's size field claims before it reads the bytes, so an
// 83-byte file could make it reserve (and ASan fill) gigabytes. Checks that every attribute of
// the first header lies inside the file: name\0 type\0 int32 size, data; a 0 byte ends it.
bool exr_header_fits(const std::vector<unsigned char>& b) {
  size_t p = 8;  // magic and version
  auto cstring = [&](size_t* at) {
    for (size_t k = 0; *at + k < b.size() && k < 256; ++k)
      if (b[*at + k] == 0) {
        *at += k + 1;
        return k > 0;
      }
    return false;
  };
  while (p < b.size()) {
    if (b[p] == 0) return true;
    if (!cstring(&p) || !cstring(&p) || p + 4 > b.size()) return false;
    const uint32_t size = uint32_t{b[p]} | uint32_t{b[p + 1]} << 8 | uint32_t{b[p + 2]} << 16 | uint32_t{b[p + 3]} << 24;
    p += 4;
    if (size > b.size() - p) return false;
    p += size;
  }
  return false;
}

}  // namespace

cv::Mat read_image(const std::string& path, const ImageExpectation& expect) {
  cv::Mat m = decode_file(path, false);
  check_expectation(path, m, expect);
  return m;
}

cv::Mat read_grey_image(const std::string& path, const ImageExpectation& expect) {
  cv::Mat m = decode_file(path, true);
  // The fast path may already deliver colour as grey: the channel count is checked on the file's
  // own terms only when it kept them.
  ImageExpectation e = expect;
  if (m.channels() == 1 && e.channels == 3) e.channels = 0;
  check_expectation(path, m, e);
  return to_grey(m);
}

cv::Mat read_grey_float(const std::string& path, const ImageExpectation& expect) {
  // The expectation (channels included) applies to the file, before the conversion.
  cv::Mat f;
  to_grey(read_image(path, expect)).convertTo(f, CV_32F);  // 16-bit counts are kept as counts
  return f;
}

void write_png(const std::string& path, const cv::Mat& image, int compression) {
  require(!image.empty(), "refusing to write an empty image", {path});
  require(image.depth() == CV_8U || image.depth() == CV_16U,
          "PNG needs 8- or 16-bit samples, got " + depth_name(image.depth()), {path, 0, "bit depth"});
  require(image.channels() == 1 || image.channels() == 3 || image.channels() == 4,
          "PNG needs 1, 3 or 4 channels, got " + std::to_string(image.channels()), {path, 0, "channels"});
  std::vector<unsigned char> buf;
  // Without a level OpenCV takes its speed path: SUB filter and deflate level 1 (an explicit level
  // switches libpng to trying every filter per row). Huffman-only coding then skips the match
  // search, which finds almost nothing in noisy sensor images: about 30 % faster than run-length
  // matching at the same size (measured on generated RGB and TIR frames).
  const std::vector<int> params =
      compression == kPngFast
          ? std::vector<int>{cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY}
          : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, std::clamp(compression, 0, 9)};
  require(cv::imencode(".png", image, buf, params), "PNG encoding failed", {path});
  ensure_parent_dir(path);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  require(out.good(), "cannot open file for writing", {path});
  out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  require(out.good(), "write failed", {path});
}

void write_exr_depth(const std::string& path, const cv::Mat& depth_f32) {
  require(!depth_f32.empty(), "refusing to write an empty depth map", {path});
  require(depth_f32.type() == CV_32FC1, "depth map must be single-channel float32", {path, 0, "type"});
  ensure_parent_dir(path);
  const cv::Mat m = depth_f32.isContinuous() ? depth_f32 : depth_f32.clone();
  try {
    Imf::Header header(m.cols, m.rows);
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::OutputFile file(path.c_str(), header);
    Imf::FrameBuffer fb;
    fb.insert("Z", Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(m.ptr<float>())),
                              sizeof(float), sizeof(float) * m.cols));
    file.setFrameBuffer(fb);
    file.writePixels(m.rows);
  } catch (const std::exception& e) {
    throw Error(std::string("OpenEXR write failed: ") + e.what(), {path});
  }
}

cv::Mat read_exr_depth(const std::string& path) {
  require(fs::is_regular_file(path), "depth file not found", {path});
  const std::vector<unsigned char> bytes = slurp(path);
  require(sniff(bytes) == Format::kExr, "not an OpenEXR file", {path});
  require(exr_header_fits(bytes), "corrupt OpenEXR header (an attribute runs past the end of the file)", {path});
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    // In 64 bits: a corrupt window overflows int. More than 2^26 pixels is no depth map.
    const int64_t w64 = int64_t{dw.max.x} - dw.min.x + 1, h64 = int64_t{dw.max.y} - dw.min.y + 1;
    if (w64 <= 0 || h64 <= 0 || w64 * h64 > (int64_t{1} << 26))
      throw Error("data window of " + std::to_string(w64) + "x" + std::to_string(h64) + " pixels", {path, 0, "dataWindow"});
    const int w = static_cast<int>(w64), h = static_cast<int>(h64);
    const Imf::ChannelList& channels = file.header().channels();
    // Our writer names the channel "Z"; a single-channel file from another tool is read as depth too.
    std::string name = "Z";
    if (!channels.findChannel("Z")) {
      int count = 0;
      for (auto it = channels.begin(); it != channels.end(); ++it, ++count) name = it.name();
      if (count != 1) throw Error("no 'Z' channel and not a single-channel file", {path, 0, "Z"});
    }
    cv::Mat m(h, w, CV_32FC1, cv::Scalar(0));
    Imf::FrameBuffer fb;
    // Slice base is offset so that the data window's origin lands on m(0, 0). The offset stays
    // signed: times sizeof it became unsigned and wrapped for a negative origin (fuzz_exr, UBSan).
    const ptrdiff_t origin = (static_cast<ptrdiff_t>(dw.min.x) + static_cast<ptrdiff_t>(dw.min.y) * w) *
                             static_cast<ptrdiff_t>(sizeof(float));
    char* base = reinterpret_cast<char*>(m.ptr<float>()) - origin;
    fb.insert(name, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * w));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return m;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("cannot read OpenEXR file: ") + e.what(), {path});
  }
}

}  // namespace vti::io
