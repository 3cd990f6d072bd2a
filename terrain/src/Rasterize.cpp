#include "ridgeline/terrain/Rasterize.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "BlockReader.hpp"
#include "IoUtil.hpp"
#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/grid/Format.hpp"
#include "ridgeline/grid/detail/LayerMemory.hpp"
#include "ridgeline/grid/detail/Parallel.hpp"

namespace ridgeline::terrain {
namespace {

constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();

// A sample's cell (linear index) and the cell's row; both kOutside for a sample outside the grid.
struct Located {
  std::uint32_t cell;
  std::uint32_t row;
};

// A sample as a cell is judged from it: its cell (linear index), its height relative to the
// binning's z offset and its position relative to the cell's centre [m] (0 when not needed).
struct Sample {
  std::uint32_t cell;
  float z;
  float x;
  float y;
};

// Least-squares sums of the samples of one cell, in coordinates relative to the cell's centre
// [m] (z relative to the binning's z offset).
struct PlaneSums {
  double n{0}, x{0}, y{0}, z{0}, xx{0}, xy{0}, yy{0}, xz{0}, yz{0}, zz{0};
  void add(double px, double py, double pz) {
    n += 1;
    x += px;
    y += py;
    z += pz;
    xx += px * px;
    xy += px * py;
    yy += py * py;
    xz += px * pz;
    yz += py * pz;
    zz += pz * pz;
  }
};

// z = a x + b y + c fitted to the sums; false (and a = b = 0, c = mean) when the samples do not
// span the cell in both directions (then a tilt would be invented). rms is the residual's RMS.
struct Plane {
  double a{0}, b{0}, c{0}, rms{0};
  bool tilted{false};
};
Plane fit_plane(const PlaneSums& s, double cell_m) {
  Plane p;
  if (s.n <= 0) {
    return p;
  }
  const double mx = s.x / s.n;
  const double my = s.y / s.n;
  const double mz = s.z / s.n;
  const double cxx = s.xx / s.n - mx * mx;
  const double cxy = s.xy / s.n - mx * my;
  const double cyy = s.yy / s.n - my * my;
  const double cxz = s.xz / s.n - mx * mz;
  const double cyz = s.yz / s.n - my * mz;
  const double czz = s.zz / s.n - mz * mz;
  const double det = cxx * cyy - cxy * cxy;
  // Samples spread over at least about a tenth of the cell both ways (uniform: cell^2 / 12 each).
  const double min_var = cell_m * cell_m / 1200.0;
  if (cxx > min_var && cyy > min_var && det > min_var * min_var) {
    p.a = (cyy * cxz - cxy * cyz) / det;
    p.b = (cxx * cyz - cxy * cxz) / det;
    p.tilted = true;
  }
  p.c = mz - p.a * mx - p.b * my;
  const double residual = czz - p.a * cxz - p.b * cyz;
  p.rms = std::sqrt(std::max(0.0, residual));
  return p;
}

// a where `p`, else b, without a branch (which would mispredict where p varies at random).
double pick(bool p, double a, double b) {
#if defined(__SSE2__)
  const __m128d m = _mm_castsi128_pd(_mm_set1_epi64x(-static_cast<long long>(p)));
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(m, _mm_set_sd(a)), _mm_andnot_pd(m, _mm_set_sd(b))));
#else
  return p ? a : b;
#endif
}
float pick(bool p, float a, float b) {
#if defined(__SSE2__)
  const __m128 m = _mm_castsi128_ps(_mm_set1_epi32(-static_cast<int>(p)));
  return _mm_cvtss_f32(_mm_or_ps(_mm_and_ps(m, _mm_set_ss(a)), _mm_andnot_ps(m, _mm_set_ss(b))));
#else
  return p ? a : b;
#endif
}

// The mean of a sparse cell's ground samples is the ground's height where they lie, not at the
// centre: shifted there along the local gradient, so that a slope of sparse points reads as the
// same slope on the grid.
// Cells of kMinPlaneSamples samples or more (`count`) have their plane instead and stay.
//
// d z / d(axis) at a cell: the minmod of the one-sided slopes to its two neighbours (measured
// between where their samples lie): the gentler when both agree in sign, else 0, and 0 at an
// edge. So a steady slope moves the cell's height to its centre, while a ledge or a rock, where
// the two sides disagree, keeps its full height. At an edge the two one-sided slopes come from the
// two cells on the inner side.
//
// Rows [y0, y1) are moved in order, each one-sided slope computed once: along x for the row at
// hand, along y for the pairs of rows kept in a ring of four. `row(r)`, for r in [y0 - 2, y1 + 2)
// inside the grid, gives row r's heights before the move, except that a row of [y0, y1) already
// moved may be given as it is after (only which of its cells are known is read from it then: the
// move keeps which cells are known, a known height staying finite). `count`, `dx` and `dy` are the
// whole grid's layers; `elevation` the whole grid's heights, of which rows [y0, y1) are written.
template <class RowOf>
void move_rows(const grid::GridGeometry& g, const float* count, const float* dx, const float* dy, float* elevation,
               int y0, int y1, const RowOf& row) {
  const int w = g.width;
  const int h = g.height;
  const auto uw = static_cast<std::size_t>(w);
  const double c = g.resolution_m;
  // The minmod of two one-sided slopes (0 unless both agree in sign; NaN gives 0), without
  // branches: the signs of noisy slopes agree at random, which a branch would mispredict.
  auto minmod = [](double s1, double s2) {
#if defined(__SSE2__)
    const __m128d v1 = _mm_set_sd(s1);
    const __m128d v2 = _mm_set_sd(s2);
    const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    const __m128d first = _mm_cmplt_sd(_mm_and_pd(v1, magnitude), _mm_and_pd(v2, magnitude));
    const __m128d gentler = _mm_or_pd(_mm_and_pd(first, v1), _mm_andnot_pd(first, v2));
    const __m128d agree = _mm_cmpgt_sd(_mm_mul_sd(v1, v2), _mm_setzero_pd());
    return _mm_cvtsd_f64(_mm_and_pd(agree, gentler));
#else
    const double gentler = std::abs(s1) < std::abs(s2) ? s1 : s2;
    return s1 * s2 > 0.0 ? gentler : 0.0;
#endif
  };
  constexpr auto kPlane = static_cast<float>(RasterizeParams::kMinPlaneSamples);
  // pair[(r & 3)][x]: the one-sided slope from row r to row r + 1 in column x.
  std::vector<double> pair(4 * uw);
  auto fill_pair = [&](int r) {
    if (r < 0 || r + 1 >= h) {
      return;
    }
    const float* za = row(r);
    const float* zb = row(r + 1);
    const float* da = dy + static_cast<std::size_t>(r) * uw;
    const float* db = da + uw;
    double* p = pair.data() + static_cast<std::size_t>(r & 3) * uw;
    for (std::size_t x = 0; x < uw; ++x) {
      p[x] = (zb[x] - za[x]) / (c + db[x] - da[x]);
    }
  };
  // along_x[x]: from column x to x + 1 in the row at hand, before[x]: the row's heights before
  // the move (NaN where unknown); both with two columns of room on either side (never chosen, and
  // unknown), so that every cell reads the same.
  std::vector<double> along_x_room(uw + 4, 0.0);
  double* along_x = along_x_room.data() + 2;
  std::vector<float> before_room(uw + 4, NAN);
  float* before = before_room.data() + 2;
  const std::vector<float> outside(uw, NAN);  // the rows beyond the grid's edges
  for (int r = y0 - 2; r < y0 + 1; ++r) {
    fill_pair(r);
  }
  for (int y = y0; y < y1; ++y) {
    fill_pair(y + 1);
    const std::size_t base = static_cast<std::size_t>(y) * uw;
    float* z = elevation + base;
    const float* rdx = dx + base;
    const float* rdy = dy + base;
    const float* rcount = count + base;
    for (std::size_t x = 0; x + 1 < uw; ++x) {
      along_x[x] = (z[x + 1] - z[x]) / (c + rdx[x + 1] - rdx[x]);
    }
    std::copy_n(z, uw, before);
    const float* up1 = y + 1 < h ? row(y + 1) : outside.data();
    const float* up2 = y + 2 < h ? row(y + 2) : outside.data();
    const float* down1 = y >= 1 ? row(y - 1) : outside.data();
    const float* down2 = y >= 2 ? row(y - 2) : outside.data();
    const double* p_down2 = pair.data() + static_cast<std::size_t>((y - 2) & 3) * uw;
    const double* p_down1 = pair.data() + static_cast<std::size_t>((y - 1) & 3) * uw;
    const double* p_here = pair.data() + static_cast<std::size_t>(y & 3) * uw;
    const double* p_up1 = pair.data() + static_cast<std::size_t>((y + 1) & 3) * uw;
    // Every cell computed and the result kept or not by masks: which neighbours are known, and
    // so which slopes count, varies from cell to cell where cells are sparse.
    int x = 0;
#if defined(__SSE2__)
    // Two cells at a time, the same operations as the one-cell loop below in both lanes (so the
    // same results to the bit).
    const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    auto minmod2 = [&](__m128d v1, __m128d v2) {
      const __m128d first = _mm_cmplt_pd(_mm_and_pd(v1, magnitude), _mm_and_pd(v2, magnitude));
      const __m128d gentler = _mm_or_pd(_mm_and_pd(first, v1), _mm_andnot_pd(first, v2));
      const __m128d agree = _mm_cmpgt_pd(_mm_mul_pd(v1, v2), _mm_setzero_pd());
      return _mm_and_pd(agree, gentler);
    };
    auto pick2 = [](__m128d m, __m128d yes, __m128d no) { return _mm_or_pd(_mm_and_pd(m, yes), _mm_andnot_pd(m, no)); };
    auto load2 = [](const float* f) {  // two floats as doubles
      return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(f))));
    };
    auto known2 = [&](const float* f) {  // whether each of two floats is not NaN, as a mask
      const __m128d v = load2(f);
      return _mm_cmpord_pd(v, v);
    };
    const __m128d zero = _mm_setzero_pd();
    const __m128d plane = _mm_set1_pd(kPlane);
    const __m128d infinity = _mm_set1_pd(INFINITY);
    for (; x + 1 < w; x += 2) {
      const __m128d l1 = known2(before + x - 1);
      const __m128d l2 = known2(before + x - 2);
      const __m128d r1 = known2(before + x + 1);
      const __m128d r2 = known2(before + x + 2);
      const __m128d ax_m2 = _mm_loadu_pd(along_x + x - 2);
      const __m128d ax_m1 = _mm_loadu_pd(along_x + x - 1);
      const __m128d ax_0 = _mm_loadu_pd(along_x + x);
      const __m128d ax_p1 = _mm_loadu_pd(along_x + x + 1);
      const __m128d gx = pick2(
          _mm_and_pd(l1, r1), minmod2(ax_m1, ax_0),
          pick2(_mm_and_pd(r1, r2), minmod2(ax_0, ax_p1), pick2(_mm_and_pd(l1, l2), minmod2(ax_m1, ax_m2), zero)));
      const __m128d d1 = known2(down1 + x);
      const __m128d d2 = known2(down2 + x);
      const __m128d u1 = known2(up1 + x);
      const __m128d u2 = known2(up2 + x);
      const __m128d pd1 = _mm_loadu_pd(p_down1 + x);
      const __m128d ph = _mm_loadu_pd(p_here + x);
      const __m128d gy = pick2(_mm_and_pd(d1, u1), minmod2(pd1, ph),
                               pick2(_mm_and_pd(u1, u2), minmod2(ph, _mm_loadu_pd(p_up1 + x)),
                                     pick2(_mm_and_pd(d1, d2), minmod2(pd1, _mm_loadu_pd(p_down2 + x)), zero)));
      const __m128d zx = load2(z + x);
      const __m128d ddx = load2(rdx + x);
      const __m128d ddy = load2(rdy + x);
      const __m128d centred = _mm_and_pd(_mm_cmpeq_pd(ddx, zero), _mm_cmpeq_pd(ddy, zero));
      const __m128d finite = _mm_and_pd(_mm_cmplt_pd(_mm_and_pd(gx, magnitude), infinity),
                                        _mm_cmplt_pd(_mm_and_pd(gy, magnitude), infinity));
      const __m128d moves = _mm_andnot_pd(
          centred, _mm_and_pd(_mm_and_pd(_mm_cmpord_pd(zx, zx), _mm_cmplt_pd(load2(rcount + x), plane)), finite));
      const __m128d moved = _mm_sub_pd(_mm_sub_pd(zx, _mm_mul_pd(gx, ddx)), _mm_mul_pd(gy, ddy));
      // The unmoved height goes back to float exactly; the moved one rounds as a float cast does.
      _mm_storel_pi(reinterpret_cast<__m64*>(z + x), _mm_cvtpd_ps(pick2(moves, moved, zx)));
    }
#endif
    for (; x < w; ++x) {
      const bool l1 = !std::isnan(before[x - 1]);
      const bool l2 = !std::isnan(before[x - 2]);
      const bool r1 = !std::isnan(before[x + 1]);
      const bool r2 = !std::isnan(before[x + 2]);
      const double gx = pick(l1 && r1, minmod(along_x[x - 1], along_x[x]),
                             pick(r1 && r2, minmod(along_x[x], along_x[x + 1]),
                                  pick(l1 && l2, minmod(along_x[x - 1], along_x[x - 2]), 0.0)));
      const bool d1 = !std::isnan(down1[x]);
      const bool d2 = !std::isnan(down2[x]);
      const bool u1 = !std::isnan(up1[x]);
      const bool u2 = !std::isnan(up2[x]);
      const double gy =
          pick(d1 && u1, minmod(p_down1[x], p_here[x]),
               pick(u1 && u2, minmod(p_here[x], p_up1[x]), pick(d1 && d2, minmod(p_down1[x], p_down2[x]), 0.0)));
      const bool moves = !std::isnan(before[x]) && rcount[x] < kPlane && !(rdx[x] == 0.0F && rdy[x] == 0.0F) &&
                         std::isfinite(gx) && std::isfinite(gy);
      z[x] = pick(moves, static_cast<float>(z[x] - gx * rdx[x] - gy * rdy[x]), z[x]);
    }
  }
}

// The move of the whole grid at once, after the binning (when its bands of rows cannot follow the
// binning: see bin_samples), in bands of rows, one band per core at a time. The rows within two of
// a band's edge that the next band reads are copied before any band writes, so no full copy of the
// heights is needed.
void move_to_cell_centres(const grid::GridGeometry& g, const std::vector<float>& count, const float* dx,
                          const float* dy, std::vector<float>& elevation) {
  const int h = g.height;
  const auto uw = static_cast<std::size_t>(g.width);
  constexpr int kMinBandRows = 16;
  const int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int bands = std::clamp(h / kMinBandRows, 1, 4 * threads);
  auto band_start = [&](int b) { return static_cast<int>(static_cast<long long>(b) * h / bands); };
  // Rows [B - 2, B + 2) of every inner band start B, before the move.
  std::vector<float> saved(static_cast<std::size_t>(std::max(0, bands - 1)) * 4 * uw);
  for (int b = 1; b < bands; ++b) {
    for (int k = 0; k < 4; ++k) {
      const int r = band_start(b) - 2 + k;
      if (r >= 0 && r < h) {
        std::copy_n(elevation.data() + static_cast<std::size_t>(r) * uw, uw,
                    saved.data() + (static_cast<std::size_t>(b - 1) * 4 + k) * uw);
      }
    }
  }
  auto run_band = [&](int b) {
    const int y0 = band_start(b);
    const int y1 = band_start(b + 1);
    move_rows(g, count.data(), dx, dy, elevation.data(), y0, y1, [&](int r) -> const float* {
      if (r >= y0 && r < y1) {
        return elevation.data() + static_cast<std::size_t>(r) * uw;
      }
      const int bb = r < y0 ? b : b + 1;  // the band start B with r in [B - 2, B + 2)
      return saved.data() + (static_cast<std::size_t>(bb - 1) * 4 + (r - band_start(bb) + 2)) * uw;
    });
  };
  std::atomic<int> next{0};
  auto work = [&] {
    for (int b = next++; b < bands; b = next++) {
      run_band(b);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, bands); ++t) {
    pool.emplace_back(work);
  }
  work();
  for (auto& t : pool) {
    t.join();
  }
}

// The layers bin_samples fills.
struct Layers {
  grid::LayeredGrid grid;
  std::vector<float> point_roughness;
  // Written by the binning for every cell (first touched there, on every core), read by the move.
  std::unique_ptr<float[]> ground_dx;
  std::unique_ptr<float[]> ground_dy;
};

// Allocates and fills the layers bin_samples writes, on a thread of its own: mostly page faults,
// they overlap the sorting of the samples.
std::future<Layers> start_layers(const grid::GridGeometry& g, bool fit_cell_planes) {
  return std::async(std::launch::async, [g, fit_cell_planes] {
    const std::size_t n = fit_cell_planes ? g.cell_count() : 0;
    Layers made{grid::LayeredGrid(g), {}, {}, {}};
    made.grid.add(grid::layers::kElevation, NAN);
    made.grid.add(grid::layers::kMin, NAN);
    made.grid.add(grid::layers::kMax, NAN);
    made.grid.add(grid::layers::kCount, 0.0F);
    made.grid.add(grid::layers::kClutter, NAN);
    made.point_roughness = grid::detail::layer_of(n, NAN);
    if (n > 0) {
      made.ground_dx.reset(new float[n]);
      made.ground_dy.reset(new float[n]);
      grid::detail::prefer_huge_pages(made.ground_dx.get(), n * sizeof(float));
      grid::detail::prefer_huge_pages(made.ground_dy.get(), n * sizeof(float));
    }
    return made;
  });
}

// The binning shared by clouds and meshes: locate(i) gives the cell of sample i and its row (both
// kOutside for none), sample_of(i) for a sample inside the grid its cell, its height relative to
// z_offset and its position relative to the centre of its cell.
// Cells with at least kMinPlaneSamples samples are judged about the plane through them (so a
// sloping cell's high side is not taken for clutter); the others about the horizontal, as cells
// of a few samples cannot show a tilt.
//
// The samples are sorted by cell first (a stable two-level sort: into blocks of rows, by lists of
// pages, then within each block by cell, a counting sort), so that each cell is then judged from
// its own samples alone, in the order they came (the sums add up in the same order as one pass
// over the samples would: the layers do not depend on the number of threads). The blocks of rows
// go to the machine's cores, each writing only its own rows. Memory: the sample indices by block
// (4 bytes a sample, and at most a partly filled page of 2 KiB for every block and chunk) and one
// block's counts and samples (16 bytes each, twice), besides the layers. A block's samples are
// copied in cell order, so that a cell reads its own contiguously. locate() is called once a
// sample and sample_of() once within its block; they must give the same cell.
template <class LocateOf, class SampleOf>
Expected<grid::LayeredGrid> bin_samples(const grid::GridGeometry& g, std::size_t n, const LocateOf& locate,
                                        const SampleOf& sample_of, double z_offset, const RasterizeParams& params,
                                        std::future<Layers> made_layers) {
  if (n >= kOutside) {  // the samples are sorted by 32-bit index
    return Error{ErrorCode::kLimitExceeded, "rasterize: 2^32 samples or more", "max_points"};
  }
  const std::size_t n_cells = g.cell_count();
  const auto width = static_cast<std::size_t>(g.width);
  // Blocks of a power of two of rows, 513 to 1024 of them (so both cores share the work evenly).
  int block_shift = 0;
  while ((static_cast<std::size_t>(1024) << block_shift) < static_cast<std::size_t>(g.height)) {
    ++block_shift;
  }
  const std::size_t cells_per_block = (std::size_t{1} << block_shift) * width;
  const std::size_t n_blocks = (n_cells + cells_per_block - 1) / cells_per_block;
  // Level 1: one pass over the samples, in chunks on the machine's cores: each chunk appends the
  // samples it has of a block to its own list for the block, a chain of pages of kPage indices
  // taken in turn from the chunk's stretch of `order` (all full but the last). A block's samples are
  // then its lists' in chunk order: in their order, as a stable sort's.
  constexpr std::size_t kPage = 512;
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::size_t chunks = std::clamp<std::size_t>(n / 65536, 1, 4 * static_cast<std::size_t>(cores));
  // A chunk's stretch, of whole pages: its samples, plus a partly filled last page for every block
  // at most.
  auto stretch_begin = [&](std::size_t k) {
    return (k * n / chunks + kPage - 1) / kPage * kPage + k * (n_blocks + 1) * kPage;
  };
  const std::size_t stretch_end = stretch_begin(chunks);
  std::vector<std::size_t> first_page(chunks * n_blocks, kNone);
  std::vector<std::size_t> tail(chunks * n_blocks, 0);  // where a list's next index goes; 0 before its first page
  std::vector<std::size_t> next_page(stretch_end / kPage + 1, kNone);  // by page, the list's next page
  // Written in parallel, first touched there (no zero fill).
  std::unique_ptr<std::uint32_t[]> order(new std::uint32_t[std::max<std::size_t>(stretch_end, 1)]);
  grid::detail::prefer_huge_pages(order.get(), stretch_end * sizeof(std::uint32_t));
  grid::detail::for_chunks(n, chunks, [&](std::size_t k, std::size_t begin, std::size_t end) {
    std::size_t* first = &first_page[k * n_blocks];
    std::size_t* at = &tail[k * n_blocks];
    std::size_t free_page = stretch_begin(k);
    for (std::size_t i = begin; i < end; ++i) {
      const Located l = locate(i);
      if (l.row != kOutside) {
        std::size_t& t = at[l.row >> block_shift];
        if (t % kPage == 0) {  // no page yet, or its page is full (t > 0: a page never ends at 0)
          if (t == 0) {
            first[l.row >> block_shift] = free_page;
          } else {
            next_page[t / kPage - 1] = free_page;
          }
          t = free_page;
          free_page += kPage;
        }
        order[t++] = static_cast<std::uint32_t>(i);
      }
    }
  });
  // Calls visit(indices, count) for every run of block b's sample indices, in their order.
  auto for_runs_of = [&](std::size_t b, auto&& visit) {
    for (std::size_t k = 0; k < chunks; ++k) {
      const std::size_t end = tail[k * n_blocks + b];
      for (std::size_t p = first_page[k * n_blocks + b]; p != kNone; p = next_page[p / kPage]) {
        const bool last = end - p <= kPage;
        visit(order.get() + p, last ? end - p : kPage);
        if (last) {
          break;
        }
      }
    }
  };

  Layers made = made_layers.get();
  grid::LayeredGrid& grid = made.grid;
  auto& elevation = grid.layer(grid::layers::kElevation);
  auto& zmin = grid.layer(grid::layers::kMin);
  auto& zmax = grid.layer(grid::layers::kMax);
  auto& count = grid.layer(grid::layers::kCount);
  auto& clutter = grid.layer(grid::layers::kClutter);
  std::vector<float>& point_roughness = made.point_roughness;
  std::atomic<bool> any_plane{false};
  // Where the ground samples of the other cells lie relative to their centre [m].
  float* ground_dx = made.ground_dx.get();
  float* ground_dy = made.ground_dy.get();
  const auto band = static_cast<float>(params.ground_band_m);
  const auto clearance = static_cast<float>(params.clearance_height_m);

  // A cell of at most kFew samples, as judge_cell below judges it, to the bit, with SSE: always
  // kFew slots read (s[m, kFew) lie beyond the cell and are masked out) and every choice a mask, as
  // the number of samples and which of them are ground vary at random from cell to cell, so loops
  // and branches would mispredict. The lowest, second-lowest and highest are the same values
  // whichever order they are taken in (the heights are finite).
  constexpr std::size_t kFew = 4;
#if defined(__SSE2__)
  auto judge_few = [&](std::size_t c, const Sample* s, std::size_t m) {
    static_assert(sizeof(Sample) == 4 * sizeof(float) && kFew == 4, "one sample per SSE register");
    __m128 cells = _mm_loadu_ps(reinterpret_cast<const float*>(s));
    __m128 z = _mm_loadu_ps(reinterpret_cast<const float*>(s + 1));
    __m128 x = _mm_loadu_ps(reinterpret_cast<const float*>(s + 2));
    __m128 y = _mm_loadu_ps(reinterpret_cast<const float*>(s + 3));
    _MM_TRANSPOSE4_PS(cells, z, x, y);  // now z, x and y of slots 0-3
    const __m128 in =
        _mm_castsi128_ps(_mm_cmpgt_epi32(_mm_set1_epi32(static_cast<int>(m)), _mm_setr_epi32(0, 1, 2, 3)));
    auto pick4 = [](__m128 mask, __m128 yes, __m128 no) {
      return _mm_or_ps(_mm_and_ps(mask, yes), _mm_andnot_ps(mask, no));
    };
    const __m128 inf = _mm_set1_ps(INFINITY);
    const __m128 minus_inf = _mm_set1_ps(-INFINITY);
    // The lowest and second-lowest: the pairs (0, 1) and (2, 3) ordered, then merged.
    const __m128 zlo = pick4(in, z, inf);
    const __m128 swapped = _mm_shuffle_ps(zlo, zlo, _MM_SHUFFLE(2, 3, 0, 1));
    const __m128 pair_lo = _mm_min_ps(zlo, swapped);
    const __m128 pair_hi = _mm_max_ps(zlo, swapped);
    const __m128 other_lo = _mm_shuffle_ps(pair_lo, pair_lo, _MM_SHUFFLE(1, 0, 3, 2));
    const __m128 other_hi = _mm_shuffle_ps(pair_hi, pair_hi, _MM_SHUFFLE(1, 0, 3, 2));
    const float lo = _mm_cvtss_f32(_mm_min_ps(pair_lo, other_lo));
    const float lo2 = _mm_cvtss_f32(_mm_min_ps(_mm_max_ps(pair_lo, other_lo), _mm_min_ps(pair_hi, other_hi)));
    auto max_of = [](__m128 v) {
      const __m128 h = _mm_max_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
      return _mm_cvtss_f32(_mm_max_ps(h, _mm_shuffle_ps(h, h, _MM_SHUFFLE(1, 0, 3, 2))));
    };
    const float hi = max_of(pick4(in, z, minus_inf));
    const float ref = (m >= 4 && lo2 - lo > params.ground_band_m) ? lo2 : lo;
    const __m128 above = _mm_sub_ps(z, _mm_set1_ps(ref));
    const __m128 band4 = _mm_set1_ps(band);
    const __m128 ground = _mm_and_ps(in, _mm_and_ps(_mm_cmpge_ps(above, _mm_setzero_ps()), _mm_cmple_ps(above, band4)));
    const __m128 clutters =
        _mm_and_ps(in, _mm_and_ps(_mm_cmpgt_ps(above, band4), _mm_cmple_ps(above, _mm_set1_ps(clearance))));
    // The sums in the samples' order, adding 0 for the others (which leaves a sum as it was: none
    // of them can be -0 here).
    const __m128 zg = _mm_and_ps(ground, z);
    const __m128d z01 = _mm_cvtps_pd(zg);
    const __m128d z23 = _mm_cvtps_pd(_mm_movehl_ps(zg, zg));
    const double sum = ((0.0 + _mm_cvtsd_f64(z01)) + _mm_cvtsd_f64(_mm_unpackhi_pd(z01, z01)) + _mm_cvtsd_f64(z23)) +
                       _mm_cvtsd_f64(_mm_unpackhi_pd(z23, z23));
    constexpr std::array<float, 16> kLanes{0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};  // set bits of 0-15
    const float ground_n = kLanes[static_cast<std::size_t>(_mm_movemask_ps(ground))];
    const float clutter_top = max_of(pick4(clutters, z, minus_inf));
    const double ground_mean = sum / ground_n;
    elevation[c] = static_cast<float>(z_offset + ground_mean);
    zmin[c] = static_cast<float>(z_offset + lo);
    zmax[c] = static_cast<float>(z_offset + hi);
    count[c] = static_cast<float>(m);
    clutter[c] = clutter_top > -INFINITY ? static_cast<float>(clutter_top - ground_mean) : 0.0F;
    if (params.fit_cell_planes) {
      // The sums of x and of y in the samples' order, (((0 + v0) + v1) + v2) + v3, in lanes 0 and
      // 1 at once, then both divided by the count (the same roundings as one at a time).
      const __m128 gx = _mm_and_ps(ground, x);
      const __m128 gy = _mm_and_ps(ground, y);
      const __m128 xy01 = _mm_unpacklo_ps(gx, gy);  // x0 y0 x1 y1
      const __m128 xy23 = _mm_unpackhi_ps(gx, gy);  // x2 y2 x3 y3
      __m128 sums = _mm_add_ps(_mm_setzero_ps(), xy01);
      sums = _mm_add_ps(sums, _mm_movehl_ps(xy01, xy01));
      sums = _mm_add_ps(sums, xy23);
      sums = _mm_add_ps(sums, _mm_movehl_ps(xy23, xy23));
      const __m128 means = _mm_div_ps(sums, _mm_set1_ps(ground_n));
      ground_dx[c] = _mm_cvtss_f32(means);
      ground_dy[c] = _mm_cvtss_f32(_mm_shuffle_ps(means, means, _MM_SHUFFLE(1, 1, 1, 1)));
    }
  };
#endif
  static_assert(kFew < RasterizeParams::kMinPlaneSamples, "a cell of few samples is never dense");

  // One cell from its samples s[0, m) (in their order), of which s[0, kFew) can be read.
  auto judge_cell = [&](std::size_t c, const Sample* s, std::size_t m) {
#if defined(__SSE2__)
    if (m <= kFew) {
      judge_few(c, s, m);
      return false;
    }
#endif
    float lo = INFINITY;
    float lo2 = INFINITY;  // the second-lowest sample
    float hi = -INFINITY;
    for (std::size_t k = 0; k < m; ++k) {
      const float z = s[k].z;
      lo2 = std::min(lo2, std::max(lo, z));
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
    const float raw_lo = lo;
    // Dense cells are judged about their plane: the lowest samples again, about it.
    const bool dense = params.fit_cell_planes && m >= RasterizeParams::kMinPlaneSamples;
    Plane tilt;
    if (dense) {
      PlaneSums sums;
      for (std::size_t k = 0; k < m; ++k) {
        sums.add(s[k].x, s[k].y, s[k].z);
      }
      tilt = fit_plane(sums, g.resolution_m);
    }
    auto detrended = [&](std::size_t k) -> float {
      if (!tilt.tilted) {
        return s[k].z;
      }
      return static_cast<float>(s[k].z - tilt.a * s[k].x - tilt.b * s[k].y);
    };
    if (tilt.tilted) {
      lo = lo2 = INFINITY;
      for (std::size_t k = 0; k < m; ++k) {
        const float z = detrended(k);
        lo2 = std::min(lo2, std::max(lo, z));
        lo = std::min(lo, z);
      }
    }
    // In a cell of 4 or more samples, a lone sample more than the ground band below all others (a
    // multipath return) is not the ground: the reference becomes the second-lowest sample.
    const float ref = (m >= 4 && lo2 - lo > params.ground_band_m) ? lo2 : lo;
    double sum = 0.0;
    std::uint32_t ground_n = 0;
    float clutter_top = -INFINITY;
    PlaneSums ground_sums;
    float dx = 0.0F;
    float dy = 0.0F;
    for (std::size_t k = 0; k < m; ++k) {
      const float z = detrended(k);
      const float above = z - ref;
      if (above < 0.0F) {
        continue;  // the outlier below the ground
      }
      if (above <= band) {
        sum += z;
        ++ground_n;
        if (dense) {
          ground_sums.add(s[k].x, s[k].y, s[k].z);
        } else {
          dx += s[k].x;
          dy += s[k].y;
        }
      } else if (above <= clearance) {
        clutter_top = std::max(clutter_top, z);
      }
    }
    // The ground's height at the cell's centre: its plane there when the ground samples show one,
    // else their mean.
    double ground = sum / ground_n;
    if (dense && ground_sums.n >= RasterizeParams::kMinPlaneSamples) {
      const Plane p = fit_plane(ground_sums, g.resolution_m);
      if (tilt.tilted) {
        ground = p.c;
      }
      point_roughness[c] = static_cast<float>(p.rms);
    }
    elevation[c] = static_cast<float>(z_offset + ground);
    zmin[c] = static_cast<float>(z_offset + raw_lo);
    zmax[c] = static_cast<float>(z_offset + hi);
    count[c] = static_cast<float>(m);
    clutter[c] = std::isfinite(clutter_top) ? static_cast<float>(clutter_top - sum / ground_n) : 0.0F;
    if (params.fit_cell_planes) {
      ground_dx[c] = dx / static_cast<float>(ground_n);
      ground_dy[c] = dy / static_cast<float>(ground_n);
    }
    return dense;
  };

  // Level 2: each block's samples sorted by cell, then its cells judged, in strips of whole blocks.
  // With fit_cell_planes, when the strips can be of 8 rows or more while every core still gets many,
  // a strip's inner rows (all but two at either edge) are moved to the cell centres as soon as it is
  // judged, while its layers are still in the cache; the rows at the strips' edges, which read the
  // next strip, are moved at the end from copies of the inner rows next to them as they were before
  // their move. Otherwise the whole grid is moved at the end.
  const int h = g.height;
  const auto uw = static_cast<std::size_t>(g.width);
  const int block_rows = 1 << block_shift;
  const int strip_rows_wanted = h / (64 * cores) / block_rows * block_rows;  // parallel_rows: 64 strips a core
  const bool move_in_strips = params.fit_cell_planes && strip_rows_wanted >= 8;
  const int strip_blocks = move_in_strips ? strip_rows_wanted / block_rows : 1;
  const int n_strips = static_cast<int>((n_blocks + strip_blocks - 1) / strip_blocks);
  auto strip_first_row = [&](int strip) { return std::min(h, strip * strip_blocks * block_rows); };
  // Rows y0 + 2, y0 + 3, y1 - 4 and y1 - 3 of strip [y0, y1) before its move.
  // (Not filled first: a strip writes its rows before the end reads them, and only those of
  // strips that moved their inner rows are read.)
  std::unique_ptr<float[]> before_move(move_in_strips ? new float[static_cast<std::size_t>(n_strips) * 4 * uw]
                                                      : nullptr);
  // Whether the binning moves a strip's inner rows itself: all but a short last strip.
  auto moves_inner_rows = [&](int strip) { return strip_first_row(strip + 1) - strip_first_row(strip) >= 8; };
  const bool finished =
      grid::detail::parallel_rows(n_strips, params.progress, "rasterize", [&](int strip_begin, int strip_end) {
        std::vector<std::uint32_t> start;
        std::vector<Sample> unsorted;  // the block's samples in their order, cells within the block
        std::vector<Sample> sorted;
        bool dense_seen = false;
        for (int strip = strip_begin; strip < strip_end; ++strip) {
          const auto block_end = std::min(n_blocks, static_cast<std::size_t>(strip + 1) * strip_blocks);
          for (auto b = static_cast<std::size_t>(strip) * strip_blocks; b < block_end; ++b) {
            const std::size_t c0 = b * cells_per_block;
            const std::size_t c1 = std::min(n_cells, c0 + cells_per_block);
            std::size_t m = 0;
            for_runs_of(b, [&](const std::uint32_t*, std::size_t run) { m += run; });
            start.assign(c1 - c0 + 1, 0);
            unsorted.resize(m);
            Sample* into = unsorted.data();
            for_runs_of(b, [&](const std::uint32_t* samples, std::size_t run) {
              for (std::size_t k = 0; k < run; ++k) {
                Sample& sample = into[k];
                sample = sample_of(samples[k]);
                sample.cell -= static_cast<std::uint32_t>(c0);
                ++start[sample.cell + 1];
              }
              into += run;
            });
            for (std::size_t c = 1; c < start.size(); ++c) {
              start[c] += start[c - 1];
            }
            sorted.resize(m + kFew);  // judge_few reads kFew slots from a cell's first
            for (std::size_t k = 0; k < m; ++k) {
              sorted[start[unsorted[k].cell]++] = unsorted[k];
            }
            // start[c] is now the end of cell c's samples (the start of cell c + 1).
            std::uint32_t begin = 0;
            for (std::size_t c = c0; c < c1; ++c) {
              const std::uint32_t end = start[c - c0];
              if (end > begin) {
                dense_seen = judge_cell(c, sorted.data() + begin, end - begin) || dense_seen;
              } else if (params.fit_cell_planes) {
                ground_dx[c] = 0.0F;
                ground_dy[c] = 0.0F;
              }
              begin = end;
            }
          }
          const int y0 = strip_first_row(strip);
          const int y1 = strip_first_row(strip + 1);
          if (move_in_strips && moves_inner_rows(strip)) {
            const int kept[4] = {y0 + 2, y0 + 3, y1 - 4, y1 - 3};
            for (int k = 0; k < 4; ++k) {
              std::copy_n(elevation.data() + static_cast<std::size_t>(kept[k]) * uw, uw,
                          before_move.get() + (static_cast<std::size_t>(strip) * 4 + k) * uw);
            }
            move_rows(g, count.data(), ground_dx, ground_dy, elevation.data(), y0 + 2, y1 - 2,
                      [&](int r) { return elevation.data() + static_cast<std::size_t>(r) * uw; });
          }
        }
        if (dense_seen) {
          any_plane.store(true, std::memory_order_relaxed);
        }
      });
  if (!finished) {
    return Error{ErrorCode::kCancelled, "rasterize: cancelled"};
  }
  if (move_in_strips) {
    // The rows not yet moved, run by run: the rows next to a run were moved with their strip, and
    // are read from their copies from before.
    std::vector<std::pair<int, int>> runs;
    auto leave = [&](int a, int b) {  // rows [a, b) not moved yet, joined to the run before
      if (!runs.empty() && runs.back().second == a) {
        runs.back().second = b;
      } else {
        runs.emplace_back(a, b);
      }
    };
    for (int strip = 0; strip < n_strips; ++strip) {
      const int y0 = strip_first_row(strip);
      const int y1 = strip_first_row(strip + 1);
      if (moves_inner_rows(strip)) {
        leave(y0, y0 + 2);
        leave(y1 - 2, y1);
      } else {
        leave(y0, y1);
      }
    }
    auto copy_before = [&](int r) -> const float* {
      const int strip = (r / block_rows) / strip_blocks;
      const int y0 = strip_first_row(strip);
      const int k = r < y0 + 4 ? r - (y0 + 2) : 2 + r - (strip_first_row(strip + 1) - 4);
      return before_move.get() + (static_cast<std::size_t>(strip) * 4 + k) * uw;
    };
    grid::detail::parallel_rows(static_cast<int>(runs.size()), [&](int k_begin, int k_end) {
      for (int k = k_begin; k < k_end; ++k) {
        const int a = runs[static_cast<std::size_t>(k)].first;  // (no structured binding: captured below)
        const int b = runs[static_cast<std::size_t>(k)].second;
        move_rows(g, count.data(), ground_dx, ground_dy, elevation.data(), a, b, [&](int r) -> const float* {
          return r >= a && r < b ? elevation.data() + static_cast<std::size_t>(r) * uw : copy_before(r);
        });
      }
    });
  } else if (params.fit_cell_planes) {
    move_to_cell_centres(g, count, ground_dx, ground_dy, elevation);
  }
  if (any_plane.load()) {
    grid.add(grid::layers::kPointRoughness, std::move(point_roughness));
  }
  if (params.progress) {
    params.progress("rasterize", 1.0);
  }
  return std::move(made.grid);
}

Status check_params(const grid::GridGeometry& g, const RasterizeParams& params) {
  if (g.empty() || !(g.resolution_m > 0.0)) {
    return Error{ErrorCode::kInvalidArgument, "rasterize: the grid geometry is empty"};
  }
  if (g.cell_count() >= kOutside) {
    return Error{ErrorCode::kLimitExceeded, "rasterize: more than 2^32 cells", "max_cells"};
  }
  if (!(params.ground_band_m >= 0.0) || !(params.clearance_height_m >= params.ground_band_m)) {
    return Error{ErrorCode::kInvalidArgument, "rasterize: need 0 <= ground_band_m <= clearance_height_m"};
  }
  return {};
}

}  // namespace

Expected<grid::GridGeometry> geometry_from_bounds(const Bounds3& bounds, double cell_size_m, std::size_t max_cells) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
    return Error{ErrorCode::kInvalidArgument, "cell size must be a positive number of metres"};
  }
  if (bounds.empty() || !bounds.min_m.allFinite() || !bounds.max_m.allFinite()) {
    // Bad data, not a bad parameter: no point with finite coordinates (an all-NODATA raster, an
    // empty cloud) or coordinates too far apart for the map frame.
    return Error{ErrorCode::kParse, "the data have no extent (no points, or coordinates not finite or too far apart)"};
  }
  grid::GridGeometry g;
  g.resolution_m = cell_size_m;
  const Eigen::Vector2d lo = (bounds.min_m.head<2>() / cell_size_m).array().floor() * cell_size_m;
  const Eigen::Vector2d cells = ((bounds.max_m.head<2>() - lo) / cell_size_m).array().floor() + 1.0;
  if (cells.x() * cells.y() > static_cast<double>(max_cells) || cells.maxCoeff() > 1e9) {
    return Error{ErrorCode::kLimitExceeded,
                 "a grid of " + std::to_string(static_cast<long long>(cells.x())) + " x " +
                     std::to_string(static_cast<long long>(cells.y())) + " cells of " + compact_number(cell_size_m) +
                     " m exceeds the limit of " + std::to_string(max_cells) + " cells; use larger cells",
                 "max_cells"};
  }
  g.origin_m = lo;
  g.width = static_cast<int>(cells.x());
  g.height = static_cast<int>(cells.y());
  return g;
}

Expected<grid::LayeredGrid> rasterize(const PointCloud& cloud, const grid::GridGeometry& g,
                                      const RasterizeParams& params) {
  if (Status s = check_params(g, params); !s) {
    return s.error();
  }
  std::future<Layers> made_layers = start_layers(g, params.fit_cell_planes);
  const double inv = 1.0 / g.resolution_m;
  const Eigen::Vector2d shift = cloud.offset_m.head<2>() - g.origin_m;
  // A point's cell, computed again each time it is asked for (cheaper than keeping 4 bytes a point),
  // and for a located sample also its position relative to the cell's centre [m] (for the in-cell
  // plane and the move to the centre).
  const auto width = static_cast<std::uint32_t>(g.width);
#if defined(__SSE2__)
  // x and y in the two lanes at once, with the same operations as the one-lane code below (so the
  // same cells and offsets to the bit): the column and row truncated from the position in cells
  // (below 2^31 inside the grid), the offset from the centre rounded from double to float.
  const __m128d shift2 = _mm_set_pd(shift.y(), shift.x());
  const __m128d inv2 = _mm_set1_pd(inv);
  const __m128d size2 = _mm_set_pd(g.height, g.width);
  const __m128d res2 = _mm_set1_pd(g.resolution_m);
  const __m128d half2 = _mm_set1_pd(0.5 * g.resolution_m);
  auto shifted = [&](const float* p) {  // (x, y) + shift [m]
    return _mm_add_pd(shift2, _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)))));
  };
  auto column_row = [](__m128i cr) {
    return std::pair{static_cast<std::uint32_t>(_mm_cvtsi128_si32(cr)),
                     static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_shuffle_epi32(cr, _MM_SHUFFLE(1, 1, 1, 1))))};
  };
  auto locate = [&](std::size_t i) -> Located {
    const float* p = cloud.points[i].data();
    const __m128d f = _mm_mul_pd(shifted(p), inv2);
    const __m128d inside = _mm_and_pd(_mm_cmpge_pd(f, _mm_setzero_pd()), _mm_cmplt_pd(f, size2));
    if (_mm_movemask_pd(inside) == 3 && std::isfinite(p[2])) {
      const auto [column, row] = column_row(_mm_cvttpd_epi32(f));
      return {row * width + column, row};
    }
    return {kOutside, kOutside};
  };
  auto sample_of = [&](std::size_t i) -> Sample {
    const float* p = cloud.points[i].data();
    const __m128d q = shifted(p);
    const __m128i cr = _mm_cvttpd_epi32(_mm_mul_pd(q, inv2));
    const __m128 offset = _mm_cvtpd_ps(_mm_sub_pd(_mm_sub_pd(q, _mm_mul_pd(res2, _mm_cvtepi32_pd(cr))), half2));
    const auto [column, row] = column_row(cr);
    return {row * width + column, p[2], _mm_cvtss_f32(offset),
            _mm_cvtss_f32(_mm_shuffle_ps(offset, offset, _MM_SHUFFLE(1, 1, 1, 1)))};
  };
#else
  auto locate = [&](std::size_t i) -> Located {
    const Eigen::Vector3f& p = cloud.points[i];
    const double fx = (shift.x() + p.x()) * inv;
    const double fy = (shift.y() + p.y()) * inv;
    if (fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height && std::isfinite(p.z())) {
      const auto row = static_cast<std::uint32_t>(fy);
      return {row * width + static_cast<std::uint32_t>(fx), row};
    }
    return {kOutside, kOutside};
  };
  const double res = g.resolution_m;
  const double half = 0.5 * g.resolution_m;
  auto sample_of = [&](std::size_t i) -> Sample {
    const Eigen::Vector3f& p = cloud.points[i];
    const double qx = shift.x() + p.x();
    const double qy = shift.y() + p.y();
    const auto column = static_cast<std::uint32_t>(qx * inv);
    const auto row = static_cast<std::uint32_t>(qy * inv);
    return {row * width + column, p.z(), static_cast<float>(qx - res * column - half),
            static_cast<float>(qy - res * row - half)};
  };
#endif
  return bin_samples(g, cloud.size(), locate, sample_of, cloud.offset_m.z(), params, std::move(made_layers));
}

Expected<grid::LayeredGrid> rasterize(const TriangleMesh& mesh, const grid::GridGeometry& g,
                                      const RasterizeParams& params) {
  if (Status s = check_params(g, params); !s) {
    return s.error();
  }
  // A mesh's samples are exact surface heights: no in-cell plane (its triangles give the cells).
  RasterizeParams mesh_params = params;
  mesh_params.fit_cell_planes = false;
  std::future<Layers> made_layers = start_layers(g, mesh_params.fit_cell_planes);
  const double inv = 1.0 / g.resolution_m;
  const Eigen::Vector2d shift = mesh.offset_m.head<2>() - g.origin_m;
  std::vector<std::uint32_t> cells;
  std::vector<float> z;
  cells.reserve(mesh.vertices.size() * 2);
  z.reserve(mesh.vertices.size() * 2);
  // Vertices in grid units (cell (i, j) has its centre at (i + 0.5, j + 0.5)).
  std::vector<Eigen::Vector2d> uv(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& p = mesh.vertices[i];
    uv[i] = Eigen::Vector2d((shift.x() + p.x()) * inv, (shift.y() + p.y()) * inv);
    const grid::Index c(static_cast<int>(std::floor(uv[i].x())), static_cast<int>(std::floor(uv[i].y())));
    if (g.contains(c) && std::isfinite(p.z())) {
      cells.push_back(static_cast<std::uint32_t>(g.linear(c)));
      z.push_back(p.z());
    }
  }
  detail::ProgressTicker ticker(params.progress, "triangles", mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= uv.size() || tri[1] >= uv.size() || tri[2] >= uv.size()) {
      return Error{ErrorCode::kInvalidArgument,
                   "rasterize: triangle " + std::to_string(t) + " has a vertex index out of range"};
    }
    const Eigen::Vector2d& a = uv[tri[0]];
    const Eigen::Vector2d& b = uv[tri[1]];
    const Eigen::Vector2d& c = uv[tri[2]];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-12 || !std::isfinite(det)) {
      continue;  // vertical or degenerate in plan view: its vertices were binned above
    }
    const double za = mesh.vertices[tri[0]].z();
    const double zb = mesh.vertices[tri[1]].z();
    const double zc = mesh.vertices[tri[2]].z();
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}) - 0.5)));
    const int x1 = std::min(g.width - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}) - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}) - 0.5)));
    const int y1 = std::min(g.height - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}) - 0.5)));
    constexpr double kEps = -1e-9;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5;
        const double py = y + 0.5;
        const double w1 = ((px - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (py - a.y())) / det;
        const double w2 = ((b.x() - a.x()) * (py - a.y()) - (px - a.x()) * (b.y() - a.y())) / det;
        const double w0 = 1.0 - w1 - w2;
        if (w0 >= kEps && w1 >= kEps && w2 >= kEps) {
          cells.push_back(static_cast<std::uint32_t>(static_cast<std::size_t>(y) * g.width + x));
          z.push_back(static_cast<float>(w0 * za + w1 * zb + w2 * zc));
        }
      }
    }
    if (!ticker.tick(t)) {
      return Error{ErrorCode::kCancelled, "rasterize: cancelled"};
    }
  }
  return bin_samples(
      g, cells.size(),
      [&cells, width = static_cast<std::uint32_t>(g.width)](std::size_t i) {
        return Located{cells[i], cells[i] / width};
      },
      [&cells, &z](std::size_t i) {
        return Sample{cells[i], z[i], 0.0F, 0.0F};
      },
      mesh.offset_m.z(), mesh_params, std::move(made_layers));
}

grid::LayeredGrid grid_from_raster(const grid::Raster& raster) {
  grid::LayeredGrid grid(raster.geometry);
  grid.add(grid::layers::kElevation, grid::detail::copy_of(raster.values));
  grid.add(grid::layers::kMin, grid::detail::copy_of(raster.values));
  grid.add(grid::layers::kMax, grid::detail::copy_of(raster.values));
  auto& count = grid.add(grid::layers::kCount, 0.0F);
  auto& clutter = grid.add(grid::layers::kClutter, NAN);
  for (std::size_t i = 0; i < raster.values.size(); ++i) {
    if (!std::isnan(raster.values[i])) {
      count[i] = 1.0F;
      clutter[i] = 0.0F;
    }
  }
  return grid;
}

Expected<std::size_t> fill_holes(grid::LayeredGrid& grid, double radius_m, const grid::ProgressCallback& progress) {
  const grid::GridGeometry& g = grid.geometry();
  auto& elevation = grid.layer(grid::layers::kElevation);
  if (!(radius_m > 0.0)) {
    return std::size_t{0};
  }
  // Clipped to the grid (equivalent: no cell lies farther away); 1e9 m once overflowed the int
  // and made the work grow with the radius squared.
  const int r = static_cast<int>(
      std::min(std::floor(radius_m / g.resolution_m), static_cast<double>(std::max(g.width, g.height))));
  if (r < 1) {
    return std::size_t{0};  // a radius below one cell reaches no other cell's centre: nothing to fill
  }
  const double r2 = (radius_m / g.resolution_m) * (radius_m / g.resolution_m) + 1e-9;
  const int w = g.width;
  const int h = g.height;
  // next_known[i]: the first column at or right of cell i's whose cell in the row is known (w if
  // none), so that a row of the window without a known cell costs one look-up.
  std::vector<int> next_known = grid::detail::layer_of(elevation.size(), 0);
  grid::detail::parallel_rows(h, [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * w;
      int next = w;
      for (int x = w - 1; x >= 0; --x) {
        next = std::isnan(elevation[row + x]) ? next : x;
        next_known[row + x] = next;
      }
    }
  });
  // Each row is computed from the known cells alone, so rows are independent. A cell is filled
  // when its nearest known cell lies within the radius: the nearest is in the window whenever any
  // known cell within the radius is, and its distance is taken as the float that the exact
  // distance transform gives (sqrt of the integer squared distance in cells, times the cell size).
  std::vector<std::vector<std::pair<int, float>>> filled_rows(static_cast<std::size_t>(h));
  const bool finished = grid::detail::parallel_rows(h, progress, "fill", [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        if (!std::isnan(elevation[row + x])) {
          continue;
        }
        const int x0 = std::max(-r, -x);
        const int x1 = std::min(r, w - 1 - x);
        double wsum = 0.0;
        double zsum = 0.0;
        double nearest = INFINITY;
        for (int dy = std::max(-r, -y); dy <= std::min(r, h - 1 - y); ++dy) {
          const std::size_t other = static_cast<std::size_t>(y + dy) * w;
          for (int dx = next_known[other + x + x0] - x; dx <= x1; ++dx) {
            const std::size_t j = other + x + dx;
            if (std::isnan(elevation[j])) {
              continue;
            }
            const double d2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
            if (d2 > r2) {
              continue;
            }
            const double wt = 1.0 / d2;
            wsum += wt;
            zsum += wt * elevation[j];
            nearest = std::min(nearest, d2);
          }
        }
        if (wsum > 0.0 && static_cast<float>(std::sqrt(nearest) * g.resolution_m) <= radius_m * (1.0 + 1e-9)) {
          filled_rows[static_cast<std::size_t>(y)].emplace_back(x, static_cast<float>(zsum / wsum));
        }
      }
    }
  });
  if (!finished) {
    return Error{ErrorCode::kCancelled, "fill: cancelled"};
  }
  std::vector<float>* zmin = grid.has(grid::layers::kMin) ? &grid.layer(grid::layers::kMin) : nullptr;
  std::vector<float>* zmax = grid.has(grid::layers::kMax) ? &grid.layer(grid::layers::kMax) : nullptr;
  std::vector<float>* clutter = grid.has(grid::layers::kClutter) ? &grid.layer(grid::layers::kClutter) : nullptr;
  std::size_t filled = 0;
  for (int y = 0; y < h; ++y) {
    for (const auto& [x, v] : filled_rows[static_cast<std::size_t>(y)]) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      ++filled;
      elevation[i] = v;
      if (zmin != nullptr) {
        (*zmin)[i] = v;
      }
      if (zmax != nullptr) {
        (*zmax)[i] = v;
      }
      if (clutter != nullptr) {
        (*clutter)[i] = 0.0F;
      }
    }
  }
  return filled;
}

}  // namespace ridgeline::terrain
