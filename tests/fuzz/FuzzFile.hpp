#pragma once

// Loaders read files: each harness writes its input to a private temporary file first.

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace ridgeline::fuzz {

//! A private directory for this fuzzing process (inputs may name files beside them, e.g. map.pgm).
inline const std::string& fuzz_dir() {
  static const std::string dir = [] {
    std::string d = "/tmp/ridgeline_fuzz_" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0700);
    return d;
  }();
  return dir;
}

class FuzzFile {
 public:
  FuzzFile(const std::uint8_t* data, std::size_t size, const char* suffix) {
    path_ = fuzz_dir() + "/input" + suffix;
    if (std::FILE* f = std::fopen(path_.c_str(), "wb")) {
      std::fwrite(data, 1, size, f);
      std::fclose(f);
    }
  }
  ~FuzzFile() { std::remove(path_.c_str()); }
  FuzzFile(const FuzzFile&) = delete;
  FuzzFile& operator=(const FuzzFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ridgeline::fuzz
