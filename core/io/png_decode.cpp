#include "core/io/png_decode.hpp"

#include <libdeflate.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace vti::io {

namespace {

constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// Larger images go to OpenCV (and its own limits); keeps the size arithmetic far from overflow.
constexpr uint64_t kMaxInflatedBytes = uint64_t{1} << 30;

uint32_t be32(const unsigned char* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

bool is_chunk(const unsigned char* type, const char* name) { return std::memcmp(type, name, 4) == 0; }

// Chunks that describe the file, not its samples: safe to skip.
bool is_metadata_chunk(const unsigned char* type) {
  for (const char* name : {"tEXt", "zTXt", "iTXt", "tIME", "pHYs"})
    if (is_chunk(type, name)) return true;
  return false;
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// The SUB filter's running sum with the left pixel kept in registers: reading it back from the row
// made every byte wait on the store before it (0.9 of 3.3 ms per 640x512 RGB frame).
template <size_t kBpp>
void add_left(unsigned char* row, size_t n) {
  unsigned char left[kBpp] = {};
  for (size_t i = 0; i < n; i += kBpp)
    for (size_t c = 0; c < kBpp; ++c) row[i + c] = left[c] = static_cast<unsigned char>(row[i + c] + left[c]);
}

void undo_sub(unsigned char* row, size_t n, size_t bpp) {
  switch (bpp) {  // grey, 16-bit grey, RGB, RGBA, 16-bit RGB, 16-bit RGBA
    case 1: add_left<1>(row, n); return;
    case 2: add_left<2>(row, n); return;
    case 3: add_left<3>(row, n); return;
    case 4: add_left<4>(row, n); return;
    case 6: add_left<6>(row, n); return;
    case 8: add_left<8>(row, n); return;
    default:
      for (size_t i = bpp; i < n; ++i) row[i] = static_cast<unsigned char>(row[i] + row[i - bpp]);
  }
}

// Undoes one scanline's filter in place (PNG spec section 9.2); prev is the previous row,
// already unfiltered (zeros for the first row). bpp: bytes per complete pixel.
bool unfilter_row(int filter, unsigned char* row, const unsigned char* prev, size_t n, size_t bpp) {
  switch (filter) {
    case 0: return true;
    case 1: undo_sub(row, n, bpp); return true;
    case 2:
      for (size_t i = 0; i < n; ++i) row[i] = static_cast<unsigned char>(row[i] + prev[i]);
      return true;
    case 3:
      for (size_t i = 0; i < bpp; ++i) row[i] = static_cast<unsigned char>(row[i] + (prev[i] >> 1));
      for (size_t i = bpp; i < n; ++i) row[i] = static_cast<unsigned char>(row[i] + ((row[i - bpp] + prev[i]) >> 1));
      return true;
    case 4:
      for (size_t i = 0; i < bpp; ++i) row[i] = static_cast<unsigned char>(row[i] + prev[i]);
      for (size_t i = bpp; i < n; ++i)
        row[i] = static_cast<unsigned char>(row[i] + paeth(row[i - bpp], prev[i], prev[i - bpp]));
      return true;
    default: return false;
  }
}

// One unfiltered scanline into the cv::Mat row: colour order reversed (OpenCV keeps BGR), alpha
// dropped, 16-bit samples from PNG's big-endian order.
void store_row(const unsigned char* src, unsigned char* dst, int width, int channels, int bit_depth) {
  if (bit_depth == 8) {
    if (channels == 1) {
      std::memcpy(dst, src, static_cast<size_t>(width));
      return;
    }
    for (int x = 0; x < width; ++x, src += channels, dst += 3) {
      dst[0] = src[2];
      dst[1] = src[1];
      dst[2] = src[0];
    }
    return;
  }
  auto* out = reinterpret_cast<uint16_t*>(dst);
  auto sample = [](const unsigned char* s) { return static_cast<uint16_t>((s[0] << 8) | s[1]); };
  if (channels == 1) {
    for (int x = 0; x < width; ++x) out[x] = sample(src + 2 * x);
    return;
  }
  for (int x = 0; x < width; ++x, src += 2 * channels, out += 3) {
    out[0] = sample(src + 4);
    out[1] = sample(src + 2);
    out[2] = sample(src);
  }
}

// cv::cvtColor(COLOR_BGR2GRAY) on 8-bit samples (OpenCV 4's 15-bit fixed point, weights summing
// to 2^15; the test compares all 2^24 colours with cvtColor).
void store_row_grey(const unsigned char* src, unsigned char* dst, int width, int channels) {
  constexpr int kShift = 15, kR = 9798, kG = 19235, kB = 3735;
  for (int x = 0; x < width; ++x, src += channels)
    dst[x] = static_cast<unsigned char>((kR * src[0] + kG * src[1] + kB * src[2] + (1 << (kShift - 1))) >> kShift);
}

struct Header {
  uint32_t width = 0, height = 0;
  int bit_depth = 0, channels = 0;
};

// IHDR's fields, or nullopt for a layout this decoder leaves to OpenCV.
std::optional<Header> parse_header(const unsigned char* d, uint32_t len) {
  if (len != 13) return std::nullopt;
  Header h;
  h.width = be32(d);
  h.height = be32(d + 4);
  h.bit_depth = d[8];
  const int colour_type = d[9], compression = d[10], filter_method = d[11], interlace = d[12];
  if (compression != 0 || filter_method != 0 || interlace != 0) return std::nullopt;
  if (h.bit_depth != 8 && h.bit_depth != 16) return std::nullopt;
  switch (colour_type) {
    case 0: h.channels = 1; break;
    case 2: h.channels = 3; break;
    case 6: h.channels = 4; break;
    default: return std::nullopt;  // palette, grey + alpha
  }
  if (h.width == 0 || h.height == 0 || h.width > (1u << 20) || h.height > (1u << 20)) return std::nullopt;
  return h;
}

}  // namespace

std::optional<cv::Mat> decode_png_fast(const std::vector<unsigned char>& bytes, bool to_grey) {
  if (bytes.size() < sizeof(kSignature) || std::memcmp(bytes.data(), kSignature, sizeof(kSignature)) != 0)
    return std::nullopt;
  std::optional<Header> header;
  std::vector<unsigned char> zlib_stream;  // the IDAT chunks' data, joined (libpng writes 8 KiB chunks)
  zlib_stream.reserve(bytes.size());
  bool ended = false;
  for (size_t p = sizeof(kSignature); p + 12 <= bytes.size() && !ended;) {
    const uint32_t len = be32(&bytes[p]);
    if (len > bytes.size() - p - 12) return std::nullopt;  // truncated chunk
    const unsigned char* type = &bytes[p + 4];
    const unsigned char* data = type + 4;
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // a fuzzer cannot forge CRCs (scripts/fuzz)
    if (libdeflate_crc32(0, type, len + 4) != be32(data + len)) return std::nullopt;
#endif
    if (is_chunk(type, "IHDR")) {
      if (header) return std::nullopt;
      header = parse_header(data, len);
      if (!header) return std::nullopt;
    } else if (is_chunk(type, "IDAT")) {
      if (!header) return std::nullopt;
      zlib_stream.insert(zlib_stream.end(), data, data + len);
    } else if (is_chunk(type, "IEND")) {
      ended = true;
    } else if (!is_metadata_chunk(type)) {
      return std::nullopt;
    }
    p += 12 + len;
  }
  if (!ended || !header || zlib_stream.empty()) return std::nullopt;

  const Header& h = *header;
  const size_t bytes_per_pixel = static_cast<size_t>(h.channels) * static_cast<size_t>(h.bit_depth / 8);
  const uint64_t row_bytes = uint64_t{h.width} * bytes_per_pixel;
  const uint64_t inflated_bytes = uint64_t{h.height} * (row_bytes + 1);  // each row starts with its filter byte
  if (inflated_bytes > kMaxInflatedBytes) return std::nullopt;
  // Deflate expands at most 1032:1: a header claiming more than the data can hold is not worth
  // the allocation (a 100-byte file could otherwise reserve a gigabyte).
  if (inflated_bytes > uint64_t{zlib_stream.size()} * 1032 + 1024) return std::nullopt;
  // Not value-initialised: the inflater writes every byte or fails.
  const std::unique_ptr<unsigned char[]> raw(new unsigned char[static_cast<size_t>(inflated_bytes)]);
  const std::unique_ptr<libdeflate_decompressor, decltype(&libdeflate_free_decompressor)> inflater(
      libdeflate_alloc_decompressor(), &libdeflate_free_decompressor);
  if (!inflater) return std::nullopt;
  // Without an actual-size output the call fails unless the stream inflates to exactly this size.
  if (libdeflate_zlib_decompress(inflater.get(), zlib_stream.data(), zlib_stream.size(), raw.get(),
                                 static_cast<size_t>(inflated_bytes), nullptr) != LIBDEFLATE_SUCCESS)
    return std::nullopt;

  const int depth = h.bit_depth == 16 ? CV_16U : CV_8U;
  const bool grey_out = to_grey && h.bit_depth == 8 && h.channels > 1;
  cv::Mat image(static_cast<int>(h.height), static_cast<int>(h.width),
                CV_MAKETYPE(depth, h.channels == 1 || grey_out ? 1 : 3));
  const std::vector<unsigned char> zero_row(static_cast<size_t>(row_bytes), 0);
  const unsigned char* prev = zero_row.data();
  for (uint32_t y = 0; y < h.height; ++y) {
    unsigned char* line = raw.get() + static_cast<size_t>(y) * static_cast<size_t>(row_bytes + 1);
    unsigned char* row = line + 1;
    if (!unfilter_row(line[0], row, prev, static_cast<size_t>(row_bytes), bytes_per_pixel)) return std::nullopt;
    if (grey_out)
      store_row_grey(row, image.ptr(static_cast<int>(y)), static_cast<int>(h.width), h.channels);
    else
      store_row(row, image.ptr(static_cast<int>(y)), static_cast<int>(h.width), h.channels, h.bit_depth);
    prev = row;
  }
  return image;
}

}  // namespace vti::io
