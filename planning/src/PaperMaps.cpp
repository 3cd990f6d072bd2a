#include "ridgeline/planning/PaperMaps.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/planning/StaticField.hpp"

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

namespace {

// A map of `width_m` x `height_m` in 0.5 m cells with lethal rectangles [x0, x1) x [y0, y1) (cell
// centres inside), as scripts/make_scene_maps.py draws data/maps/.
grid::CostGrid rect_map(double width_m, double height_m, const std::vector<std::array<double, 4>>& rects) {
  grid::GridGeometry g;
  g.resolution_m = 0.5;
  g.width = static_cast<int>(std::lround(width_m / 0.5));
  g.height = static_cast<int>(std::lround(height_m / 0.5));
  grid::CostGrid grid(g);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Position c = g.center(grid::Index(x, y));
      for (const auto& r : rects) {
        if (c.x() >= r[0] && c.x() < r[1] && c.y() >= r[2] && c.y() < r[3]) {
          grid.at(grid::Index(x, y)) = grid::CostGrid::kLethal;
        }
      }
    }
  }
  return grid;
}

MovingObstacle reciprocal(int id, const Position& from, const Position& to, double speed_mps) {
  MovingObstacle o;
  o.id = id;
  o.model = MotionModel::kReciprocal;
  o.from = from;
  o.to = to;
  o.speed_mps = speed_mps;
  o.radius_m = 0.5;
  return o;
}

}  // namespace

std::vector<PaperLocalScene> paper_local_scenes(const SimulationParams& base, std::uint64_t seed) {
  std::vector<PaperLocalScene> out;
  SimulationParams params = base;
  params.search.algorithm = Algorithm::kImprovedExpWeighted;

  PaperLocalScene apf_only{"fig6_apf_only", "Fig. 6(a): the APF alone on two long strip barriers", {}, params};
  apf_only.scene.grid = rect_map(36, 24, {{12, 13, 4, 24}, {23, 24, 0, 20}});
  apf_only.scene.start = Position(3, 12);
  apf_only.scene.goal = Position(33, 12);
  apf_only.params.mode = LocalMode::kApfOnly;
  apf_only.params.apf.variant = ApfVariant::kTraditional;
  out.push_back(apf_only);

  PaperLocalScene strips{"fig6_fusion", "Fig. 6(b): two long strip barriers across the straight line", {}, params};
  strips.scene.grid = rect_map(36, 24, {{12, 13, 4, 24}, {23, 24, 0, 20}});
  strips.scene.start = Position(3, 12);
  strips.scene.goal = Position(33, 12);
  out.push_back(strips);

  PaperLocalScene trap{
      "fig6_secondary_planning", "Fig. 6(c): strong repulsion makes a 3 m gap a local minimum", {}, params};
  trap.scene.grid = rect_map(36, 24, {{17, 18, 0, 10.5}, {17, 18, 13.5, 19}});
  trap.scene.start = Position(3, 12);
  trap.scene.goal = Position(33, 12);
  trap.params.apf.k_rep = 3.0;
  trap.params.apf.influence_radius_m = 2.0;
  out.push_back(trap);

  PaperLocalScene dynamic{"fig7_dynamic", "Fig. 7: three obstacles crossing the route", {}, params};
  dynamic.scene.grid = rect_map(40, 20, {{8, 10, 1, 5}, {14, 17, 14, 18}, {26, 29, 2, 6}, {34, 36, 14, 18}});
  dynamic.scene.start = Position(2, 10);
  dynamic.scene.goal = Position(38, 10);
  dynamic.scene.moving_obstacles = {reciprocal(1, {8, 16}, {16, 4}, 0.8), reciprocal(2, {19, 10}, {25, 10}, 0.6),
                                    reciprocal(3, {31, 3}, {31, 17}, 1.0)};
  out.push_back(dynamic);

  // Fig. 7 on the mountain map: its cells scaled to 1.5 m.
  PaperMap m = paper_mountain_map(seed);
  PaperLocalScene mountain{
      "fig7_mountain", "Fig. 7 on the 36 x 36 mountain map: obstacles crossing at the route's turns", {}, params};
  mountain.scene.grid = m.grid;
  mountain.scene.grid.geometry.resolution_m = 1.5;
  const grid::GridGeometry& g = mountain.scene.grid.geometry;
  mountain.scene.start = g.center(m.start);
  mountain.scene.goal = g.center(m.goal);
  auto sim = Simulation::create(mountain.scene, params);
  if (sim && !sim->finished()) {
    const std::vector<Position> waypoints = sim->result().plan.waypoints;
    const StaticField field(mountain.scene.grid);
    const double speeds[] = {0.6, 0.8, 1.0};
    // Across the route near its turns (the inner waypoints), where the rocks it turns round are
    // near: reciprocal obstacles on 5 m lines square to a leg, 1.5 to 6 m past a turn or
    // before it, whose lines keep clear of the rocks, the start and the goal; the first three
    // candidates in route order that are at least 4 m apart.
    for (std::size_t w = 1; w + 1 < waypoints.size(); ++w) {
      for (const int side : {1, -1}) {
        const Position leg = side > 0 ? waypoints[w + 1] - waypoints[w] : waypoints[w - 1] - waypoints[w];
        const Position dir = leg.normalized();
        const Position across(-dir.y(), dir.x());
        for (const double past : {1.5, 3.0, 4.5, 6.0}) {
          const std::size_t n = mountain.scene.moving_obstacles.size();
          if (n == 3 || past > leg.norm() - 1.0) {
            break;
          }
          const Position c = waypoints[w] + past * dir;
          bool clear = std::all_of(mountain.scene.moving_obstacles.begin(), mountain.scene.moving_obstacles.end(),
                                   [&](const MovingObstacle& o) { return (0.5 * (o.from + o.to) - c).norm() >= 4.0; });
          const MovingObstacle o = reciprocal(static_cast<int>(n) + 1, c - 2.5 * across, c + 2.5 * across, speeds[n]);
          for (double t = 0.0; t <= 5.0 && clear; t += 0.25) {
            const Position p = o.from + t * across;
            clear = g.contains(g.cell_at(p)) && field.clearance_m(p) > o.radius_m &&
                    (p - mountain.scene.start).norm() > 3.0 && (p - mountain.scene.goal).norm() > 3.0;
          }
          if (clear) {
            mountain.scene.moving_obstacles.push_back(o);
          }
        }
      }
    }
  }
  out.push_back(mountain);
  return out;
}

}  // namespace ridgeline::planning
