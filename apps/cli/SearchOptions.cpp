#include "cli/SearchOptions.hpp"
#include "cli/Checks.hpp"

#include <CLI/CLI.hpp>

namespace ridgeline::cli {

void add_search_options(CLI::App& sub, planning::SearchParams& p) {
  word_choice(sub.add_option("--algorithm", p.algorithm,
                             "Evaluation function: astar (traditional, optimal), improved-heuristic, exp-weighted, "
                             "improved-exp-weighted (Chen et al. 2025)"),
              planning::algorithm_names(), "astar");
  word_choice(sub.add_option("--heuristic", p.heuristic, "Distance-to-goal term: euclidean (as the paper) or octile"),
              planning::heuristic_names(), "euclidean");
  word_choice(sub.add_option("--exp-weight", p.exp_weight,
                             "Weight of the exponential variants: normalized exp(h/h_start) or literal exp(h)"),
              planning::exp_weight_names(), "normalized");
  sub.add_option_function<int>(
         "--connectivity", [&p](int n) { p.connectivity = *planning::connectivity_from_count(n); },
         "Neighbours per cell: 4, 8 or 16 (16 adds knight moves (2, 1): switchbacks and contours without staircases)")
      ->check(CLI::IsMember({4, 8, 16}))
      ->default_str("8");
  sub.add_flag("--corner-cutting", p.allow_corner_cutting, "Allow diagonal steps past a blocked side cell");
  sub.add_option("--turn-cost", p.turn_cost_m_per_rad,
                 "Cost of a change of heading, in metres of straight driving per radian (0: none; > 0 prefers "
                 "long legs to zigzags, e.g. switchbacks up a slope too steep to climb head-on)")
      ->check(finite_number(NumberRange::kNonNegative))
      ->capture_default_str();
  sub.add_option("--cost-weight", p.cost_weight, "Weight w of the cell cost: a step costs length * (1 + w * cost)")
      ->check(finite_number(NumberRange::kNonNegative))
      ->capture_default_str();
  word_choice(
      sub.add_option("--unknown", p.unknown_policy, "Unknown cells are: lethal, free or cost (see --unknown-cost)"),
      planning::unknown_policy_names(), "lethal");
  sub.add_option("--unknown-cost", p.unknown_cost, "Cost of unknown cells with --unknown cost")
      ->check(finite_number(NumberRange::kNonNegative))
      ->capture_default_str();
  sub.add_option("--max-expansions", p.max_expansions, "Stop after this many expansions (0: no limit)")
      ->capture_default_str();
  sub.add_option("--max-time", p.max_time_s, "Stop after this many seconds (0: no limit)")
      ->check(finite_number(NumberRange::kNonNegative))
      ->capture_default_str();
  sub.add_option("--goal-tolerance", p.goal_tolerance_m, "Accept cells this close to the goal [m]")
      ->check(finite_number(NumberRange::kNonNegative))
      ->capture_default_str();
}

}  // namespace ridgeline::cli
