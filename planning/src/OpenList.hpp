#pragma once

// The two open lists of GridPlanner (private to the planning library).

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace ridgeline::planning::detail {

//! An open-list entry: f orders, h breaks ties (the node nearer the goal first).
struct OpenEntry {
  double f;
  float h;
  std::uint32_t node;
};

inline bool better(const OpenEntry& a, const OpenEntry& b) { return a.f < b.f || (a.f == b.f && a.h < b.h); }

//! A 4-ary min-heap on (f, h): for evaluations whose f may decrease along a path (inadmissible).
class FourAryHeap {
 public:
  void clear() { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  //! The node that pop() returns next, if known without work; false when empty.
  bool peek(std::uint32_t& node) const {
    if (heap_.empty()) {
      return false;
    }
    node = heap_.front().node;
    return true;
  }
  void push(const OpenEntry& e) {
    std::size_t i = heap_.size();
    heap_.push_back(e);
    while (i > 0) {
      const std::size_t up = (i - 1) >> 2;
      if (!better(e, heap_[up])) {
        break;
      }
      heap_[i] = heap_[up];
      i = up;
    }
    heap_[i] = e;
  }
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
      heap_[i] = heap_[best];
      i = best;
    }
    heap_[i] = last;
    return top;
  }

 private:
  std::vector<OpenEntry> heap_;
};

/**
 * A radix heap (Ahuja, Mehlhorn, Orlin and Tarjan, "Faster Algorithms for the Shortest Path
 * Problem", JACM 1990) on the bit patterns of non-negative doubles, which order like the doubles.
 * Valid when popped keys never decrease, as with a consistent heuristic; a key pushed below the
 * last popped one (by rounding) is taken as equal to it. Entries whose f equals the last popped key
 * wait in a binary heap on h, so the order is exactly (f, h) as in FourAryHeap. Pushes are O(1),
 * pops amortised O(log range), and the buckets are read and written sequentially.
 */
class RadixHeap {
 public:
  void clear() {
    for (auto& b : buckets_) {
      b.clear();
    }
    ties_.clear();
    last_ = 0;
    size_ = 0;
    occupied_ = 0;
  }
  bool empty() const { return size_ == 0; }
  //! The node that pop() returns next, if known without work (refilling early would change the
  //! order of pushes still to come); false otherwise.
  bool peek(std::uint32_t& node) const {
    if (ties_.empty()) {
      return false;
    }
    node = ties_.front().node;
    return true;
  }
  void push(const OpenEntry& e) {
    std::uint64_t key = bits(e.f);
    key = std::max(key, last_);
    ++size_;
    if (key == last_) {
      push_tie(Tie{e.h, e.node, e.f});
      return;
    }
    const std::size_t b = bucket_of(key);
    buckets_[b].push_back(Item{key, e.h, e.node});
    occupied_ |= std::uint64_t{1} << (b - 1);
  }
  OpenEntry pop() {
    if (ties_.empty()) {
      refill();
    }
    if (ties_.size() > 1) {
      std::pop_heap(ties_.begin(), ties_.end(), tie_after);
    }
    const Tie t = ties_.back();
    ties_.pop_back();
    --size_;
    return OpenEntry{t.f, t.h, t.node};
  }

 private:
  struct Item {
    std::uint64_t key;
    float h;
    std::uint32_t node;
  };
  struct Tie {
    float h;
    std::uint32_t node;
    double f;
  };
  static bool tie_after(const Tie& a, const Tie& b) { return a.h > b.h; }
  static std::uint64_t bits(double f) {
    std::uint64_t b = 0;
    std::memcpy(&b, &f, sizeof b);
    return b;
  }
  static double value(std::uint64_t b) {
    double f = 0.0;
    std::memcpy(&f, &b, sizeof f);
    return f;
  }
  std::size_t bucket_of(std::uint64_t key) const {
    return key == last_ ? 0 : 64 - static_cast<std::size_t>(__builtin_clzll(key ^ last_));
  }
  void push_tie(const Tie& t) {
    ties_.push_back(t);
    if (ties_.size() > 1) {
      std::push_heap(ties_.begin(), ties_.end(), tie_after);
    }
  }
  // Moves the entries with the next smallest key into ties_.
  void refill() {
    // The lowest non-empty bucket, from the occupancy mask (bit i - 1 stands for bucket i).
    const std::size_t i = static_cast<std::size_t>(__builtin_ctzll(occupied_)) + 1;
    occupied_ &= occupied_ - 1;
    auto& b = buckets_[i];
    if (b.size() == 1) {  // the common case: nothing to redistribute
      last_ = b.front().key;
      ties_.push_back(Tie{b.front().h, b.front().node, value(last_)});
      b.clear();
      return;
    }
    std::uint64_t min_key = b.front().key;
    for (const Item& it : b) {
      min_key = std::min(min_key, it.key);
    }
    last_ = min_key;
    const double f = value(min_key);
    for (const Item& it : b) {
      if (it.key == last_) {
        ties_.push_back(Tie{it.h, it.node, f});
      } else {
        const std::size_t to = bucket_of(it.key);
        buckets_[to].push_back(it);
        occupied_ |= std::uint64_t{1} << (to - 1);
      }
    }
    b.clear();
    if (ties_.size() > 1) {
      std::make_heap(ties_.begin(), ties_.end(), tie_after);
    }
  }

  std::array<std::vector<Item>, 65> buckets_;
  std::vector<Tie> ties_;
  std::uint64_t last_{0};
  std::size_t size_{0};
  std::uint64_t occupied_{0};  // bit i - 1 set: bucket i is not empty
};

}  // namespace ridgeline::planning::detail
