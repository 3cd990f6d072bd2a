#pragma once
// Private to ridgeline::render: anti-aliasing of a read-back frame in the manner of FXAA.

#include <cstdint>
#include <vector>

#include "ridgeline/raster/Image.hpp"

namespace ridgeline::render::detail {

/**
 * Copies an OpenGL RGBA read-back (rows bottom-up) into `out` (RGB, rows top-down), smoothing
 * aliased edges on the way in the manner of FXAA 3.11 (T. Lottes, NVIDIA 2011): where the luma
 * contrast around a pixel is high, the edge's direction and its two ends along it are found (up to
 * 8 steps each way) and the pixel is blended with its neighbour across the edge by the coverage
 * that the distance to the nearer end implies; a sub-pixel term softens features thinner than a
 * pixel. Alpha says what may change: a pixel is smoothed only when a pixel of alpha >= 0.75 (a
 * surface to smooth) and none of alpha < 0.25 (something drawn anti-aliased already, such as a
 * line) is in its 3x3 neighbourhood. Runs on the calling thread: no GPU pass, which costs llvmpipe
 * several times more than this.
 */
void smooth_edges(const std::vector<std::uint8_t>& rgba, int width, int height, raster::Image& out);

}  // namespace ridgeline::render::detail
