#pragma once
// The words of an enumeration, from its to_string (grid core: header only, no dependency).

#include <initializer_list>
#include <map>
#include <string>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline {

/**
 * The words of an enumeration's values, in alphabetical order: what a scene file, run.json and the
 * command line call each value. Each library defines, beside each enum E,
 * `const char* to_string(E)` (a switch, so the compiler checks that every value has a word), a
 * table `e_names()` built by enum_names() from the list of values, and `e_from_string(word)`
 * through parse_enum(). The tables feed the scene parser and the CLI's choices, so a word is
 * spelled in one place.
 */
template <class E>
using EnumNames = std::map<std::string, E>;

//! The table of `values`, each under to_string(value) (found by argument-dependent lookup).
template <class E>
EnumNames<E> enum_names(std::initializer_list<E> values) {
  EnumNames<E> table;
  for (E value : values) {
    table.emplace(to_string(value), value);
  }
  return table;
}

//! The words of `table` joined by `|` ("a|b|c").
template <class E>
std::string enum_choices(const EnumNames<E>& table) {
  std::string out;
  for (const auto& entry : table) {
    out += (out.empty() ? "" : "|") + entry.first;
  }
  return out;
}

//! The value called `word`; kInvalidArgument "`what` must be a|b|c, got 'word'" otherwise.
template <class E>
Expected<E> parse_enum(const EnumNames<E>& table, const std::string& word, const std::string& what) {
  const auto it = table.find(word);
  if (it == table.end()) {
    return Error{ErrorCode::kInvalidArgument, what + " must be " + enum_choices(table) + ", got '" + word + "'"};
  }
  return it->second;
}

}  // namespace ridgeline
