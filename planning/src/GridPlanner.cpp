#include "ridgeline/planning/GridPlanner.hpp"

#include "OpenList.hpp"
#include "ridgeline/grid/Deadline.hpp"
#include "ridgeline/grid/Units.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ridgeline::planning {
namespace {

constexpr double kSqrt2 = 1.4142135623730950488;
constexpr float kBlocked = std::numeric_limits<float>::infinity();

// Directions: 0 E, 1 N, 2 W, 3 S, then the diagonals 4 NE, 5 NW, 6 SW, 7 SE, then the knight
// moves counter-clockwise from east-north-east (8) to east-south-east (15).
constexpr int kDx[16] = {1, 0, -1, 0, 1, -1, -1, 1, 2, 1, -1, -2, -2, -1, 1, 2};
constexpr int kDy[16] = {0, 1, 0, -1, 1, 1, -1, -1, 1, 2, 2, 1, -1, -2, -2, -1};
// Cell state: search id above the closed bit, above the direction of the step that reached it.
constexpr std::uint32_t kDirBits = 4;
constexpr std::uint32_t kDirMask = (1U << kDirBits) - 1U;
constexpr std::uint32_t kClosedBit = 1U << kDirBits;

struct EuclideanDistance {
  static double cells(int dx, int dy) { return std::sqrt(static_cast<double>(dx) * dx + static_cast<double>(dy) * dy); }
};
struct OctileDistance {
  static double cells(int dx, int dy) {
    const int ax = std::abs(dx);
    const int ay = std::abs(dy);
    return ax > ay ? ax + (kSqrt2 - 1.0) * ay : ay + (kSqrt2 - 1.0) * ax;
  }
};
// The exact distance on an empty 16-connected grid: the target splits into the two move directions
// that bracket it, (1, 0) and (2, 1) below 26.6 degrees, (2, 1) and (1, 1) above (per octant).
struct SixteenDistance {
  static double cells(int dx, int dy) {
    constexpr double kSqrt5 = 2.2360679774997896964;
    const int ax = std::abs(dx);
    const int ay = std::abs(dy);
    const int lo = std::min(ax, ay);
    const int hi = std::max(ax, ay);
    if (2 * lo <= hi) {
      return lo * kSqrt5 + (hi - 2 * lo);
    }
    return (hi - lo) * kSqrt5 + (2 * lo - hi) * kSqrt2;
  }
};

// A heuristic in metres turned into the objective's unit: k * term plus, for energy, the recovery
// credit r m g (z_goal - z), clamped at 0 (a max of consistent bounds and 0 stays consistent).
template <class Inner>
struct ScaledEvaluation {
  Inner inner;
  double k;
  double credit;    // r m g [J/m], 0 unless the objective is energy
  const double* z;  // padded elevation, null without credit
  int width;        // padded width
  double z_goal;
  double term(int x, int y) const {
    double t = k * inner.term(x, y);
    if (credit > 0.0) {
      t += credit * (z_goal - z[y * width + x]);
    }
    return t > 0.0 ? t : 0.0;
  }
};

// Distance from a cell to the straight line through start and goal (the paper's d_l) [m].
struct LineDistance {
  double a{0.0};
  double b{0.0};
  double c{0.0};
  LineDistance(int sx, int sy, int gx, int gy, double resolution_m) {
    a = gy - sy;
    b = sx - gx;
    const double norm = std::hypot(a, b);
    if (norm > 0.0) {
      a = a / norm * resolution_m;
      b = b / norm * resolution_m;
    }
    c = -(a * sx + b * sy);
  }
  double operator()(int x, int y) const { return std::abs(a * x + b * y + c); }
};

// The evaluation policies: term(x, y) is what f adds to g, f = g + term.
template <class Distance>
struct TraditionalEvaluation {
  int gx;
  int gy;
  double resolution_m;
  double term(int x, int y) const { return Distance::cells(x - gx, y - gy) * resolution_m; }
};

template <class Distance>
struct ImprovedHeuristicEvaluation {
  int gx;
  int gy;
  double resolution_m;
  LineDistance line;
  double term(int x, int y) const { return Distance::cells(x - gx, y - gy) * resolution_m + line(x, y); }
};

// f = g + exp(h) * h, with h = d_e (kImproved false) or d_l + d_e (kImproved true).
template <class Distance, bool kImproved>
struct ExponentialEvaluation {
  int gx;
  int gy;
  double resolution_m;
  LineDistance line;
  double inv_scale;  // 1 / h_start for the normalised weight, 1 for the literal one
  double h(int x, int y) const {
    const double de = Distance::cells(x - gx, y - gy) * resolution_m;
    return kImproved ? de + line(x, y) : de;
  }
  double term(int x, int y) const {
    const double hv = h(x, y);
    return std::exp(hv * inv_scale) * hv;
  }
};

// The search budgets of SearchParams: expansions, and wall time checked every 256 expansions.
class Budget {
 public:
  explicit Budget(const SearchParams& p)
      : max_expansions_(p.max_expansions),
        timed_(p.max_time_s > 0.0),
        deadline_(deadline_after(std::chrono::steady_clock::now(), p.max_time_s)) {}
  bool spent(std::size_t expanded) const {
    return __builtin_expect((max_expansions_ != 0 && expanded >= max_expansions_) ||
                                (timed_ && (expanded & 255U) == 0 && std::chrono::steady_clock::now() >= deadline_),
                            0);
  }

 private:
  std::size_t max_expansions_;
  bool timed_;
  std::chrono::steady_clock::time_point deadline_;
};

// The goal test: the goal cell, or any cell whose centre lies within SearchParams::goal_tolerance_m
// of the goal's (padded cell indices).
class GoalTest {
 public:
  GoalTest(int goal, int w, double tolerance_m, double resolution_m)
      : goal_(goal),
        gx_(goal % w),
        gy_(goal / w),
        tol_sq_((tolerance_m / resolution_m) * (tolerance_m / resolution_m)) {}
  bool operator()(int p, int px, int py) const {
    if (p == goal_) {
      return true;
    }
    if (__builtin_expect(tol_sq_ > 0.0, 0)) {
      const double ex = px - gx_;
      const double ey = py - gy_;
      return ex * ex + ey * ey <= tol_sq_;
    }
    return false;
  }

 private:
  int goal_;
  int gx_;
  int gy_;
  double tol_sq_;
};

// Ends a search that found nothing: the budget ran out (`budget`) or the open list did. `unit`
// names what was expanded: cells, or (cell, heading) states.
void finish_without_path(PlanResult& result, bool budget, std::size_t expanded, std::size_t generated,
                         const char* unit) {
  result.stats.expanded = expanded;
  result.stats.generated = generated;
  if (budget) {
    result.status = PlanStatus::kBudgetExhausted;
    result.message = "search budget spent after " + std::to_string(expanded) + " expansions";
  } else {
    result.status = PlanStatus::kNoPath;
    result.message =
        "no path: the goal is not reachable from the start (" + std::to_string(expanded) + " " + unit + " searched)";
  }
}

// Index offsets of the 16 moves on a padded grid of width w.
void move_offsets(int w, int (&offset)[16]) {
  for (int d = 0; d < 16; ++d) {
    offset[d] = kDy[d] * w + kDx[d];
  }
}

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound:
      return "found";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalBlocked:
      return "goal_blocked";
    case PlanStatus::kOutOfBounds:
      return "out_of_bounds";
    case PlanStatus::kBudgetExhausted:
      return "budget_exhausted";
  }
  return "unknown";
}

std::vector<std::size_t> inflection_indices(const std::vector<Index>& path) {
  std::vector<std::size_t> out;
  if (path.empty()) {
    return out;
  }
  out.push_back(0);
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Index d0 = path[i] - path[i - 1];
    const Index d1 = path[i + 1] - path[i];
    if ((d0 != d1).any()) {
      out.push_back(i);
    }
  }
  if (path.size() > 1) {
    out.push_back(path.size() - 1);
  }
  return out;
}

double polyline_length(const std::vector<Index>& cells, double resolution_m) {
  double length = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const Index d = cells[i] - cells[i - 1];
    length += std::hypot(static_cast<double>(d.x()), static_cast<double>(d.y()));
  }
  return length * resolution_m;
}

GridPlanner::~GridPlanner() = default;
GridPlanner::GridPlanner(GridPlanner&&) noexcept = default;
GridPlanner& GridPlanner::operator=(GridPlanner&&) noexcept = default;

GridPlanner::GridPlanner(const CostGrid& grid, const SearchParams& params)
    : params_(params), model_(grid, params), open_(std::make_unique<detail::OpenList>()) {
  if (params.connectivity == Connectivity::kSixteen || params.objective != Objective::kDistance ||
      params.turn_cost_m_per_rad > 0.0) {
    terrain_ = std::make_unique<TerrainCost>(grid, params);
  }
  build_isotropic(grid);
  if (terrain_) {
    build_table();
  }
}

GridPlanner::GridPlanner(const TerrainCost& terrain)
    : params_(terrain.params()),
      model_(terrain.cell_model()),
      terrain_(std::make_unique<TerrainCost>(terrain)),
      open_(std::make_unique<detail::OpenList>()) {
  CostGrid shape;
  shape.geometry = terrain.geometry();
  build_isotropic(shape);
  build_table();
}

void GridPlanner::build_isotropic(const CostGrid& grid) {
  if (grid.geometry.empty()) {
    throw std::invalid_argument("GridPlanner: empty grid");
  }
  if (!(grid.geometry.resolution_m > 0.0) || !std::isfinite(grid.geometry.resolution_m)) {
    throw std::invalid_argument("GridPlanner: resolution must be positive");
  }
  const SearchParams& params = params_;
  width_ = grid.geometry.width + 2;
  height_ = grid.geometry.height + 2;
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (n >= (std::size_t{1} << 31)) {
    throw std::invalid_argument("GridPlanner: grid too large for 32-bit node indices");
  }
  cells_.assign(n, Cell{0.0, kBlocked, 0});
  open_->reserve_nodes(n);
  const auto& m = model_.multipliers();
  for (int y = 0; y < grid.geometry.height; ++y) {
    for (int x = 0; x < grid.geometry.width; ++x) {
      cells_[static_cast<std::size_t>(y + 1) * width_ + (x + 1)].multiplier =
          m[static_cast<std::size_t>(y) * grid.geometry.width + x];
    }
  }
  if (terrain_) {
    return;  // the moves come from the edge table
  }
  const int dirs = params.connectivity == Connectivity::kFour ? 4 : 8;
  const bool check_sides = !params.allow_corner_cutting;
  auto free = [&](int p) { return cells_[static_cast<std::size_t>(p)].multiplier != kBlocked; };
  moves_.assign(n, 0);
  for (int y = 1; y + 1 < height_; ++y) {
    for (int x = 1; x + 1 < width_; ++x) {
      const int p = y * width_ + x;
      unsigned bits = 0;
      for (int d = 0; d < dirs; ++d) {
        const bool side_ok = d < 4 || !check_sides || (free(p + kDx[d]) && free(p + kDy[d] * width_));
        if (free(p + kDy[d] * width_ + kDx[d]) && side_ok) {
          bits |= 1U << d;
        }
      }
      moves_[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(bits);
    }
  }
}

void GridPlanner::build_table() {
  const TerrainCost& terrain = *terrain_;
  const int used = neighbour_count(params_.connectivity);
  dirs_ = used == 16 ? 16 : 8;
  const std::size_t n = cells_.size();
  edges_.assign(n * static_cast<std::size_t>(dirs_), std::numeric_limits<double>::infinity());
  if (dirs_ == 16) {
    moves16_.assign(n, 0);
  } else {
    moves_.assign(n, 0);
  }
  elevation_.assign(n, 0.0);
  for (int y = 1; y + 1 < height_; ++y) {
    for (int x = 1; x + 1 < width_; ++x) {
      const int p = y * width_ + x;
      const Index a(x - 1, y - 1);
      elevation_[static_cast<std::size_t>(p)] = terrain.has_elevation() ? terrain.elevation_m(a) : 0.0;
      if (model_.blocked(a)) {
        continue;
      }
      unsigned bits = 0;
      for (int d = 0; d < used; ++d) {
        const double cost = terrain.segment_cost(a, Index(a.x() + kDx[d], a.y() + kDy[d]));
        if (cost < std::numeric_limits<double>::infinity()) {
          edges_[static_cast<std::size_t>(p) * dirs_ + d] = cost;
          bits |= 1U << d;
        }
      }
      if (dirs_ == 16) {
        moves16_[static_cast<std::size_t>(p)] = static_cast<std::uint16_t>(bits);
      } else {
        moves_[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(bits);
      }
    }
  }
  if (params_.turn_cost_m_per_rad > 0.0) {
    const std::size_t states = n * static_cast<std::size_t>(dirs_);
    if (states >= (std::size_t{1} << 32)) {
      throw std::invalid_argument("GridPlanner: " + std::to_string(n) + " cells x " + std::to_string(dirs_) +
                                  " headings are too many search states for a turning cost (limit 2^32)");
    }
    turn_g_.assign(states, 0.0);
    turn_state_.assign(states, 0);
    open_->reserve_nodes(states);
    // The heading change between two moves is the angle between their directions, in [0, pi].
    const double per_rad = params_.turn_cost_m_per_rad * terrain.least_cost_per_m();
    turn_.assign(16 * 16, 0.0);
    for (int a = 0; a < 16; ++a) {
      for (int b = 0; b < 16; ++b) {
        const double change =
            std::abs(std::remainder(std::atan2(kDy[b], kDx[b]) - std::atan2(kDy[a], kDx[a]), 2.0 * kPi));
        turn_[static_cast<std::size_t>(a) * 16 + b] = per_rad * change;
      }
    }
  }
}

PlanResult GridPlanner::plan(const Position& start, const Position& goal) {
  return plan(model_.geometry().cell_at(start), model_.geometry().cell_at(goal));
}

PlanResult GridPlanner::plan(const Index& start, const Index& goal) {
  PlanResult result;
  const GridGeometry& geo = model_.geometry();
  auto describe = [](const Index& c) { return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ")"; };
  if (!geo.contains(start) || !geo.contains(goal)) {
    result.status = PlanStatus::kOutOfBounds;
    result.message = std::string(geo.contains(start) ? "goal " + describe(goal) : "start " + describe(start)) +
                     " lies outside the " + std::to_string(geo.width) + "x" + std::to_string(geo.height) + " grid";
    return result;
  }
  if (model_.blocked(start)) {
    result.status = PlanStatus::kStartBlocked;
    result.message = "start " + describe(start) + " is in a blocked cell";
    return result;
  }
  if (model_.blocked(goal) && params_.goal_tolerance_m <= 0.0) {
    result.status = PlanStatus::kGoalBlocked;
    result.message = "goal " + describe(goal) + " is in a blocked cell";
    return result;
  }
  // A new search id invalidates every node of earlier searches; on wrap-around, reset for real.
  // (The turning search keeps one more bit per state word, so the ids wrap at 2^26.)
  if (search_id_ >= (std::numeric_limits<std::uint32_t>::max() >> (kDirBits + 2)) - 1) {
    for (Cell& cell : cells_) {
      cell.state = 0;
    }
    std::fill(turn_state_.begin(), turn_state_.end(), 0U);
    search_id_ = 0;
  }
  ++search_id_;
  const int ps = (start.y() + 1) * width_ + (start.x() + 1);
  const int pg = (goal.y() + 1) * width_ + (goal.x() + 1);
  const auto t0 = std::chrono::steady_clock::now();
  if (params_.heuristic == Heuristic::kOctile && params_.connectivity == Connectivity::kSixteen) {
    dispatch_algorithm<SixteenDistance>(start, goal, ps, pg, result);
  } else if (params_.heuristic == Heuristic::kOctile) {
    dispatch_algorithm<OctileDistance>(start, goal, ps, pg, result);
  } else {
    dispatch_algorithm<EuclideanDistance>(start, goal, ps, pg, result);
  }
  result.stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (result.found()) {
    result.stats.length_m = polyline_length(result.cells, geo.resolution_m);
    if (terrain_) {
      const SegmentTerms t = measure_path(*terrain_, result.cells);
      result.stats.max_pitch_deg = t.max_pitch_deg();
      result.stats.max_roll_deg = t.max_roll_deg;
      result.stats.travel_time_s = t.time_s;
      result.stats.energy_j = t.energy_j;
    }
    const auto inflections = inflection_indices(result.cells);
    result.stats.inflection_points = inflections.size() >= 2 ? inflections.size() - 2 : 0;
  }
  return result;
}

template <class Distance>
void GridPlanner::dispatch_algorithm(const Index& start, const Index& goal, int ps, int pg, PlanResult& result) {
  const double res = model_.geometry().resolution_m;
  const int sx = start.x() + 1;
  const int sy = start.y() + 1;
  const int gx = goal.x() + 1;
  const int gy = goal.y() + 1;
  const LineDistance line(sx, sy, gx, gy, res);
  switch (params_.algorithm) {
    case Algorithm::kAStar:
      run(TraditionalEvaluation<Distance>{gx, gy, res}, ps, pg, result);
      return;
    case Algorithm::kImprovedHeuristic:
      run(ImprovedHeuristicEvaluation<Distance>{gx, gy, res, line}, ps, pg, result);
      return;
    case Algorithm::kExpWeighted:
    case Algorithm::kImprovedExpWeighted: {
      const bool improved = params_.algorithm == Algorithm::kImprovedExpWeighted;
      // h_start = d_e(start) (d_l is 0 on the line's own end point).
      const double h_start = Distance::cells(sx - gx, sy - gy) * res;
      const double inv_scale = params_.exp_weight == ExpWeight::kLiteral ? 1.0 : (h_start > 0.0 ? 1.0 / h_start : 1.0);
      if (improved) {
        run(ExponentialEvaluation<Distance, true>{gx, gy, res, line, inv_scale}, ps, pg, result);
      } else {
        run(ExponentialEvaluation<Distance, false>{gx, gy, res, line, inv_scale}, ps, pg, result);
      }
      return;
    }
  }
}

template <class Evaluation>
void GridPlanner::run(const Evaluation& eval, int start, int goal, PlanResult& result) {
  if (!terrain_) {
    search<Mode::kIsotropic>(eval, start, goal, result);
    return;
  }
  const double credit = terrain_->climb_credit_per_m();
  const ScaledEvaluation<Evaluation> scaled{eval,   terrain_->least_cost_per_m(),
                                            credit, elevation_.data(),
                                            width_, elevation_[static_cast<std::size_t>(goal)]};
  if (!turn_.empty()) {
    if (dirs_ == 16) {
      search_turning<16>(scaled, start, goal, result);
    } else {
      search_turning<8>(scaled, start, goal, result);
    }
  } else if (dirs_ == 16) {
    search<Mode::kTable16>(scaled, start, goal, result);
  } else {
    search<Mode::kTable8>(scaled, start, goal, result);
  }
}

// The search over (cell, heading) states: state p * kDirs + d is cell p entered by move d. Its word
// holds the search id, the closed bit and the heading of the state it was reached from (kFromStart
// for the moves out of the start, whose heading is free).
template <int kDirs, class Evaluation>
void GridPlanner::search_turning(const Evaluation& eval, int start, int goal, PlanResult& result) {
  constexpr std::uint32_t kParentBits = 5;
  constexpr std::uint32_t kParentMask = (1U << kParentBits) - 1U;
  constexpr std::uint32_t kFromStart = 16;
  constexpr std::uint32_t kClosed = 1U << kParentBits;
  const double res = model_.geometry().resolution_m;
  const int w = width_;
  int offset[16];
  move_offsets(w, offset);
  const double* const edges = edges_.data();
  const double* const turn = turn_.data();
  static constexpr double kNoTurn[16] = {};
  double* const g = turn_g_.data();
  std::uint32_t* const word = turn_state_.data();
  const std::uint8_t* const moves = moves_.data();
  const std::uint16_t* const moves16 = moves16_.data();
  const std::uint32_t id = search_id_;
  const std::uint32_t open_base = id << (kParentBits + 1);
  const std::uint32_t closed_key = (id << 1) | 1U;
  const GoalTest goal_test(goal, w, params_.goal_tolerance_m, res);
  auto at_goal = [&](int p) { return goal_test(p, p % w, p / w); };
  const Budget budget(params_);
  const bool record = params_.record_expanded;
  detail::OpenList& heap = *open_;
  heap.clear();
  std::size_t expanded = 1;
  std::size_t generated = 1;
  if (record) {
    result.expanded.push_back(static_cast<std::uint32_t>((start / w - 1) * (w - 2) + (start % w - 1)));
  }
  if (at_goal(start)) {
    result.status = PlanStatus::kFound;
    result.stats.cost = 0.0;
    result.stats.expanded = expanded;
    result.stats.generated = generated;
    result.cells.emplace_back(start % w - 1, start / w - 1);
    return;
  }
  // Generates the moves out of cell p, entered by heading `from` (kFromStart: no turning cost).
  auto relax = [&](int p, std::uint32_t from, double gp) {
    const double* const step_cost = edges + static_cast<std::size_t>(p) * kDirs;
    const double* const turn_cost = from == kFromStart ? kNoTurn : turn + static_cast<std::size_t>(from) * 16;
    const unsigned all_bits = kDirs == 16 ? moves16[p] : moves[p];
    const int px = p % w;
    const int py = p / w;
    for (unsigned bits = all_bits; bits != 0; bits &= bits - 1) {
      const int d = __builtin_ctz(bits);
      const std::size_t sq = static_cast<std::size_t>(p + offset[d]) * kDirs + static_cast<std::size_t>(d);
      const std::uint32_t state = word[sq];
      if ((state >> kParentBits) == closed_key) {
        continue;
      }
      const double ng = gp + step_cost[d] + turn_cost[d];
      const bool seen = (state >> (kParentBits + 1)) == id;
      if (seen && ng >= g[sq]) {
        continue;
      }
      g[sq] = ng;
      word[sq] = open_base | from;
      const double t = eval.term(px + kDx[d], py + kDy[d]);
      const detail::OpenEntry entry =
          detail::OpenEntry::make(ng + t, static_cast<float>(t), static_cast<std::uint32_t>(sq));
      if (seen) {
        heap.decrease(entry);
      } else {
        heap.push(entry);
      }
      ++generated;
    }
  };
  relax(start, kFromStart, 0.0);
  std::int64_t reached = -1;
  while (!heap.empty()) {
    const std::uint32_t s = heap.pop().node();
    word[s] |= kClosed;
    ++expanded;
    const int p = static_cast<int>(s / kDirs);
    if (__builtin_expect(record, 0)) {
      result.expanded.push_back(static_cast<std::uint32_t>((p / w - 1) * (w - 2) + (p % w - 1)));
    }
    if (at_goal(p)) {
      reached = s;
      break;
    }
    if (budget.spent(expanded)) {
      finish_without_path(result, true, expanded, generated, "");
      return;
    }
    relax(p, s % kDirs, g[s]);
  }
  if (reached < 0) {
    finish_without_path(result, false, expanded, generated, "states");
    return;
  }
  result.stats.expanded = expanded;
  result.stats.generated = generated;
  result.status = PlanStatus::kFound;
  result.stats.cost = g[reached];
  std::size_t s = static_cast<std::size_t>(reached);
  for (;;) {
    const int p = static_cast<int>(s / kDirs);
    const int d = static_cast<int>(s % kDirs);
    result.cells.emplace_back(p % w - 1, p / w - 1);
    const std::uint32_t from = word[s] & kParentMask;
    const int before = p - offset[d];
    if (from == kFromStart) {
      result.cells.emplace_back(before % w - 1, before / w - 1);
      break;
    }
    s = static_cast<std::size_t>(before) * kDirs + from;
  }
  std::reverse(result.cells.begin(), result.cells.end());
}

template <GridPlanner::Mode kMode, class Evaluation>
void GridPlanner::search(const Evaluation& eval, int start, int goal, PlanResult& result) {
  constexpr bool kTable = kMode != Mode::kIsotropic;
  constexpr int kDirs = kMode == Mode::kTable16 ? 16 : 8;
  const double res = model_.geometry().resolution_m;
  const int w = width_;
  int offset[16];
  move_offsets(w, offset);
  const double* const edges = edges_.data();
  // Half the step length, so that a step costs half_len * (m_a + m_b).
  [[maybe_unused]] const double half_len[8] = {0.5 * res,          0.5 * res,          0.5 * res,
                                               0.5 * res,          0.5 * res * kSqrt2, 0.5 * res * kSqrt2,
                                               0.5 * res * kSqrt2, 0.5 * res * kSqrt2};
  // state >> 5 == search_id_: generated in this search; state >> 4 == 2 * search_id_ + 1: closed.
  const std::uint32_t id = search_id_;
  const std::uint32_t open_base = id << (kDirBits + 1);
  const std::uint32_t closed_key = (id << 1) | 1U;
  const GoalTest at_goal(goal, w, params_.goal_tolerance_m, res);
  const Budget budget(params_);
  const bool record = params_.record_expanded;

  Cell* const cells = cells_.data();
  const std::uint8_t* const moves = moves_.data();
  const std::uint16_t* const moves16 = moves16_.data();
  detail::OpenList& heap = *open_;
  heap.clear();

  std::size_t expanded = 0;
  std::size_t generated = 1;
  cells[start].g = 0.0;
  cells[start].state = open_base;
  {
    const double t = eval.term(start % w, start / w);
    heap.push(detail::OpenEntry::make(t, static_cast<float>(t), static_cast<std::uint32_t>(start)));
  }
  int reached = -1;
  while (!heap.empty()) {
    const int p = static_cast<int>(heap.pop().node());
    Cell& cp = cells[p];
    cp.state |= kClosedBit;  // closed; with decrease-key a node is in the open list once, so never popped twice
    ++expanded;
    std::uint32_t next = 0;
    if (heap.peek(next)) {
      // The next node's neighbourhood is probably not in cache: ask for it while this one is expanded.
      __builtin_prefetch(&cells[next - w - 1]);
      __builtin_prefetch(&cells[next - w + 1]);
      __builtin_prefetch(&cells[next - 1]);
      __builtin_prefetch(&cells[next + 1]);
      __builtin_prefetch(&cells[next + w - 1]);
      __builtin_prefetch(&cells[next + w + 1]);
      if constexpr (kTable) {
        __builtin_prefetch(&edges[static_cast<std::size_t>(next) * kDirs]);
      } else {
        __builtin_prefetch(&moves[next]);
      }
    }
    const int px = p % w;
    const int py = p / w;
    if (__builtin_expect(record, 0)) {
      result.expanded.push_back(static_cast<std::uint32_t>((py - 1) * (w - 2) + (px - 1)));
    }
    if (at_goal(p, px, py)) {
      reached = p;
      break;
    }
    if (budget.spent(expanded)) {
      finish_without_path(result, true, expanded, generated, "");
      return;
    }
    const double gp = cp.g;
    [[maybe_unused]] const double mp = cp.multiplier;
    [[maybe_unused]] const double* const step_cost = kTable ? edges + static_cast<std::size_t>(p) * kDirs : nullptr;
    const unsigned all_bits = kMode == Mode::kTable16 ? moves16[p] : moves[p];
    for (unsigned bits = all_bits; bits != 0; bits &= bits - 1) {
      const int d = __builtin_ctz(bits);
      const int q = p + offset[d];
      Cell& cq = cells[q];
      const std::uint32_t state = cq.state;
      if ((state >> kDirBits) == closed_key) {
        continue;
      }
      double ng = 0.0;
      if constexpr (kTable) {
        ng = gp + step_cost[d];
      } else {
        ng = gp + half_len[d] * (mp + static_cast<double>(cq.multiplier));
      }
      const bool seen = (state >> (kDirBits + 1)) == id;
      if (seen && ng >= cq.g) {
        continue;
      }
      cq.g = ng;
      cq.state = open_base | static_cast<std::uint32_t>(d);
      const double t = eval.term(px + kDx[d], py + kDy[d]);
      const detail::OpenEntry entry =
          detail::OpenEntry::make(ng + t, static_cast<float>(t), static_cast<std::uint32_t>(q));
      if (seen) {
        heap.decrease(entry);  // still open: closed nodes were skipped above
      } else {
        heap.push(entry);
      }
      ++generated;
    }
  }
  if (reached < 0) {
    finish_without_path(result, false, expanded, generated, "cells");
    return;
  }
  result.stats.expanded = expanded;
  result.stats.generated = generated;
  result.status = PlanStatus::kFound;
  result.stats.cost = cells[reached].g;
  for (int p = reached;; p -= offset[cells[p].state & kDirMask]) {
    result.cells.emplace_back(p % w - 1, p / w - 1);
    if (p == start) {
      break;
    }
  }
  std::reverse(result.cells.begin(), result.cells.end());
}

PlanResult plan(const CostGrid& grid, const Index& start, const Index& goal, const SearchParams& params) {
  GridPlanner planner(grid, params);
  return planner.plan(start, goal);
}

}  // namespace ridgeline::planning
