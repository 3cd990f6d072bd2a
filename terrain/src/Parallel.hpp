#pragma once
// Splits a loop over rows between the machine's cores (private to ridgeline::terrain).

#include <algorithm>
#include <thread>
#include <vector>

namespace ridgeline::terrain::detail {

//! Calls body(row_begin, row_end) on disjoint row ranges covering [0, rows), in parallel.
template <class Body>
void parallel_rows(int rows, const Body& body) {
  const int threads = std::max(1, std::min<int>(static_cast<int>(std::thread::hardware_concurrency()), rows / 64));
  if (threads <= 1) {
    body(0, rows);
    return;
  }
  std::vector<std::thread> pool;
  const int chunk = (rows + threads - 1) / threads;
  for (int t = 0; t < threads; ++t) {
    const int b = t * chunk;
    const int e = std::min(rows, b + chunk);
    if (b < e) {
      pool.emplace_back([&body, b, e] { body(b, e); });
    }
  }
  for (auto& th : pool) {
    th.join();
  }
}

}  // namespace ridgeline::terrain::detail
