#pragma once

#include <chrono>

namespace ridgeline {

/**
 * `start + seconds` on the steady clock, or time_point::max() (no deadline) when `seconds` is not
 * > 0 (0, negative, NaN) or so large that the sum would overflow the clock (1e10 s, inf): a
 * plain duration_cast of such a value wraps around to a deadline in the past.
 */
inline std::chrono::steady_clock::time_point deadline_after(std::chrono::steady_clock::time_point start,
                                                            double seconds) {
  using Clock = std::chrono::steady_clock;
  const double room_s = std::chrono::duration<double>(Clock::time_point::max() - start).count();
  if (!(seconds > 0.0) || !(seconds < 0.5 * room_s)) {
    return Clock::time_point::max();
  }
  return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace ridgeline
