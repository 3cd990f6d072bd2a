#include "ridgeline/grid/AtomicFile.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace ridgeline {
namespace {
namespace fs = std::filesystem;

std::atomic<unsigned> g_counter{0};

bool same_file(const struct stat& a, int fd) {
  struct stat b {};
  return ::fstat(fd, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// The names a symbolic link chain passes through: `path`, then each link's target in turn (the
// last one is not a link, or a link that cannot be read).
std::vector<fs::path> link_chain(const std::string& path) {
  std::vector<fs::path> chain{fs::path(path)};
  std::error_code ec;
  while (chain.size() < 40 && fs::is_symlink(fs::symlink_status(chain.back(), ec))) {
    const fs::path target = fs::read_symlink(chain.back(), ec);
    if (ec) {
      break;
    }
    chain.push_back(target.is_absolute() ? target : (chain.back().parent_path() / target).lexically_normal());
  }
  return chain;
}

// /proc/<pid>/fd/N, /proc/self/fd/N, /dev/fd/N: an open file descriptor, not a name to replace.
bool names_a_descriptor(const fs::path& p) {
  const std::string s = p.lexically_normal().string();
  if (s.rfind("/dev/fd/", 0) == 0) {
    return true;
  }
  const std::size_t fd = s.find("/fd/", 6);
  return s.rfind("/proc/", 0) == 0 && fd != std::string::npos && s.find('/', 6) == fd;
}

// True when `path` names something that must be written in place: it exists and is not a regular
// file, it is the process's own stdout or stderr (e.g. /dev/stdout redirected to a file), or a
// symbolic link on the way names an open descriptor.
bool write_in_place(const std::string& path, const std::vector<fs::path>& chain) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return false;  // nothing there yet (or a dangling link): create it
  }
  return !S_ISREG(st.st_mode) || same_file(st, STDOUT_FILENO) || same_file(st, STDERR_FILENO) ||
         std::any_of(chain.begin(), chain.end(), names_a_descriptor);
}
}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const std::vector<fs::path> chain = link_chain(path_);
  if (write_in_place(path_, chain)) {
    direct_ = true;
    target_ = path_;
    temp_path_ = path_;
    return;
  }
  target_ = chain.back().string();  // rename over the file a link names, not over the link
  temp_path_ = target_ + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++);
}

AtomicFile::~AtomicFile() {
  if (!committed_ && !direct_) {
    std::remove(temp_path_.c_str());
  }
}

Status AtomicFile::commit() {
  if (!direct_ && std::rename(temp_path_.c_str(), target_.c_str()) != 0) {
    return Error{ErrorCode::kIo, path_ + ": cannot move the finished file into place: " + std::strerror(errno)};
  }
  committed_ = true;
  return {};
}

Status write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  {
    // A special file is appended to: stdout redirected with `>>` keeps what it holds.
    std::ofstream out(file.temp_path(), std::ios::binary | (file.direct() ? std::ios::app : std::ios::trunc));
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
