#pragma once
// Small limits for the harnesses, so that a lying header fails with kLimitExceeded instead of
// making the fuzzer spend its time (and memory) on a legal but huge allocation.

#include <cstddef>

#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::fuzz {

constexpr std::size_t kMaxPoints = std::size_t{1} << 18;
constexpr std::size_t kMaxCells = std::size_t{1} << 20;

inline terrain::LoadOptions small_load_options() {
  terrain::LoadOptions options;
  options.max_points = kMaxPoints;
  options.skip_invalid_points = true;
  options.import_timeout_s = 5.0;  // below libFuzzer's -timeout, so a looping import is an Error
  return options;
}

}  // namespace ridgeline::fuzz
