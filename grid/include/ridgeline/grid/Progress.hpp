#pragma once

#include <functional>

namespace ridgeline::grid {

/**
 * Progress report from a long operation: the stage name ("read", "rasterize", ...) and the done
 * fraction in [0, 1]. Return false to cancel: the operation then fails with ErrorCode::kCancelled.
 * Libraries call it at most a few hundred times per stage; an empty function is never called.
 */
using ProgressCallback = std::function<bool(const char* stage, double fraction)>;

}  // namespace ridgeline::grid
