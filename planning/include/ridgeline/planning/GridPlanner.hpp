#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ridgeline/planning/CostModel.hpp"
#include "ridgeline/planning/PlanResult.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/planning/TerrainCost.hpp"

namespace ridgeline::planning {

namespace detail {
class OpenList;
}

/**
 * The improved A* family of Chen et al. (Vehicles 2025, Sec. 3.1) on a cost grid: one search
 * engine whose evaluation function f is a compile-time policy chosen by SearchParams::algorithm.
 *
 * Built once per grid and parameters, then reused for any number of queries: its arrays are flat,
 * indexed by cell, padded with a blocked border (no bounds checks in the inner loop), and reset
 * lazily by a search counter, so a query allocates nothing per node. Not thread-safe: use one
 * planner per thread.
 *
 * With Algorithm::kAStar the result is optimal for the step costs of SearchParams (both heuristics
 * are admissible and consistent); the other three variants are inadmissible by design and trade
 * path cost for fewer expansions.
 *
 * Direction-aware planning (built from a TerrainCost, or with Connectivity::kSixteen or an objective
 * other than kDistance): every allowed move's cost is computed once at construction
 * (TerrainCost::measure, 8 or 16 doubles per cell) and the search reads it from that table. The
 * heuristics are then the distance terms times TerrainCost::least_cost_per_m() (plus the energy's
 * climb credit, clamped at 0), so kAStar stays optimal for every objective; with kSixteen the
 * octile heuristic becomes the exact 16-neighbour distance on an empty grid. The isotropic 4/8
 * connected search keeps its own loop without the table.
 *
 * With SearchParams::turn_cost_m_per_rad > 0 the search states are (cell, heading of the move that
 * entered it), and a move costs its table entry plus the turning cost of its change of heading; the
 * heuristics are unchanged (turning costs are >= 0), so kAStar stays optimal over those states.
 */
class GridPlanner {
 public:
  //! Throws std::invalid_argument for inconsistent parameters (a programming error).
  GridPlanner(const CostGrid& grid, const SearchParams& params);
  //! Direction-aware: plans with terrain's edge costs and terrain.params().
  explicit GridPlanner(const TerrainCost& terrain);
  ~GridPlanner();
  GridPlanner(GridPlanner&&) noexcept;
  GridPlanner& operator=(GridPlanner&&) noexcept;

  //! Searches from cell `start` to cell `goal`. Expected failures are statuses, never exceptions.
  PlanResult plan(const Index& start, const Index& goal);
  //! Same with map-frame positions [m]; each is taken as the cell that contains it.
  PlanResult plan(const Position& start, const Position& goal);

  const CostModel& cost_model() const { return model_; }
  //! The direction-aware edge costs; null for the isotropic 4/8-connected search.
  const TerrainCost* terrain_cost() const { return terrain_.get(); }
  const SearchParams& params() const { return params_; }

 private:
  enum class Mode { kIsotropic, kTable8, kTable16 };
  template <Mode kMode, class Evaluation>
  void search(const Evaluation& eval, int start, int goal, PlanResult& result);
  template <class Evaluation>
  void run(const Evaluation& eval, int start, int goal, PlanResult& result);
  void build_isotropic(const CostGrid& grid);
  void build_table();
  template <int kDirs, class Evaluation>
  void search_turning(const Evaluation& eval, int start, int goal, PlanResult& result);
  template <class Distance>
  void dispatch_algorithm(const Index& start, const Index& goal, int ps, int pg, PlanResult& result);

  // Everything a search reads or writes for a neighbour, in one 16-byte record (a quarter of a
  // cache line).
  struct alignas(16) Cell {
    double g;             // cost from the start [m], valid when state says generated
    float multiplier;     // padded copy of the cost model; +inf = blocked (and the border)
    std::uint32_t state;  // search_id * 32 + closed * 16 + direction of the step that reached it
  };

  SearchParams params_;
  CostModel model_;
  int width_{0};   // padded width
  int height_{0};  // padded height
  std::vector<Cell> cells_;
  // Bit d set: the step in direction d from this cell is allowed (the neighbour is not blocked and,
  // without corner cutting, neither side cell of a diagonal). Fixed by the grid and the parameters.
  std::vector<std::uint8_t> moves_;
  // Direction-aware search: the terrain costs, the cost of the step in direction d from padded cell
  // p at edges_[p * dirs_ + d] (+inf when forbidden), the 16-connected move bits and the padded
  // elevation (energy heuristic).
  std::unique_ptr<TerrainCost> terrain_;
  int dirs_{8};
  std::vector<double> edges_;
  std::vector<std::uint16_t> moves16_;
  std::vector<double> elevation_;
  // Turning search (turn_cost_m_per_rad > 0): per state p * dirs_ + d, its g and its state word
  // (search id, closed bit, heading of the predecessor state or the start mark); turn_[a * 16 + b]
  // is the cost of the heading change from move a to move b in the objective's unit.
  std::vector<double> turn_g_;
  std::vector<std::uint32_t> turn_state_;
  std::vector<double> turn_;
  std::unique_ptr<detail::OpenList> open_;  // see src/OpenList.hpp
  std::uint32_t search_id_{0};
};

//! One-shot convenience: builds a GridPlanner and plans once.
PlanResult plan(const CostGrid& grid, const Index& start, const Index& goal, const SearchParams& params = {});

}  // namespace ridgeline::planning
