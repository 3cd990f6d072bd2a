#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/planning/Simulation.hpp"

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

//! A local-planning experiment of the paper: its scene and the parameters it sets.
struct PaperLocalScene {
  std::string name;   //!< as data/scenes/<name>.yaml
  std::string shows;  //!< the figure and what it shows
  SimulationScene scene;
  SimulationParams params;  //!< the scene's own settings on top of `base`
};

/**
 * The paper's local-planning experiments, built in code (0.5 m cells) and equal to the shipped
 * scene files (a test compares them): fig6_fusion (Fig. 6(b): two long strip barriers),
 * fig6_secondary_planning (Fig. 6(c): a wall whose 3 m gap strong repulsion turns into a local
 * minimum), fig7_dynamic (Fig. 7: three reciprocal obstacles crossing a straight route diagonally,
 * longitudinally and laterally); and fig7_mountain: the Fig. 7 obstacles on the random
 * mountain-like 36 x 36 map of paper_mountain_map(seed) (cells of 1.5 m, so that the vehicle with
 * its margins fits its passages) from the paper's start (1, 27) to its goal (36, 21), three
 * reciprocal obstacles at 0.6-1.0 m/s crossing the route within 6 m of its inflection points, where
 * the static obstacles are near. Each scene's params are `base` with the scene's own keys.
 */
std::vector<PaperLocalScene> paper_local_scenes(const SimulationParams& base = {}, std::uint64_t seed = 7);

}  // namespace ridgeline::planning
