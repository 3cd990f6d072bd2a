#include "ridgeline/grid/Limits.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace ridgeline {

Status check_file_size(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    return {};
  }
  const auto size = static_cast<unsigned long long>(st.st_size);
  if (size > max_bytes) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": the file has " + std::to_string(size) + " bytes, over the limit of " +
                     std::to_string(max_bytes) + " bytes",
                 "max_file_bytes"};
  }
  return {};
}

Expected<std::string> read_text_file(const std::string& path, std::size_t max_bytes, const char* limit) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    return Error{ErrorCode::kIo, path + ": " + std::strerror(errno)};
  }
  std::string text;
  char chunk[65536];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, f.get());
    if (n > max_bytes - std::min(max_bytes, text.size())) {
      return Error{ErrorCode::kLimitExceeded, path + ": more than the limit of " + std::to_string(max_bytes) + " bytes",
                   limit};
    }
    text.append(chunk, n);
    if (n < sizeof chunk) {
      break;
    }
  }
  if (std::ferror(f.get()) != 0) {
    return Error{ErrorCode::kIo, path + ": read failed"};
  }
  return text;
}

}  // namespace ridgeline
