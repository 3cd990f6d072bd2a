#pragma once
// Large-block reads of a file's binary body (private to ridgeline::terrain): pread through one
// buffer, no per-record calls, and huge pages for the large arrays the records go to.

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

#include "ridgeline/grid/detail/LayerMemory.hpp"

namespace ridgeline::terrain::detail {

// A file descriptor that closes itself.
struct Fd {
  int fd{-1};
  ~Fd() {
    if (fd >= 0) {
      ::close(fd);
    }
  }
};

// Reads a file from `offset` up to `end` through one buffer of `block` bytes (pread).
class BlockReader {
 public:
  BlockReader(int fd, std::uint64_t offset, std::uint64_t end, std::size_t block)
      : fd_(fd), file_pos_(offset), end_(end), buf_(block) {}
  //! The next n bytes (n <= the block size); nullptr when the file ends first or a read fails.
  const std::uint8_t* next(std::size_t n) {
    if (avail_ - at_ < n && !refill(n)) {
      return nullptr;
    }
    const std::uint8_t* p = buf_.data() + at_;
    at_ += n;
    return p;
  }
  //! Skips n bytes; false when that passes the end of the file.
  bool skip(std::uint64_t n) {
    if (n <= avail_ - at_) {
      at_ += n;
      return true;
    }
    n -= avail_ - at_;
    at_ = avail_ = 0;
    if (n > end_ - file_pos_) {
      return false;
    }
    file_pos_ += n;
    return true;
  }
  //! Whether the last failure was a read error (rather than the end of the file).
  bool failed() const { return failed_; }
  //! Byte offset of the next byte in the file.
  std::uint64_t position() const { return file_pos_ - (avail_ - at_); }

 private:
  bool refill(std::size_t n) {
    std::memmove(buf_.data(), buf_.data() + at_, avail_ - at_);
    avail_ -= at_;
    at_ = 0;
    while (avail_ < n) {
      const std::size_t want =
          static_cast<std::size_t>(std::min<std::uint64_t>(buf_.size() - avail_, end_ - file_pos_));
      if (want == 0) {
        return false;
      }
      const ssize_t got = ::pread(fd_, buf_.data() + avail_, want, static_cast<off_t>(file_pos_));
      if (got < 0 && errno == EINTR) {
        continue;
      }
      if (got <= 0) {
        failed_ = got < 0;
        return false;
      }
      avail_ += static_cast<std::size_t>(got);
      file_pos_ += static_cast<std::uint64_t>(got);
    }
    return true;
  }

  int fd_;
  std::uint64_t file_pos_;  // offset of buf_[avail_] in the file
  std::uint64_t end_;
  std::vector<std::uint8_t> buf_;
  std::size_t at_{0};
  std::size_t avail_{0};
  bool failed_{false};
};

//! Reads bytes [offset, offset + n) of `fd` into `out`; false on a read error or an early end.
inline bool read_range(int fd, std::uint64_t offset, std::uint8_t* out, std::size_t n) {
  while (n > 0) {
    const ssize_t got = ::pread(fd, out, n, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) {
      continue;
    }
    if (got <= 0) {
      return false;
    }
    out += got;
    n -= static_cast<std::size_t>(got);
    offset += static_cast<std::uint64_t>(got);
  }
  return true;
}

}  // namespace ridgeline::terrain::detail
