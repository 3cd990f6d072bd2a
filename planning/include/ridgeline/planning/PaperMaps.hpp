#pragma once

#include <cstdint>

#include "ridgeline/grid/CostGrid.hpp"

namespace ridgeline::planning {

//! A map with its start and goal cells, for the experiments of Chen et al. (Vehicles 2025).
struct PaperMap {
  grid::CostGrid grid;
  grid::Index start;
  grid::Index goal;
};

/**
 * The 36x36 map with an L-shaped obstacle of the paper's Figure 2 and Table 1 (1 m cells). The
 * paper gives no coordinates; here the L lies across the diagonal from start (4, 2) to goal
 * (31, 32) (0-based cells) with its pocket opening towards the start, so that a greedy search walks
 * into the pocket and must go round, as the paper describes for its exponential variant.
 */
PaperMap paper_l_shape_map();

/**
 * A 36x36 map of random "mountain-like" obstacles (irregular clustered blobs, 1 m cells) with the
 * paper's start (1, 27) and goal (36, 21) in its 1-based cells, i.e. (0, 26) and (35, 20) here. The
 * generator is deterministic for a seed; seeds whose map has no path are skipped to the next one.
 */
PaperMap paper_mountain_map(std::uint64_t seed = 7);

}  // namespace ridgeline::planning
