#pragma once

// The open list of GridPlanner (private to the planning library).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

namespace ridgeline::planning::detail {

__extension__ typedef unsigned __int128 OpenKey;

/**
 * An open-list entry: f orders, h breaks ties (the node nearer the goal first), then the node
 * index. f and h are never negative, so their IEEE bit patterns order like the values, and the
 * whole entry compares as one 128-bit unsigned integer (f bits high, then h bits, then the node):
 * a comparison is two instructions and the choice of the best child needs no branch.
 */
struct OpenEntry {
  std::uint64_t low;   // h bits << 32 | node
  std::uint64_t high;  // f bits

  static OpenEntry make(double f, float h, std::uint32_t node) {
    std::uint64_t fb;
    std::uint32_t hb;
    std::memcpy(&fb, &f, sizeof fb);
    std::memcpy(&hb, &h, sizeof hb);
    return OpenEntry{(static_cast<std::uint64_t>(hb) << 32) | node, fb};
  }
  std::uint32_t node() const { return static_cast<std::uint32_t>(low); }
  OpenKey key() const { return (static_cast<OpenKey>(high) << 64) | low; }
};

/**
 * The open list: a 4-ary min-heap with each node's position kept, so that a node whose g improves
 * moves up in place (decrease-key) instead of leaving a stale entry behind; the heap then holds
 * each open node once. Children of slot i are 4i+1 .. 4i+4: the storage is offset so that each
 * group of four (64 bytes) is one cache line, and the slots past the end hold the largest key, so
 * the best child is found without a branch and without a bounds check per child. pop() walks the
 * hole down to a leaf and sifts the last entry up from there (Floyd), which saves a comparison per
 * level, since the last entry almost always belongs near the bottom. Positions are valid only for
 * nodes in the heap, so nothing needs resetting between searches.
 */
class OpenList {
 public:
  //! Room for node indices 0 .. node_count - 1.
  void reserve_nodes(std::size_t node_count) { pos_.resize(node_count); }
  void clear() {
    if (heap_ == nullptr) {
      grow();
    }
    std::fill(heap_, end_ + kPad, sentinel());
    end_ = heap_;
  }
  bool empty() const { return end_ == heap_; }
  //! The node that pop() returns next; false when empty.
  bool peek(std::uint32_t& node) const {
    node = heap_[0].node();
    return end_ != heap_;
  }
  //! Adds a node that is not in the heap.
  void push(const OpenEntry& e) {
    if (end_ >= limit_) {
      grow();
    }
    sift_up(static_cast<std::size_t>(end_ - heap_), e);
    ++end_;
  }
  //! Lowers the key of a node that is in the heap.
  void decrease(const OpenEntry& e) { sift_up(pos_[e.node()], e); }
  OpenEntry pop() {
    const OpenEntry top = heap_[0];
    --end_;
    const std::size_t n = static_cast<std::size_t>(end_ - heap_);
    const OpenEntry last = *end_;
    *end_ = sentinel();
    if (n == 0) {
      return top;
    }
    std::size_t i = 0;
    std::size_t next_c = 1;
    for (std::size_t c = 1; c < n; c = next_c) {
      // The best of four without a branch and without reading the winner again: a tournament
      // on values held in registers (the entry is its own key).
      const OpenEntry* g = heap_ + c;
      std::uint64_t m1 = std::uint64_t{0} - static_cast<std::uint64_t>(g[1].key() < g[0].key());
      std::uint64_t m3 = std::uint64_t{0} - static_cast<std::uint64_t>(g[3].key() < g[2].key());
      opaque(m1);
      opaque(m3);
      const OpenEntry a{select(g[0].low, g[1].low, m1), select(g[0].high, g[1].high, m1)};
      const OpenEntry b{select(g[2].low, g[3].low, m3), select(g[2].high, g[3].high, m3)};
      const std::size_t ia = c + (m1 & 1U);
      const std::size_t ib = c + 2 + (m3 & 1U);
      std::uint64_t mb = std::uint64_t{0} - static_cast<std::uint64_t>(b.key() < a.key());
      opaque(mb);
      const OpenEntry best{select(a.low, b.low, mb), select(a.high, b.high, mb)};
      place(i, best);
      i = select(ia, ib, mb);
      next_c = select(4 * ia + 1, 4 * ib + 1, mb);  // both ready before mb: one step off the chain
    }
    sift_up(i, last);
    return top;
  }

 private:
  static constexpr std::size_t kPad = 5;  // sentinel slots past the end (a full group of children)
  // An unpredictable choice must stay a data dependency: the compiler may not know the value.
  static void opaque(std::uint64_t& v) { __asm__("" : "+r"(v)); }
  //! x where mask is 0, y where it is all ones.
  static std::uint64_t select(std::uint64_t x, std::uint64_t y, std::uint64_t mask) { return x ^ ((x ^ y) & mask); }
  static OpenEntry sentinel() { return OpenEntry{~std::uint64_t{0}, ~std::uint64_t{0}}; }

  void grow() {
    const std::size_t size = static_cast<std::size_t>(end_ - heap_);
    const std::size_t capacity = heap_ == nullptr ? 4096 : 2 * static_cast<std::size_t>(limit_ - heap_ + kPad);
    // 64-byte alignment of slot 1: the base is 48 bytes past a line boundary.
    std::unique_ptr<OpenEntry[]> storage(new OpenEntry[capacity + 4]);
    const auto address = reinterpret_cast<std::uintptr_t>(storage.get());
    OpenEntry* heap = storage.get() + ((48 - address % 64 + 64) % 64) / sizeof(OpenEntry);
    std::fill(heap, heap + capacity, sentinel());
    if (heap_ != nullptr) {
      std::copy(heap_, end_, heap);
    }
    storage_ = std::move(storage);
    heap_ = heap;
    end_ = heap + size;
    limit_ = heap + capacity - kPad;
  }
  void place(std::size_t i, const OpenEntry& e) {
    heap_[i] = e;
    pos_[e.node()] = static_cast<std::uint32_t>(i);
  }
  void sift_up(std::size_t i, const OpenEntry& e) {
    const OpenKey k = e.key();
    while (i > 0) {
      const std::size_t up = (i - 1) >> 2;
      if (!(k < heap_[up].key())) {
        break;
      }
      place(i, heap_[up]);
      i = up;
    }
    place(i, e);
  }

  std::unique_ptr<OpenEntry[]> storage_;
  // Pointers, not sizes: a store of an entry (64-bit integers) may alias a size_t member, which
  // would make the compiler reload every member after each store.
  OpenEntry* heap_{nullptr};
  OpenEntry* end_{nullptr};         // one past the last entry
  OpenEntry* limit_{nullptr};       // push() grows the storage when end_ reaches this
  std::vector<std::uint32_t> pos_;  // position in the heap of each node that is in it
};

}  // namespace ridgeline::planning::detail
