#include "ridgeline/terrain/Limits.hpp"

#include <sys/stat.h>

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

}  // namespace ridgeline
