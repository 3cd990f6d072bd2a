#pragma once

// The open list of GridPlanner (private to the planning library).

#include <algorithm>
#include <cstdint>
#include <vector>

namespace ridgeline::planning::detail {

//! An open-list entry: f orders, h breaks ties (the node nearer the goal first).
struct OpenEntry {
  double f;
  float h;
  std::uint32_t node;
};

inline bool better(const OpenEntry& a, const OpenEntry& b) { return a.f < b.f || (a.f == b.f && a.h < b.h); }

/**
 * The open list: a 4-ary min-heap on (f, h) with each node's position kept, so that a node whose
 * g improves moves up in place (decrease-key) instead of leaving a stale entry behind. The heap
 * then holds each open node once, which keeps it small (the search frontier) and cache-resident;
 * with lazy duplicates there were about 2.2 entries per expansion. Positions are valid only for
 * nodes in the heap, so nothing needs resetting between searches.
 */
class OpenList {
 public:
  //! Room for node indices 0 .. node_count - 1.
  void reserve_nodes(std::size_t node_count) { pos_.resize(node_count); }
  void clear() { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  //! The node that pop() returns next; false when empty.
  bool peek(std::uint32_t& node) const {
    if (heap_.empty()) {
      return false;
    }
    node = heap_.front().node;
    return true;
  }
  //! Adds a node that is not in the heap.
  void push(const OpenEntry& e) {
    heap_.push_back(e);
    sift_up(heap_.size() - 1, e);
  }
  //! Lowers the key of a node that is in the heap.
  void decrease(const OpenEntry& e) { sift_up(pos_[e.node], e); }
  OpenEntry pop() {
    const OpenEntry top = heap_.front();
    const OpenEntry last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n == 0) {
      return top;
    }
    std::size_t i = 0;
    while (true) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) {
        break;
      }
      std::size_t best = first;
      const std::size_t end = std::min(first + 4, n);
      for (std::size_t c = first + 1; c < end; ++c) {
        if (better(heap_[c], heap_[best])) {
          best = c;
        }
      }
      if (!better(heap_[best], last)) {
        break;
      }
      place(i, heap_[best]);
      i = best;
    }
    place(i, last);
    return top;
  }

 private:
  void place(std::size_t i, const OpenEntry& e) {
    heap_[i] = e;
    pos_[e.node] = static_cast<std::uint32_t>(i);
  }
  void sift_up(std::size_t i, const OpenEntry& e) {
    while (i > 0) {
      const std::size_t up = (i - 1) >> 2;
      if (!better(e, heap_[up])) {
        break;
      }
      place(i, heap_[up]);
      i = up;
    }
    place(i, e);
  }

  std::vector<OpenEntry> heap_;
  std::vector<std::uint32_t> pos_;  // position in heap_ of each node that is in it
};

}  // namespace ridgeline::planning::detail
