#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::raster {

//! An 8-bit image, rows top-down, `channels` interleaved values per pixel (1 gray, 2 gray+alpha,
//! 3 RGB, 4 RGBA).
struct Image {
  int width{0};
  int height{0};
  int channels{0};
  std::vector<std::uint8_t> pixels;

  Image() = default;
  Image(int w, int h, int c, std::uint8_t fill = 0)
      : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c, fill) {}
  std::uint8_t* at(int x, int y) { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
  const std::uint8_t* at(int x, int y) const {
    return pixels.data() + (static_cast<std::size_t>(y) * width + x) * channels;
  }
};

/**
 * Reads a PNG (libpng; any bit depth and colour type, 16-bit reduced to 8) or a PGM (P2/P5, any
 * maxval, scaled to 8 bits). The format is taken from the file's signature, not its name.
 * `max_pixels` refuses images larger than that before allocating them.
 */
Expected<Image> read_image(const std::string& path, std::size_t max_pixels = std::size_t{1} << 28);

//! How write_png() trades speed for size.
enum class PngSpeed {
  //! libpng's adaptive row filters at zlib level 3: small files for figures and rasters.
  kCompact,
  /**
   * The "up" row filter and zlib's run-length strategy at level 2: about 3x faster on rendered
   * 1280x720 frames for files about 3 % larger (the replay renderer's frames).
   */
  kFast,
};

/**
 * Writes an image as PNG through libpng. The file appears only when complete: it is written to a
 * temporary name beside `path` and renamed into place.
 */
Status write_png(const std::string& path, const Image& image, PngSpeed speed = PngSpeed::kCompact);

}  // namespace ridgeline::raster
