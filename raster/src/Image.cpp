#include "ridgeline/raster/Image.hpp"

#include <png.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "ridgeline/grid/AtomicFile.hpp"

namespace ridgeline::raster {
namespace {

Error io_error(const std::string& path, const std::string& what) { return Error{ErrorCode::kIo, path + ": " + what}; }
Error parse_error(const std::string& path, const std::string& what) {
  return Error{ErrorCode::kParse, path + ": " + what};
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) {
      std::fclose(f);
    }
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through longjmp; the message is kept here to build an Error.
struct PngErrorState {
  char message[256] = "";
};

void png_error_fn(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", msg);
  png_longjmp(png, 1);
}
void png_warning_fn(png_structp /*png*/, png_const_charp /*msg*/) {}

Expected<Image> read_png(const std::string& path, std::FILE* file, std::size_t max_pixels) {
  PngErrorState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, png_error_fn, png_warning_fn);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    return io_error(path, "cannot initialise libpng");
  }
  Image image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {  // NOLINT(cert-err52-cpp): libpng's documented error protocol
    png_destroy_read_struct(&png, &info, nullptr);
    return parse_error(path, std::string("invalid PNG: ") + state.message);
  }
  png_init_io(png, file);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  if (static_cast<std::size_t>(w) * h > max_pixels) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Error{ErrorCode::kLimitExceeded,
                 path + ": image of " + std::to_string(w) + "x" + std::to_string(h) + " pixels exceeds the limit of " +
                     std::to_string(max_pixels),
                 "max_pixels"};
  }
  png_set_strip_16(png);
  png_set_packing(png);
  png_set_expand(png);  // palette -> RGB, low-bit gray -> 8 bit, tRNS -> alpha
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  image = Image(static_cast<int>(w), static_cast<int>(h), channels);
  rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y) {
    rows[y] = image.at(0, static_cast<int>(y));
  }
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

// PGM (P2 ascii or P5 binary), comments allowed in the header.
Expected<Image> read_pgm(const std::string& path, std::size_t max_pixels) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return io_error(path, std::strerror(errno));
  }
  std::string magic;
  in >> magic;
  auto next_number = [&in](long& value) -> bool {
    while (true) {
      in >> std::ws;
      if (in.peek() == '#') {
        std::string comment;
        std::getline(in, comment);
        continue;
      }
      return static_cast<bool>(in >> value);
    }
  };
  long w = 0;
  long h = 0;
  long maxval = 0;
  if (!next_number(w) || !next_number(h) || !next_number(maxval)) {
    return parse_error(path, "truncated PGM header (expected width, height and maxval)");
  }
  if (w <= 0 || h <= 0 || maxval <= 0 || maxval > 65535) {
    return parse_error(path, "invalid PGM header: width " + std::to_string(w) + ", height " + std::to_string(h) +
                                 ", maxval " + std::to_string(maxval));
  }
  if (static_cast<double>(w) * static_cast<double>(h) > static_cast<double>(max_pixels)) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": image of " + std::to_string(w) + "x" + std::to_string(h) + " pixels exceeds the limit of " +
                     std::to_string(max_pixels),
                 "max_pixels"};
  }
  Image image(static_cast<int>(w), static_cast<int>(h), 1);
  const std::size_t n = image.pixels.size();
  auto scale = [maxval](long v) { return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval); };
  if (magic == "P5") {
    in.get();  // the single whitespace after maxval
    const std::size_t bytes = maxval < 256 ? 1 : 2;
    std::vector<unsigned char> raw(n * bytes);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (static_cast<std::size_t>(in.gcount()) != raw.size()) {
      return parse_error(path, "truncated PGM data: expected " + std::to_string(raw.size()) + " bytes, found " +
                                   std::to_string(in.gcount()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      const long v = bytes == 1 ? raw[i] : (static_cast<long>(raw[2 * i]) << 8) | raw[2 * i + 1];
      if (v > maxval) {
        return parse_error(path, "pixel " + std::to_string(i) + " exceeds maxval");
      }
      image.pixels[i] = scale(v);
    }
  } else if (magic == "P2") {
    for (std::size_t i = 0; i < n; ++i) {
      long v = 0;
      if (!next_number(v)) {
        return parse_error(path,
                           "truncated PGM data: expected " + std::to_string(n) + " values, found " + std::to_string(i));
      }
      if (v < 0 || v > maxval) {
        return parse_error(path, "pixel " + std::to_string(i) + " out of range 0.." + std::to_string(maxval));
      }
      image.pixels[i] = scale(v);
    }
  } else {
    return parse_error(path, "not a PGM file (magic '" + magic + "', expected P2 or P5)");
  }
  return image;
}

}  // namespace

Expected<Image> read_image(const std::string& path, std::size_t max_pixels) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    return io_error(path, std::strerror(errno));
  }
  unsigned char sig[8] = {};
  const std::size_t got = std::fread(sig, 1, sizeof(sig), file.get());
  if (got == 8 && png_sig_cmp(sig, 0, 8) == 0) {
    std::rewind(file.get());
    return read_png(path, file.get(), max_pixels);
  }
  if (got >= 2 && sig[0] == 'P' && (sig[1] == '2' || sig[1] == '5')) {
    file.reset();
    return read_pgm(path, max_pixels);
  }
  return parse_error(path, got == 0 ? "empty file" : "not a PNG or PGM image");
}

Status write_png(const std::string& path, const Image& image, PngSpeed speed) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * image.channels) {
    return Error{ErrorCode::kInvalidArgument, path + ": cannot write an image with inconsistent dimensions"};
  }
  AtomicFile out(path);
  FilePtr file(std::fopen(out.temp_path().c_str(), "wb"));
  if (!file) {
    return io_error(out.temp_path(), std::strerror(errno));
  }
  PngErrorState state;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, png_error_fn, png_warning_fn);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    return io_error(path, "cannot initialise libpng");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  if (setjmp(png_jmpbuf(png))) {  // NOLINT(cert-err52-cpp)
    png_destroy_write_struct(&png, &info);
    return io_error(path, std::string("PNG encoding failed: ") + state.message);
  }
  png_init_io(png, file.get());
  static constexpr int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                        PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               kColorTypes[image.channels - 1], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (speed == PngSpeed::kFast) {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_compression_strategy(png, Z_RLE);
    png_set_compression_level(png, 2);
  } else {
    // These images are mostly flat colour, which compresses well at a low level.
    png_set_compression_level(png, 3);
  }
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.at(0, y));
  }
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0 || std::ferror(file.get()) != 0) {
    return io_error(out.temp_path(), "write failed");
  }
  file.reset();
  return out.commit();
}

}  // namespace ridgeline::raster
