#pragma once
// Splits a loop over rows between the machine's cores (internal to ridgeline::grid and ridgeline::terrain; not an API).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <thread>
#include <vector>

#include "ridgeline/grid/Progress.hpp"

namespace ridgeline::grid::detail {

/**
 * Calls body(row, row + 1) for every row of [0, rows), the rows handed out one at a time to the
 * machine's cores (a thread for every `rows_per_thread` rows at most, 64 unless said). The calling
 * thread works too and, between its rows, reports `progress(stage, done fraction)` every 1/256 of
 * the rows or every second, whichever comes first, and once more when no row is left to take;
 * false from it stops every thread after its current row, and then the function returns false
 * (some rows may not be computed). Each row must be independent of the others, so the result does
 * not depend on the order or the number of threads.
 */
template <class Body>
bool parallel_rows(int rows, const ProgressCallback& progress, const char* stage, const Body& body,
                   int rows_per_thread = 64) {
  using Clock = std::chrono::steady_clock;
  const int threads = std::max(
      1, std::min<int>(static_cast<int>(std::thread::hardware_concurrency()), rows / std::max(1, rows_per_thread)));
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::atomic<bool> stop{false};
  auto work = [&](bool report) {
    int reported = 0;
    Clock::time_point last = Clock::now();
    for (;;) {
      if (stop.load(std::memory_order_relaxed)) {
        return;
      }
      const int y = next.fetch_add(1, std::memory_order_relaxed);
      if (y >= rows) {
        // The other threads may have taken every row: ask once more, so that a cancel is seen.
        if (report && progress && reported < done.load() && !progress(stage, static_cast<double>(done.load()) / rows)) {
          stop.store(true, std::memory_order_relaxed);
        }
        return;
      }
      body(y, y + 1);
      const int d = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (report && progress) {
        const Clock::time_point now = Clock::now();
        if (static_cast<long long>(d - reported) * 256 >= rows || now - last >= std::chrono::seconds(1)) {
          reported = d;
          last = now;
          if (!progress(stage, static_cast<double>(d) / rows)) {
            stop.store(true, std::memory_order_relaxed);
          }
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back(work, false);
  }
  work(true);
  for (auto& th : pool) {
    th.join();
  }
  return !stop.load();
}

//! parallel_rows without progress or cancelling.
template <class Body>
void parallel_rows(int rows, const Body& body) {
  (void)parallel_rows(rows, ProgressCallback{}, "", body);
}

//! The number of chunks for_chunks splits `n` items into: of at least 16384 items, at most 256.
inline std::size_t chunk_count(std::size_t n) { return std::clamp<std::size_t>(n / 16384, 1, 256); }

//! Calls body(k, begin, end) for every chunk k of [0, n), [k * n / chunks, (k + 1) * n / chunks)
//! with chunks = chunk_count(n), on the machine's cores.
template <class Body>
void for_chunks(std::size_t n, const Body& body) {
  const std::size_t chunks = chunk_count(n);
  parallel_rows(static_cast<int>(chunks),
                [&](int k, int) { body(static_cast<std::size_t>(k), k * n / chunks, (k + 1) * n / chunks); });
}

//! for_chunks into exactly `chunks` chunks (at least 1), handed out one at a time to up to one
//! thread each (at most one a core).
template <class Body>
void for_chunks(std::size_t n, std::size_t chunks, const Body& body) {
  chunks = std::max<std::size_t>(chunks, 1);
  (void)parallel_rows(
      static_cast<int>(chunks), ProgressCallback{}, "",
      [&](int k, int) { body(static_cast<std::size_t>(k), k * n / chunks, (k + 1) * n / chunks); }, 1);
}

}  // namespace ridgeline::grid::detail
