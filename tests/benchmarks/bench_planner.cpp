// Global planner throughput on a 2048x2048 grid, side by side with Boost Graph Library's
// astar_search on the same graph and queries; checks that both find identical path costs and
// prints expansions per second and the speed ratio. Then the direction-aware planner (issue 16) on
// the same grid and queries with a hilly elevation layer: 8 and 16 neighbours, distance and time, and 8 neighbours
// with a turning cost ((cell, heading) states). Times are wall clock
// and the thread's CPU time (the latter is what a busy shared machine leaves comparable); with --repeat R every query
// of every planner runs R times and its fastest run counts (the same rule for both planners).
//
//   bench_planner [--size N] [--queries Q] [--blocked FRACTION] [--seed S] [--repeat R] [--no-bgl]
//                 [--no-costs] [--no-terrain]
#include <boost/graph/astar_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/planning/TerrainCost.hpp"

namespace {

using ridgeline::Random;
using ridgeline::grid::CostGrid;
using ridgeline::grid::Index;
using ridgeline::planning::GridPlanner;
using ridgeline::planning::Heuristic;
using ridgeline::planning::SearchParams;

struct Args {
  int size{2048};
  int queries{20};
  double blocked{0.25};
  std::uint64_t seed{1};
  int repeat{1};
  bool bgl{true};
  bool costs{true};
  bool terrain{true};
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--no-bgl" || k == "--no-costs" || k == "--no-terrain") {
      (k == "--no-bgl" ? a.bgl : k == "--no-costs" ? a.costs : a.terrain) = false;
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", k.c_str());
      std::exit(2);
    }
    if (k == "--size") {
      a.size = std::atoi(argv[i + 1]);
    } else if (k == "--queries") {
      a.queries = std::atoi(argv[i + 1]);
    } else if (k == "--blocked") {
      a.blocked = std::atof(argv[i + 1]);
    } else if (k == "--repeat") {
      a.repeat = std::max(1, std::atoi(argv[i + 1]));
    } else if (k == "--seed") {
      a.seed = std::strtoull(argv[i + 1], nullptr, 10);
    } else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

// Terrain-like grid: clustered obstacles (blobs) covering about `blocked` of the cells, and a
// smooth cost field on the free ones.
CostGrid make_grid(const Args& a) {
  ridgeline::grid::GridGeometry g;
  g.width = a.size;
  g.height = a.size;
  g.resolution_m = 0.5;
  CostGrid grid(g);
  Random rng(a.seed);
  for (int y = 0; y < a.size; ++y) {
    for (int x = 0; x < a.size; ++x) {
      grid.at(Index(x, y)) =
          a.costs ? static_cast<float>(0.25 * (1.0 + std::sin(x * 0.013) * std::cos(y * 0.017))) : 0.0F;
    }
  }
  const double target = a.blocked * a.size * a.size;
  double covered = 0.0;
  while (covered < target) {
    const int cx = rng.uniform_int(0, a.size - 1);
    const int cy = rng.uniform_int(0, a.size - 1);
    const int r = rng.uniform_int(2, 12);
    for (int y = std::max(0, cy - r); y <= std::min(a.size - 1, cy + r); ++y) {
      for (int x = std::max(0, cx - r); x <= std::min(a.size - 1, cx + r); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r && !std::isinf(grid.at(Index(x, y)))) {
          grid.at(Index(x, y)) = CostGrid::kLethal;
          covered += 1.0;
        }
      }
    }
  }
  return grid;
}

// Rolling hills on the grid [m]: slopes up to about 30 degrees, so that some moves exceed the
// default vehicle's limits in some directions only.
std::vector<float> make_elevation(const CostGrid& grid) {
  const auto& g = grid.geometry;
  std::vector<float> z(g.cell_count());
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      z[static_cast<std::size_t>(y) * g.width + x] =
          static_cast<float>(8.0 * std::sin(x * 0.021) * std::cos(y * 0.017) + 3.0 * std::sin(x * 0.05 + y * 0.03));
    }
  }
  return z;
}

// ---- The BGL peer: the same 8-connected graph, no corner cutting, the same step costs. ----
struct EdgeWeight {
  double weight;
};
using BglGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeWeight>;
using Vertex = boost::graph_traits<BglGraph>::vertex_descriptor;

struct FoundGoal {};

class GoalVisitor : public boost::default_astar_visitor {
 public:
  explicit GoalVisitor(Vertex goal, std::size_t* examined) : goal_(goal), examined_(examined) {}
  template <class G>
  void examine_vertex(Vertex u, const G& /*g*/) {
    ++*examined_;
    if (u == goal_) {
      throw FoundGoal{};
    }
  }

 private:
  Vertex goal_;
  std::size_t* examined_;
};

class EuclideanToGoal : public boost::astar_heuristic<BglGraph, double> {
 public:
  EuclideanToGoal(int width, Index goal, double res) : width_(width), goal_(std::move(goal)), res_(res) {}
  double operator()(Vertex v) const {
    const int x = static_cast<int>(v % static_cast<Vertex>(width_));
    const int y = static_cast<int>(v / static_cast<Vertex>(width_));
    return std::hypot(static_cast<double>(x - goal_.x()), static_cast<double>(y - goal_.y())) * res_;
  }

 private:
  int width_;
  Index goal_;
  double res_;
};

BglGraph make_bgl_graph(const GridPlanner& planner) {
  const auto& model = planner.cost_model();
  const auto& geo = model.geometry();
  std::vector<std::pair<Vertex, Vertex>> edges;
  std::vector<EdgeWeight> weights;
  edges.reserve(geo.cell_count() * 7);
  weights.reserve(geo.cell_count() * 7);
  for (int y = 0; y < geo.height; ++y) {
    for (int x = 0; x < geo.width; ++x) {
      const Index c(x, y);
      if (model.blocked(c)) {
        continue;
      }
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Index n(x + dx, y + dy);
          if ((dx == 0 && dy == 0) || model.blocked(n)) {
            continue;
          }
          if (dx != 0 && dy != 0 && (model.blocked(Index(x + dx, y)) || model.blocked(Index(x, y + dy)))) {
            continue;
          }
          const double len = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * geo.resolution_m;
          edges.emplace_back(geo.linear(c), geo.linear(n));
          weights.push_back({len * 0.5 * (static_cast<double>(model.multiplier(c)) + model.multiplier(n))});
        }
      }
    }
  }
  return BglGraph(boost::edges_are_sorted, edges.begin(), edges.end(), weights.begin(), geo.cell_count());
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall and CPU seconds of the fastest of `repeat` runs of f (each is timed apart).
struct Timing {
  double wall{INFINITY};
  double cpu{INFINITY};
  Timing& operator+=(const Timing& o) {
    wall = (std::isinf(wall) ? 0.0 : wall) + o.wall;
    cpu = (std::isinf(cpu) ? 0.0 : cpu) + o.cpu;
    return *this;
  }
};

template <class F>
Timing fastest_of(int repeat, F&& f) {
  Timing best;
  for (int i = 0; i < repeat; ++i) {
    const double c0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best.wall = std::min(best.wall, seconds_since(t0));
    best.cpu = std::min(best.cpu, thread_cpu_seconds() - c0);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  std::printf("grid %dx%d, %.0f %% blocked in blobs, %s, %d queries, seed %llu\n", args.size, args.size,
              args.blocked * 100.0, args.costs ? "a smooth cost field on free cells" : "free cells cost 0",
              args.queries, static_cast<unsigned long long>(args.seed));
  const CostGrid grid = make_grid(args);

  SearchParams euclid;
  SearchParams octile;
  octile.heuristic = Heuristic::kOctile;
  GridPlanner planner(grid, euclid);
  GridPlanner planner_octile(grid, octile);

  // Queries between random free cells at least half the grid apart that are connected.
  std::vector<std::pair<Index, Index>> queries;
  Random rng(args.seed + 99);
  while (static_cast<int>(queries.size()) < args.queries) {
    const int a_second = rng.uniform_int(0, args.size - 1);  // drawn first, as gcc evaluated the arguments
    const int a_first = rng.uniform_int(0, args.size - 1);
    const Index a(a_first, a_second);
    const int b_second = rng.uniform_int(0, args.size - 1);  // drawn first, as gcc evaluated the arguments
    const int b_first = rng.uniform_int(0, args.size - 1);
    const Index b(b_first, b_second);
    if (planner.cost_model().blocked(a) || planner.cost_model().blocked(b) ||
        std::hypot(a.x() - b.x(), a.y() - b.y()) < args.size / 2.0) {
      continue;
    }
    queries.emplace_back(a, b);
  }

  auto t0 = std::chrono::steady_clock::now();
  const BglGraph g = args.bgl ? make_bgl_graph(planner) : BglGraph();
  std::printf("BGL graph: %zu vertices, %zu edges, built in %.1f s (not timed below)\n\n",
              static_cast<std::size_t>(boost::num_vertices(g)), static_cast<std::size_t>(boost::num_edges(g)),
              seconds_since(t0));
  const std::size_t n = args.bgl ? boost::num_vertices(g) : 0;
  std::vector<Vertex> pred(n);
  std::vector<double> dist(n);
  std::vector<double> rank(n);
  std::vector<boost::default_color_type> color(n);

  Timing t_ours;
  Timing t_octile;
  Timing t_bgl;
  std::size_t exp_ours = 0;
  std::size_t exp_octile = 0;
  std::size_t exp_bgl = 0;
  int mismatches = 0;
  int found = 0;
  std::printf("| query | ours (ms) | expanded | BGL astar_search (ms) | examined | cost ours | cost BGL | ratio |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const auto& [a, b] = queries[q];
    ridgeline::planning::PlanResult r;
    ridgeline::planning::PlanResult ro;
    const Timing to = fastest_of(args.repeat, [&] { r = planner.plan(a, b); });
    t_octile += fastest_of(args.repeat, [&] { ro = planner_octile.plan(a, b); });
    exp_octile += ro.stats.expanded;

    const Vertex s = grid.geometry.linear(a);
    const Vertex goal = grid.geometry.linear(b);
    std::size_t examined = 0;
    double bgl_cost = INFINITY;
    const Timing tb = fastest_of(args.bgl ? args.repeat : 1, [&] {
      examined = 0;
      try {
        if (!args.bgl) {
          throw FoundGoal{};
        }
        boost::astar_search(g, s, EuclideanToGoal(args.size, b, grid.geometry.resolution_m),
                            boost::predecessor_map(pred.data())
                                .distance_map(dist.data())
                                .rank_map(rank.data())
                                .color_map(color.data())
                                .weight_map(boost::get(&EdgeWeight::weight, g))
                                .visitor(GoalVisitor(goal, &examined)));
      } catch (const FoundGoal&) {
        bgl_cost = args.bgl ? dist[goal] : ro.stats.cost;
      }
    });
    const double cost = r.found() ? r.stats.cost : INFINITY;
    const bool same = (std::isinf(cost) && std::isinf(bgl_cost)) ||
                      (std::abs(cost - bgl_cost) <= 1e-9 * std::max(1.0, bgl_cost) &&
                       std::abs(ro.stats.cost - bgl_cost) <= 1e-9 * std::max(1.0, bgl_cost));
    mismatches += same ? 0 : 1;
    found += r.found() ? 1 : 0;
    t_ours += to;
    t_bgl += tb;
    exp_ours += r.stats.expanded;
    exp_bgl += examined;
    std::printf("| %zu | %.1f | %zu | %.1f | %zu | %.3f | %.3f | %.2fx |\n", q + 1, to.wall * 1e3, r.stats.expanded,
                tb.wall * 1e3, examined, cost, bgl_cost, tb.wall / to.wall);
  }
  std::printf(
      "\n| planner | wall (s) | CPU (s) | expansions | expansions/s wall | expansions/s CPU | vs BGL wall | vs BGL CPU "
      "|\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  auto row = [&](const char* name, const Timing& t, std::size_t expansions) {
    std::printf("| %s | %.3f | %.3f | %zu | %.3g | %.3g | %.2fx | %.2fx |\n", name, t.wall, t.cpu, expansions,
                expansions / t.wall, expansions / t.cpu, t_bgl.wall / t.wall, t_bgl.cpu / t.cpu);
  };
  row("ridgeline A* (euclidean)", t_ours, exp_ours);
  row("ridgeline A* (octile)", t_octile, exp_octile);
  row("BGL astar_search (euclidean)", t_bgl, exp_bgl);
  std::printf("\n%d of %zu queries found a path; cost mismatches against BGL: %d\n", found, queries.size(), mismatches);
  if (!args.terrain) {
    return mismatches == 0 ? 0 : 1;
  }

  // Direction-aware: the same cost grid and queries with hills under them (default vehicle limits:
  // climb and descent 25, roll 20 degrees). Built one at a time: the edge table is 8 or 16 doubles
  // a cell.
  const std::vector<float> elevation = make_elevation(grid);
  struct Variant {
    const char* name;
    ridgeline::planning::Connectivity connectivity;
    ridgeline::planning::Objective objective;
    double turn_cost_m_per_rad;
  };
  const Variant variants[] = {
      {"direction-aware A* 8 (octile, distance)", ridgeline::planning::Connectivity::kEight,
       ridgeline::planning::Objective::kDistance, 0.0},
      {"direction-aware A* 16 (octile, distance)", ridgeline::planning::Connectivity::kSixteen,
       ridgeline::planning::Objective::kDistance, 0.0},
      {"direction-aware A* 16 (octile, time)", ridgeline::planning::Connectivity::kSixteen,
       ridgeline::planning::Objective::kTime, 0.0},
      // (cell, heading) states: 8 times as many, each expansion one state.
      {"direction-aware A* 8 + turn cost 1 m/rad", ridgeline::planning::Connectivity::kEight,
       ridgeline::planning::Objective::kDistance, 1.0},
  };
  std::printf("\nDirection-aware on hills up to ~30 degrees (same grid and queries):\n\n");
  std::printf(
      "| planner | table build (s) | found | wall (s) | CPU (s) | expansions | expansions/s wall | expansions/s CPU "
      "|\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Variant& v : variants) {
    SearchParams p = octile;
    p.connectivity = v.connectivity;
    p.objective = v.objective;
    p.turn_cost_m_per_rad = v.turn_cost_m_per_rad;
    const auto t_build = std::chrono::steady_clock::now();
    GridPlanner aware(ridgeline::planning::TerrainCost(grid, elevation, ridgeline::planning::VehicleParams{}, p));
    const double build_s = seconds_since(t_build);
    Timing t;
    std::size_t expansions = 0;
    int aware_found = 0;
    for (const auto& [a, b] : queries) {
      ridgeline::planning::PlanResult r;
      t += fastest_of(args.repeat, [&] { r = aware.plan(a, b); });
      expansions += r.stats.expanded;
      aware_found += r.found() ? 1 : 0;
    }
    std::printf("| %s | %.2f | %d/%zu | %.3f | %.3f | %zu | %.3g | %.3g |\n", v.name, build_s, aware_found,
                queries.size(), t.wall, t.cpu, expansions, expansions / t.wall, expansions / t.cpu);
  }
  return mismatches == 0 ? 0 : 1;
}
