#include "ridgeline/planning/PaperMaps.hpp"

#include <cmath>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/planning/GridPlanner.hpp"

namespace ridgeline::planning {
namespace {

grid::GridGeometry paper_geometry() {
  grid::GridGeometry g;
  g.width = 36;
  g.height = 36;
  g.resolution_m = 1.0;
  return g;
}

void block_rect(grid::CostGrid& grid, int x0, int y0, int x1, int y1) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      grid.at(grid::Index(x, y)) = grid::CostGrid::kLethal;
    }
  }
}

}  // namespace

PaperMap paper_l_shape_map() {
  PaperMap m{grid::CostGrid(paper_geometry()), grid::Index(4, 2), grid::Index(31, 32)};
  block_rect(m.grid, 16, 8, 17, 22);  // the upright of the L, across the line from start to goal
  block_rect(m.grid, 8, 21, 17, 22);  // its foot at the top, pointing back over the start
  return m;
}

PaperMap paper_mountain_map(std::uint64_t seed) {
  for (;; ++seed) {
    PaperMap m{grid::CostGrid(paper_geometry()), grid::Index(0, 26), grid::Index(35, 20)};
    Random rng(seed);
    // Clustered blobs of irregular outline, like outcrops and stands of trees on a slope.
    const int blobs = 15;
    for (int b = 0; b < blobs; ++b) {
      const double cx = rng.uniform(2.0, 34.0);
      const double cy = rng.uniform(2.0, 34.0);
      const double r = rng.uniform(1.2, 3.2);
      const double stretch = rng.uniform(0.6, 1.6);
      // (Pi and 2 pi to 14 digits, not kPi: the shipped paper maps were drawn with these bounds.)
      const double angle = rng.uniform(0.0, 3.14159265358979);
      const double phase = rng.uniform(0.0, 6.28318530717959);
      for (int y = 0; y < 36; ++y) {
        for (int x = 0; x < 36; ++x) {
          const double dx = x + 0.5 - cx;
          const double dy = y + 0.5 - cy;
          const double u = (dx * std::cos(angle) + dy * std::sin(angle)) / stretch;
          const double v = (-dx * std::sin(angle) + dy * std::cos(angle)) * stretch;
          const double theta = std::atan2(v, u);
          const double edge = r * (1.0 + 0.25 * std::sin(3.0 * theta + phase));
          if (u * u + v * v <= edge * edge) {
            m.grid.at(grid::Index(x, y)) = grid::CostGrid::kLethal;
          }
        }
      }
    }
    for (const auto& c : {m.start, m.goal}) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const grid::Index n = c + grid::Index(dx, dy);
          if (m.grid.geometry.contains(n)) {
            m.grid.at(n) = grid::CostGrid::kFree;
          }
        }
      }
    }
    if (plan(m.grid, m.start, m.goal).found()) {
      return m;
    }
  }
}

}  // namespace ridgeline::planning
