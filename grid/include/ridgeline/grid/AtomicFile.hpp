#pragma once

#include <string>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline {

/**
 * Writes a file under a temporary name beside its final path and renames it into place on
 * commit(), so that an interrupted or failed write never leaves a file that looks complete.
 * Without commit(), the destructor removes the temporary file.
 *
 * Symbolic links are followed: the temporary file is made beside, and renamed over, the file the
 * link names, so the link stays. A target that exists and is not a regular file (a character
 * device such as /dev/null, a FIFO, a socket, the process's own stdout or stderr as
 * /dev/stdout) is written directly: temp_path() is then the path itself and commit() renames
 * nothing, so special files are never replaced.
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
  //! True when the target is written in place (a special file, see above).
  bool direct() const { return direct_; }
  //! Renames the temporary file to the target; an Error names the path when that fails.
  Status commit();

 private:
  std::string path_;
  std::string target_;  // path_ with its symbolic links resolved
  std::string temp_path_;
  bool direct_{false};
  bool committed_{false};
};

//! Writes `content` to `path` atomically (see AtomicFile).
Status write_file_atomically(const std::string& path, const std::string& content);

}  // namespace ridgeline
