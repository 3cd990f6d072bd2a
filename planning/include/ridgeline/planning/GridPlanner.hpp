#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ridgeline/planning/CostModel.hpp"
#include "ridgeline/planning/PlanResult.hpp"
#include "ridgeline/planning/SearchParams.hpp"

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
 */
class GridPlanner {
 public:
  //! Throws std::invalid_argument for inconsistent parameters (a programming error).
  GridPlanner(const CostGrid& grid, const SearchParams& params);
  ~GridPlanner();
  GridPlanner(GridPlanner&&) noexcept;
  GridPlanner& operator=(GridPlanner&&) noexcept;

  //! Searches from cell `start` to cell `goal`. Expected failures are statuses, never exceptions.
  PlanResult plan(const Index& start, const Index& goal);
  //! Same with map-frame positions [m]; each is taken as the cell that contains it.
  PlanResult plan(const Position& start, const Position& goal);

  const CostModel& cost_model() const { return model_; }
  const SearchParams& params() const { return params_; }

 private:
  template <class Evaluation>
  void search(const Evaluation& eval, int start, int goal, PlanResult& result);
  template <class Distance>
  void dispatch_algorithm(const Index& start, const Index& goal, int ps, int pg, PlanResult& result);

  // Everything a search reads or writes for a neighbour, in one 16-byte record (a quarter of a
  // cache line).
  struct alignas(16) Cell {
    double g;             // cost from the start [m], valid when state says generated
    float multiplier;     // padded copy of the cost model; +inf = blocked (and the border)
    std::uint32_t state;  // search_id * 16 + closed * 8 + direction of the step that reached it
  };

  SearchParams params_;
  CostModel model_;
  int width_{0};   // padded width
  int height_{0};  // padded height
  std::vector<Cell> cells_;
  // Bit d set: the step in direction d from this cell is allowed (the neighbour is not blocked and,
  // without corner cutting, neither side cell of a diagonal). Fixed by the grid and the parameters.
  std::vector<std::uint8_t> moves_;
  std::unique_ptr<detail::OpenList> open_;  // see src/OpenList.hpp
  std::uint32_t search_id_{0};
};

//! One-shot convenience: builds a GridPlanner and plans once.
PlanResult plan(const CostGrid& grid, const Index& start, const Index& goal, const SearchParams& params = {});

}  // namespace ridgeline::planning
