#include "ridgeline/terrain/AtomicFile.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace ridgeline {
namespace {
std::atomic<unsigned> g_counter{0};
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)),
      temp_path_(path_ + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++)) {}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::remove(temp_path_.c_str());
  }
}

Status AtomicFile::commit() {
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    return Error{ErrorCode::kIo, path_ + ": cannot move the finished file into place: " + std::strerror(errno)};
  }
  committed_ = true;
  return {};
}

Status write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out) {
      return Error{ErrorCode::kIo, path + ": cannot open for writing: " + std::strerror(errno)};
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      return Error{ErrorCode::kIo, path + ": write failed: " + std::strerror(errno)};
    }
  }
  return file.commit();
}

}  // namespace ridgeline
