#pragma once
// Private to ridgeline::render: a PNG encoder tuned for rendered frames.

#include <string>

#include "ridgeline/terrain/Expected.hpp"
#include "ridgeline/terrain/Image.hpp"

namespace ridgeline::render::detail {

/**
 * Writes an 8-bit image as PNG, atomically (AtomicFile), with the settings that suit rendered
 * frames: the "up" row filter and zlib's run-length strategy at level 2. On a 1280x720 replay frame
 * this is about 3x faster than libpng's adaptive filters at level 3, for files about 3% larger.
 */
Status write_png_fast(const std::string& path, const terrain::Image& image);

}  // namespace ridgeline::render::detail
