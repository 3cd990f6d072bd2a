#pragma once

#include <map>
#include <string>

#include "ridgeline/planning/SearchParams.hpp"

namespace CLI {
class App;
}

namespace ridgeline::cli {

//! Adds the global planner's options (--algorithm, --heuristic, ...) to a subcommand, writing
//! into `params`; defaults come from SearchParams.
void add_search_options(CLI::App& sub, planning::SearchParams& params);

//! Names used on the command line and in JSON.
const std::map<std::string, planning::Algorithm>& algorithm_names();
std::string algorithm_name(planning::Algorithm a);
std::string heuristic_name(planning::Heuristic h);

}  // namespace ridgeline::cli
