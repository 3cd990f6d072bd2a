#include "EdgeSmoothing.hpp"

#include <algorithm>
#include <cmath>

namespace ridgeline::render::detail {
namespace {

// Steps of the search for an edge's ends, in pixels (FXAA's quality preset, rounded to pixels).
constexpr int kSearchSteps[] = {1, 1, 2, 2, 2, 2, 4, 8};
// Luma contrast that makes an edge: at least 1/32, and 1/8 of the brightest neighbour [luma 0..255].
constexpr int kEdgeThresholdMin = 8;
constexpr int kEdgeThresholdShift = 3;
constexpr float kSubpixel = 0.75F;

struct Frame {
  const std::vector<std::uint8_t>& rgba;
  int width;
  int height;
  std::vector<std::uint8_t> luma;  //!< of the (gamma-encoded) colour, rows bottom-up

  int luma8(int x, int y) const {
    return luma[static_cast<std::size_t>(std::clamp(y, 0, height - 1)) * width + std::clamp(x, 0, width - 1)];
  }
  float l(int x, int y) const { return (1.0F / 255.0F) * static_cast<float>(luma8(x, y)); }
  std::uint8_t alpha(int x, int y) const {
    return rgba[(static_cast<std::size_t>(std::clamp(y, 0, height - 1)) * width + std::clamp(x, 0, width - 1)) * 4 + 3];
  }
  const std::uint8_t* px(int x, int y) const {
    return &rgba[(static_cast<std::size_t>(std::clamp(y, 0, height - 1)) * width + std::clamp(x, 0, width - 1)) * 4];
  }
};

// Whether the luma range around a pixel (itself and its 4 neighbours) makes an edge.
bool contrast_edge(int hi, int lo) { return hi - lo >= std::max(kEdgeThresholdMin, hi >> kEdgeThresholdShift); }

// Whether the 3x3 neighbourhood has a surface to smooth and nothing anti-aliased already.
bool smoothable(const Frame& f, int x, int y) {
  bool surface = false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const std::uint8_t a = f.alpha(x + dx, y + dy);
      if (a < 64) {
        return false;
      }
      surface = surface || a >= 191;
    }
  }
  return surface;
}

// The pixel (x, y) smoothed into dst (RGB) if it is on an edge to smooth; false (dst untouched) if not.
bool smooth_pixel(const Frame& f, int x, int y, std::uint8_t* dst) {
  if (!smoothable(f, x, y)) {
    return false;
  }
  const float lm = f.l(x, y);
  const float ln = f.l(x, y + 1);
  const float ls = f.l(x, y - 1);
  const float le = f.l(x + 1, y);
  const float lw = f.l(x - 1, y);
  const float range = std::max({lm, ln, ls, le, lw}) - std::min({lm, ln, ls, le, lw});
  const std::initializer_list<int> cross = {f.luma8(x, y), f.luma8(x, y + 1), f.luma8(x, y - 1), f.luma8(x + 1, y),
                                            f.luma8(x - 1, y)};
  if (!contrast_edge(std::max(cross), std::min(cross))) {
    return false;  // the border columns come here untested
  }
  const float lne = f.l(x + 1, y + 1);
  const float lnw = f.l(x - 1, y + 1);
  const float lse = f.l(x + 1, y - 1);
  const float lsw = f.l(x - 1, y - 1);
  const float across_h =
      std::abs(lnw + lsw - 2.0F * lw) + 2.0F * std::abs(ln + ls - 2.0F * lm) + std::abs(lne + lse - 2.0F * le);
  const float across_v =
      std::abs(lnw + lne - 2.0F * ln) + 2.0F * std::abs(lw + le - 2.0F * lm) + std::abs(lsw + lse - 2.0F * ls);
  const bool horizontal = across_h >= across_v;  // the edge runs along x
  const float l1 = horizontal ? ls : lw;
  const float l2 = horizontal ? ln : le;
  const bool first_steeper = std::abs(l1 - lm) >= std::abs(l2 - lm);
  const float threshold = 0.25F * std::max(std::abs(l1 - lm), std::abs(l2 - lm));
  const int across = first_steeper ? -1 : 1;  // towards the neighbour across the edge
  const float local = 0.5F * ((first_steeper ? l1 : l2) + lm);
  // Luma on the edge (halfway to the neighbour across it), `t` pixels along it.
  const auto on_edge = [&](int t) {
    return horizontal ? 0.5F * (f.l(x + t, y) + f.l(x + t, y + across))
                      : 0.5F * (f.l(x, y + t) + f.l(x + across, y + t));
  };
  int t1 = -1;
  int t2 = 1;
  float end1 = on_edge(t1) - local;
  float end2 = on_edge(t2) - local;
  bool done1 = std::abs(end1) >= threshold;
  bool done2 = std::abs(end2) >= threshold;
  for (std::size_t i = 1; i < std::size(kSearchSteps) && !(done1 && done2); ++i) {
    if (!done1) {
      t1 -= kSearchSteps[i];
      end1 = on_edge(t1) - local;
      done1 = std::abs(end1) >= threshold;
    }
    if (!done2) {
      t2 += kSearchSteps[i];
      end2 = on_edge(t2) - local;
      done2 = std::abs(end2) >= threshold;
    }
  }
  const float d1 = static_cast<float>(-t1);
  const float d2 = static_cast<float>(t2);
  const bool towards1 = d1 < d2;
  float offset = 0.5F - std::min(d1, d2) / (d1 + d2);
  if (((towards1 ? end1 : end2) < 0.0F) == (lm < local)) {
    offset = 0.0F;  // the pixel is on the side the nearer end does not bend to
  }
  const float average = (2.0F * (ln + ls + le + lw) + lne + lnw + lse + lsw) / 12.0F;
  float sub = std::clamp(std::abs(average - lm) / range, 0.0F, 1.0F);
  sub = (3.0F - 2.0F * sub) * sub * sub;
  offset = std::max(offset, kSubpixel * sub * sub);
  const std::uint8_t* a = f.px(x, y);
  const std::uint8_t* b = horizontal ? f.px(x, y + across) : f.px(x + across, y);
  for (int c = 0; c < 3; ++c) {
    dst[c] = static_cast<std::uint8_t>(std::lround(a[c] + offset * (static_cast<float>(b[c]) - a[c])));
  }
  return true;
}

}  // namespace

void smooth_edges(const std::vector<std::uint8_t>& rgba, int width, int height, raster::Image& out) {
  if (out.width != width || out.height != height || out.channels != 3) {
    out = raster::Image(width, height, 3);
  }
  Frame f{rgba, width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height)};
  for (std::size_t i = 0; i < f.luma.size(); ++i) {
    const std::uint8_t* p = &rgba[i * 4];
    f.luma[i] = static_cast<std::uint8_t>((77 * p[0] + 150 * p[1] + 29 * p[2]) >> 8);
  }
  // The plain copy first, then the edge pixels over it: these are a few per cent. The contrast
  // test runs on whole rows of 8-bit luma (the compiler vectorises it).
  std::vector<std::uint8_t> edge(static_cast<std::size_t>(width));
  for (int y = 0; y < height; ++y) {
    std::uint8_t* dst = out.at(0, height - 1 - y);  // OpenGL's rows come bottom-up
    const std::uint8_t* src = &rgba[static_cast<std::size_t>(y) * width * 4];
    for (int x = 0; x < width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
    const std::uint8_t* row = &f.luma[static_cast<std::size_t>(y) * width];
    const std::uint8_t* up = &f.luma[static_cast<std::size_t>(std::min(y + 1, height - 1)) * width];
    const std::uint8_t* down = &f.luma[static_cast<std::size_t>(std::max(y - 1, 0)) * width];
    for (int x = 1; x + 1 < width; ++x) {
      const int hi = std::max(std::max(std::max(row[x], up[x]), std::max(down[x], row[x + 1])), row[x - 1]);
      const int lo = std::min(std::min(std::min(row[x], up[x]), std::min(down[x], row[x + 1])), row[x - 1]);
      edge[x] = contrast_edge(hi, lo) ? 1 : 0;
    }
    edge[0] = 1;  // the border columns go through the full test
    edge[static_cast<std::size_t>(width - 1)] = 1;
    for (int x = 0; x < width; ++x) {
      if (edge[static_cast<std::size_t>(x)] != 0) {
        smooth_pixel(f, x, y, dst + 3 * x);
      }
    }
  }
}

}  // namespace ridgeline::render::detail
