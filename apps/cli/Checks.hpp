#pragma once
// Value checks for command-line options that CLI11 lacks: its PositiveNumber and
// NonNegativeNumber let `nan` and `inf` through, and nothing refuses an empty path.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include "ridgeline/grid/EnumNames.hpp"

namespace ridgeline::cli {

//! The range a number option must lie in (always finite).
enum class NumberRange { kAny, kNonNegative, kPositive };

//! Refuses anything but a finite number in `range` (exit code 2, the message names the option).
inline CLI::Validator finite_number(NumberRange range = NumberRange::kAny) {
  const char* name = range == NumberRange::kPositive      ? "POSITIVE"
                     : range == NumberRange::kNonNegative ? "NONNEGATIVE"
                                                          : "FINITE";
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v)) {
          return "must be a finite number, got '" + text + "'";
        }
        if (range == NumberRange::kPositive && !(v > 0.0)) {
          return "must be > 0, got " + text;
        }
        if (range == NumberRange::kNonNegative && v < 0.0) {
          return "must be >= 0, got " + text;
        }
        return {};
      },
      name);
}

//! Refuses an empty string (an empty --out would write into the working directory's root files).
inline CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? "must not be empty" : std::string(); }, "PATH");
}

/**
 * Makes `option` take one of the words of `names` (any case) and store its value, with the words
 * in --help as `a|b|c` and the default `default_word`, instead of CLI11's enum mapping
 * (`ENUM:value in {a->0,...} OR {0,...}`). A wrong word is a usage error listing the words.
 */
template <class E>
CLI::Option* word_choice(CLI::Option* option, const std::map<std::string, E>& names, const std::string& default_word) {
  const std::string words = enum_choices(names);
  // transform() puts a validator first: the word check below runs before the mapping.
  const CLI::Validator known_word(
      [names, words](std::string& text) -> std::string {
        for (const auto& entry : names) {
          if (CLI::detail::to_lower(entry.first) == CLI::detail::to_lower(text)) {
            return {};
          }
        }
        return "must be one of " + words + ", got '" + text + "'";
      },
      "");
  return option->transform(CLI::CheckedTransformer(names, CLI::ignore_case).description(""))
      ->transform(known_word)
      ->type_name(words)
      ->default_str(default_word);
}

}  // namespace ridgeline::cli
