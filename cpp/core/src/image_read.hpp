// SPDX-License-Identifier: Apache-2.0
// Map images (PGM and PNG) decoded by agronav itself, private to the core stage.
#pragma once

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

namespace agronav::detail {

/// Why an image was refused, without the file's name: the caller says which file and whose.
class ImageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The pixels of a PGM (P5 binary or P2 plain, any maximum gray value up to 65535) or PNG (any
/// colour type, bit depth and interlacing) map image, in the layout cv::imread(IMREAD_UNCHANGED)
/// gives: 1 channel gray, 2 gray + alpha, 3 BGR, 4 BGRA; CV_8U, or CV_16U for 16-bit samples.
/// PGM samples are scaled from 0..maxval to 0..255 (maxval < 256) or 0..65535. A palette or
/// tRNS transparency is expanded (tRNS of a gray image is ignored, as by OpenCV).
///
/// The header is checked before any pixel memory is taken: the size against `max_cells` and
/// against what the file's bytes can hold. Neither OpenCV nor libpng writes to stderr here (both
/// print their own reasons when a decoder fails); every refusal is an ImageError whose message
/// says what is wrong, e.g. "is not a valid PNG: CRC error in chunk 1 ('IDAT')". Other formats
/// are refused naming the two that are read.
cv::Mat read_map_image_file(const std::string& path, std::uint64_t max_cells);

}  // namespace agronav::detail
