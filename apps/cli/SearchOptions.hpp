#pragma once

#include "ridgeline/planning/SearchParams.hpp"

namespace CLI {
class App;
}

namespace ridgeline::cli {

//! Adds the global planner's options (--algorithm, --heuristic, ...) to a subcommand, writing
//! into `params`; defaults come from SearchParams.
void add_search_options(CLI::App& sub, planning::SearchParams& params);

}  // namespace ridgeline::cli
