#pragma once

#include <string>

namespace ridgeline::report {

/**
 * `text` made safe inside XML or HTML elements and quoted attributes: & < > " ' become entities
 * (' as &#39;, which both read), and the control characters XML 1.0 forbids (below 0x20 except
 * tab, newline and carriage return) are dropped. report.html and check's JUnit XML both use it.
 */
std::string escape_markup(const std::string& text);

}  // namespace ridgeline::report
