// SPDX-License-Identifier: Apache-2.0
// PGM and PNG map images, decoded here rather than by cv::imread: OpenCV picks its decoder from
// the file's first bytes whatever the name says (a `map.pgm` that starts `#?RADIANCE` goes to its
// HDR decoder), and a decoder that fails prints its own reason to stderr (`imread_('map.pgm'):
// can't read header: ...`, `libpng error: ...`) before the caller can say anything. Here every
// refusal is an ImageError and nothing is printed. PNG goes through libpng with agronav's own error
// and warning handlers.
#include "image_read.hpp"

#include <png.h>
#include <zlib.h>

#include <climits>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace agronav::detail {
namespace {

using Bytes = std::vector<unsigned char>;

Bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageError("cannot be opened");
  Bytes bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw ImageError("cannot be read");
  return bytes;
}

std::string shown(const Bytes& b, std::size_t n) {  // the first n bytes, escaped where unprintable
  std::string s;
  for (std::size_t i = 0; i < n && i < b.size(); ++i) {
    if (b[i] >= 0x20 && b[i] < 0x7f && b[i] != '\'' && b[i] != '\\') {
      s += static_cast<char>(b[i]);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", b[i]);
      s += hex;
    }
  }
  return "'" + s + "'";
}

/// The size in a header, checked before any pixel memory is taken: against the cell limit, and
/// against `can_hold`, the most pixels the file's bytes can encode.
void check_size(std::uint64_t w, std::uint64_t h, std::uint64_t max_cells, std::uint64_t can_hold,
                std::size_t file_bytes) {
  const std::string size = std::to_string(w) + " x " + std::to_string(h) + " pixels";
  if (w == 0 || h == 0) throw ImageError("has no pixels (" + size + ")");
  if (w > INT_MAX || h > INT_MAX || w * h > max_cells) {
    throw ImageError("has " + size + ", over the limit of " + std::to_string(max_cells) +
                     " grid cells (InputLimits::max_grid_cells)");
  }
  if (w * h > can_hold) {
    throw ImageError("claims " + size + ", more than its " + std::to_string(file_bytes) +
                     " bytes can hold (truncated)");
  }
}

// ---- PGM (Netpbm P5 and P2) -------------------------------------------------------------------

bool pgm_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
bool digit(unsigned char c) { return c >= '0' && c <= '9'; }

[[noreturn]] void bad_pgm(const std::string& what) {
  throw ImageError("is not a valid PGM: " + what);
}

/// A decimal number of at most 9 digits at `*at`, after white space and `#` comments (to the end
/// of the line); `*at` ends on the byte after its last digit.
std::uint64_t pgm_number(const Bytes& b, std::size_t* at, const char* what) {
  std::size_t i = *at;
  for (;;) {
    if (i >= b.size()) bad_pgm(std::string("the file ends before the ") + what);
    if (b[i] == '#') {
      while (i < b.size() && b[i] != '\n' && b[i] != '\r') ++i;
    } else if (pgm_space(b[i])) {
      ++i;
    } else {
      break;
    }
  }
  if (!digit(b[i])) {
    Bytes one{b[i]};
    bad_pgm("byte " + shown(one, 1) + " at offset " + std::to_string(i) + " where the " + what +
            " should be");
  }
  std::uint64_t v = 0;
  for (int digits = 0; i < b.size() && digit(b[i]); ++i) {
    if (++digits > 9) bad_pgm(std::string("the ") + what + " has more than 9 digits");
    v = v * 10 + (b[i] - '0');
  }
  *at = i;
  return v;
}

/// A sample of 0..maxval scaled to 0..top (255 or 65535), rounded to nearest.
struct SampleScale {
  std::uint64_t maxval, top;
  std::uint64_t operator()(std::uint64_t v) const {
    return maxval == top ? v : (2 * v * top + maxval) / (2 * maxval);
  }
};

[[noreturn]] void sample_over(std::uint64_t v, std::uint64_t maxval, std::uint64_t index,
                              std::uint64_t w) {
  bad_pgm("pixel (row " + std::to_string(index / w) + ", column " + std::to_string(index % w) +
          ") has the value " + std::to_string(v) + ", above the maximum gray value " +
          std::to_string(maxval));
}

cv::Mat read_pgm(const Bytes& b, std::uint64_t max_cells) {
  const bool plain = b[1] == '2';
  if (b.size() < 3 || !(pgm_space(b[2]) || b[2] == '#')) {
    bad_pgm(std::string("its magic number '") + static_cast<char>(b[0]) +
            static_cast<char>(b[1]) + "' is not followed by white space");
  }
  std::size_t at = 2;
  const std::uint64_t w = pgm_number(b, &at, "width");
  const std::uint64_t h = pgm_number(b, &at, "height");
  const std::uint64_t maxval = pgm_number(b, &at, "maximum gray value");
  if (maxval == 0 || maxval > 65535) {
    throw ImageError("has a PGM maximum gray value of " + std::to_string(maxval) +
                     " (1 to 65535)");
  }
  if (at >= b.size() || !pgm_space(b[at])) {
    bad_pgm("its maximum gray value is not followed by one white space character");
  }
  ++at;  // the one white space character before the raster
  const bool wide = maxval > 255;
  const std::uint64_t body = b.size() - at;
  // P5: 1 or 2 bytes a sample; P2: a digit and a separator a sample, but for the last.
  const std::uint64_t can_hold = plain ? body / 2 + 1 : body / (wide ? 2 : 1);
  check_size(w, h, max_cells, can_hold, b.size());

  const int rows = static_cast<int>(h), cols = static_cast<int>(w);
  cv::Mat img(rows, cols, wide ? CV_16UC1 : CV_8UC1);
  const SampleScale scale{maxval, wide ? 65535U : 255U};
  const std::uint64_t n = w * h;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::uint64_t v = 0;
    if (plain) {
      v = pgm_number(b, &at, "next pixel value");
      if (at < b.size() && !pgm_space(b[at]) && b[at] != '#') {
        Bytes one{b[at]};
        bad_pgm("byte " + shown(one, 1) + " at offset " + std::to_string(at) +
                " ends a pixel value");
      }
    } else if (wide) {
      v = (std::uint64_t{b[at + 2 * i]} << 8) | b[at + 2 * i + 1];  // big-endian
    } else {
      v = b[at + i];
    }
    if (v > maxval) sample_over(v, maxval, i, w);
    const auto r = static_cast<int>(i / w), c = static_cast<int>(i % w);
    if (wide) {
      img.ptr<std::uint16_t>(r)[c] = static_cast<std::uint16_t>(scale(v));
    } else {
      img.ptr<std::uint8_t>(r)[c] = static_cast<std::uint8_t>(scale(v));
    }
  }
  return img;
}

// ---- PNG ----------------------------------------------------------------------------------------

std::uint32_t be32(const Bytes& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

[[noreturn]] void bad_png(const std::string& what) {
  throw ImageError("is not a valid PNG: " + what);
}

/// The chunks, walked before libpng reads them: each fits the file, the first is a 13-byte IHDR,
/// an IDAT is there, IEND ends it, and every critical chunk's CRC matches (libpng would find the
/// same, with less to say about where).
void check_png_chunks(const Bytes& b) {
  bool idat = false;
  for (std::size_t at = 8, index = 0;; ++index) {
    if (b.size() - at < 12) bad_png("truncated before its IEND chunk");
    const std::uint64_t length = be32(b, at);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (length > b.size() - at - 12) {
      bad_png("chunk " + std::to_string(index) + " claims " + std::to_string(length) +
              " bytes, more than the file holds (truncated)");
    }
    if (index == 0 && (type != "IHDR" || length != 13)) {
      bad_png("its first chunk is not a 13-byte IHDR");
    }
    const bool critical = (b[at + 4] & 0x20U) == 0;  // an upper-case first letter
    const auto crc = crc32_z(crc32_z(0, nullptr, 0), &b[at + 4], length + 4);
    if (critical && crc != be32(b, at + 8 + length)) {
      bad_png("CRC error in chunk " + std::to_string(index) + " ('" + type + "')");
    }
    idat = idat || type == "IDAT";
    if (type == "IEND") break;
    at += 12 + length;
  }
  if (!idat) bad_png("it has no IDAT chunk");
}

// libpng reports an error by calling its error handler, which must not return: agronav's copies
// the message and longjmps back to the setjmp of the stage that called libpng. Those stage
// functions hold only trivially destructible objects, so the jump skips no destructor.
struct PngStream {
  const unsigned char* data;
  std::size_t size, at;
  char error[200];
};

void png_on_error(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngStream*>(png_get_error_ptr(png));
  std::snprintf(s->error, sizeof s->error, "%s", message ? message : "unknown error");
  png_longjmp(png, 1);
}

void png_on_warning(png_structp /*png*/, png_const_charp /*message*/) {}  // not to stderr

void png_on_read(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngStream*>(png_get_io_ptr(png));
  if (s->size - s->at < n) png_error(png, "the file ends inside a chunk (truncated)");
  std::memcpy(out, s->data + s->at, n);
  s->at += n;
}

struct PngShape {
  int channels, depth;
};

/// The header and the transformations to cv::imread's layout: palettes and tRNS of colour images
/// to RGB(A), gray of 1, 2 or 4 bits to 8, BGR order, 16-bit samples in host order.
bool png_read_shape(png_structp png, png_infop info, PngShape* shape) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);  // agronav's cell limit applies
  png_read_info(png, info);
  const int color = png_get_color_type(png, info), bits = png_get_bit_depth(png, info);
  const std::uint16_t one = 1;
  const bool little_endian = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if (bits == 16 && little_endian) png_set_swap(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color & PNG_COLOR_MASK_COLOR) && png_get_valid(png, info, PNG_INFO_tRNS)) {
    png_set_tRNS_to_alpha(png);
  }
  if (color == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color & PNG_COLOR_MASK_COLOR) png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  shape->channels = png_get_channels(png, info);
  shape->depth = png_get_bit_depth(png, info);
  return true;
}

bool png_read_pixels(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

cv::Mat read_png(const Bytes& b, std::uint64_t max_cells) {
  check_png_chunks(b);
  // 1-bit pixels, deflate's best ratio of about 1032:1.
  check_size(be32(b, 16), be32(b, 20), max_cells, 8 * 1032 * std::uint64_t{b.size()}, b.size());

  PngStream stream{b.data(), b.size(), 0, {}};
  struct Reader {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~Reader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
  } r;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &stream, png_on_error, png_on_warning);
  if (r.png) r.info = png_create_info_struct(r.png);
  if (!r.png || !r.info) throw ImageError("cannot be decoded: libpng could not start");
  png_set_read_fn(r.png, &stream, png_on_read);

  PngShape shape{};
  if (!png_read_shape(r.png, r.info, &shape)) bad_png(stream.error);
  if (shape.channels < 1 || shape.channels > 4 || (shape.depth != 8 && shape.depth != 16)) {
    bad_png("libpng gives " + std::to_string(shape.channels) + " channels of " +
            std::to_string(shape.depth) + " bits");
  }
  const auto w = static_cast<int>(png_get_image_width(r.png, r.info));
  const auto h = static_cast<int>(png_get_image_height(r.png, r.info));
  cv::Mat img(h, w, CV_MAKETYPE(shape.depth == 16 ? CV_16U : CV_8U, shape.channels));
  if (png_get_rowbytes(r.png, r.info) != img.step[0]) bad_png("its rows do not match its header");
  std::vector<png_bytep> rows(static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) rows[static_cast<std::size_t>(y)] = img.ptr<png_byte>(y);
  if (!png_read_pixels(r.png, r.info, rows.data())) bad_png(stream.error);
  return img;
}

}  // namespace

cv::Mat read_map_image_file(const std::string& path, std::uint64_t max_cells) {
  const Bytes bytes = slurp(path);
  if (bytes.empty()) throw ImageError("is empty");
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0) {
    return read_png(bytes, max_cells);
  }
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    return read_pgm(bytes, max_cells);
  }
  throw ImageError("is neither a PGM (P5 or P2) nor a PNG image (it starts " + shown(bytes, 8) +
                   "): agronav reads map images in these two formats");
}

}  // namespace agronav::detail
