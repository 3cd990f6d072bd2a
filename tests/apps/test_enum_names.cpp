// Every enumeration a user spells in a scene, run.json or on the command line: one table each,
// beside its enum (EnumNames.hpp). The words are part of the file formats: a change here breaks
// users' scenes, so the expected words are written out.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ridgeline/planning/MovingObstacle.hpp"
#include "ridgeline/planning/PotentialField.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/planning/Simulation.hpp"
#include "ridgeline/render/Camera.hpp"
#include "ridgeline/render/ColorMap.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"
#include "ridgeline/terrain/Traversability.hpp"

namespace {

namespace rp = ridgeline::planning;
namespace rr = ridgeline::render;
namespace rt = ridgeline::terrain;

// The table has exactly `words` (alphabetical), each value's to_string is its word, and parsing
// every word gives its value back; a wrong word is an error that lists the choices.
template <class E, class Parse>
void expect_table(const ridgeline::EnumNames<E>& table, const std::vector<std::string>& words, Parse parse,
                  const std::string& what) {
  std::vector<std::string> got;
  for (const auto& [word, value] : table) {
    got.push_back(word);
    EXPECT_EQ(to_string(value), word);
    const auto parsed = parse(word);
    ASSERT_TRUE(parsed) << word;
    EXPECT_EQ(*parsed, value) << word;
  }
  EXPECT_EQ(got, words);
  const auto wrong = parse("no-such-word");
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().message, what + " must be " + ridgeline::enum_choices(table) + ", got 'no-such-word'");
}

TEST(EnumNames, PlanningWords) {
  expect_table(rp::algorithm_names(), {"astar", "exp-weighted", "improved-exp-weighted", "improved-heuristic"},
               rp::algorithm_from_string, "algorithm");
  expect_table(rp::heuristic_names(), {"euclidean", "octile"}, rp::heuristic_from_string, "heuristic");
  expect_table(rp::exp_weight_names(), {"literal", "normalized"}, rp::exp_weight_from_string, "exp_weight");
  expect_table(rp::unknown_policy_names(), {"cost", "free", "lethal"}, rp::unknown_policy_from_string, "unknown");
  expect_table(rp::objective_names(), {"distance", "energy", "time"}, rp::objective_from_string, "objective");
  expect_table(rp::local_mode_names(), {"apf", "dwa", "fusion"}, rp::local_mode_from_string, "mode");
  expect_table(rp::apf_variant_names(), {"improved", "traditional"}, rp::apf_variant_from_string, "variant");
  expect_table(rp::apf_profile_names(), {"default", "paper"}, rp::apf_profile_from_string, "profile");
  expect_table(rp::motion_model_names(), {"constant_velocity", "reciprocal", "sinusoidal"},
               rp::motion_model_from_string, "model");
}

TEST(EnumNames, TerrainAndRenderWords) {
  expect_table(rt::unknown_policy_names(), {"cost", "lethal", "unknown"}, rt::unknown_policy_from_string, "unknown");
  expect_table(rr::camera_mode_names(), {"chase", "fixed", "orbit", "top"}, rr::camera_mode_from_string, "camera");
  expect_table(rr::color_layer_names(), {"class", "cost", "elevation", "slope"}, rr::color_layer_from_string, "layer");
  expect_table(rr::color_map_names(), {"cividis", "viridis"}, rr::color_map_from_string, "colormap");
}

}  // namespace
