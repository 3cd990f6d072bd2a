#pragma once

#include <string>

#include "ridgeline/terrain/Expected.hpp"

namespace ridgeline {

/**
 * Writes a file under a temporary name beside its final path and renames it into place on
 * commit(), so that an interrupted or failed write never leaves a file that looks complete.
 * Without commit(), the destructor removes the temporary file.
 */
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }
  //! Where the content must be written before commit().
  const std::string& temp_path() const { return temp_path_; }
  //! Renames the temporary file to path(); an Error names the path when that fails.
  Status commit();

 private:
  std::string path_;
  std::string temp_path_;
  bool committed_{false};
};

//! Writes `content` to `path` atomically (see AtomicFile).
Status write_file_atomically(const std::string& path, const std::string& content);

}  // namespace ridgeline
