#pragma once

#include <string>

#include "ridgeline/report/Markup.hpp"

namespace ridgeline::report {

//! A number for a table cell: integers exactly, others with 6 significant digits; "—" for NaN.
std::string format_number(double value);

//! The unit of a key from its suffix (_m, _s, _deg, _mps, _us, ...), or "" for none.
std::string unit_of_key(const std::string& key);

}  // namespace ridgeline::report
