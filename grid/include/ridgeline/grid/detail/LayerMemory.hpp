#pragma once
// Full-grid buffers on transparent huge pages (internal to ridgeline::grid and ridgeline::terrain; not an API).

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ridgeline::grid::detail {

/**
 * Asks for transparent huge pages (madvise mode is enough) on the 2 MiB pages wholly inside
 * [data, data + bytes), before they are first written: one page fault per 2 MiB rather than per
 * 4 KiB. On this kind of VM the page faults of a fresh 34 MB layer cost about as much as the
 * arithmetic of a feature over it. Harmless where THP is off.
 */
inline void prefer_huge_pages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto at = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (at + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (at + bytes) & ~(kHuge - 1);
  if (end > begin) {
    (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

//! `n` copies of `fill`, the storage on huge pages when it is large (see prefer_huge_pages).
template <class T>
std::vector<T> layer_of(std::size_t n, T fill) {
  std::vector<T> v;
  v.reserve(n);  // allocated (mapped) but not yet touched
  if (n * sizeof(T) >= (std::size_t{4} << 20)) {
    prefer_huge_pages(v.data(), n * sizeof(T));
  }
  v.assign(n, fill);
  return v;
}

//! A copy of `src`, on huge pages when it is large.
template <class T>
std::vector<T> copy_of(const std::vector<T>& src) {
  std::vector<T> v;
  v.reserve(src.size());
  if (src.size() * sizeof(T) >= (std::size_t{4} << 20)) {
    prefer_huge_pages(v.data(), src.size() * sizeof(T));
  }
  v.assign(src.begin(), src.end());
  return v;
}

//! Gives `v` (empty or not) `n` copies of `fill`, on huge pages when it gets new storage.
template <class T>
void assign_layer(std::vector<T>& v, std::size_t n, T fill) {
  if (v.capacity() < n) {
    v = layer_of(n, fill);
  } else {
    v.assign(n, fill);
  }
}

}  // namespace ridgeline::grid::detail
