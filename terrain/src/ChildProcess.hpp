#pragma once
// Runs a third-party parser in a child process (private to ridgeline::terrain).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/Progress.hpp"

namespace ridgeline::terrain::detail {

//! Bounds on an isolated child.
struct ChildLimits {
  //! Kill the child after this long [s].
  double timeout_s{300.0};
  //! Address space the child may add to what it inherits [bytes].
  std::size_t extra_address_space_bytes{std::size_t{8} << 30};
};

/**
 * Runs a parser in a child process and returns the bytes it appended to its reply.
 *
 * assimp imports some 40 formats, and malformed files crash it (null dereferences, aborts on its
 * internal asserts, unbounded allocations, endless loops: fuzz_mesh keeps finding new ones), so
 * the import runs in a child: a crash, an abort, memory exhaustion or a hang there becomes an
 * Error that names `path` and says what happened, and the calling process carries on.
 *
 * How the child starts (choose_child_start):
 * - **fork** when the caller is the only thread of its process: the child is a copy that runs
 *   `work` directly. With one thread, no lock can be held by a thread the child lacks.
 * - **the import helper** (`ridgeline-import`, see import_helper_path) when other threads run and
 *   `helper_args` names the work: fork + exec of a fresh process that runs the same work by name
 *   (run_helper_work). A fork of a threaded process copies the locks other threads held at that
 *   instant, and the child deadlocks on the first one it takes: AddressSanitizer's allocator did
 *   exactly that when `check --jobs 2 --render` loaded two vehicle models at once. Without the
 *   helper (a static build, or it was not installed), such a caller forks too, with that risk,
 *   which the timeout bounds.
 *
 * Either way the child holds no other file descriptor of the caller's (so no other thread's pipe
 * stays open), ends with _exit (no atexit handlers, no stdio flush of the caller's buffers) and
 * is always reaped. `progress` (if set) is called with (`stage`, 0.0) about four times a second
 * while the child runs; returning false kills the child and gives kCancelled. An exception thrown
 * by the work ends the child (std::bad_alloc is reported as memory exhaustion).
 *
 * Errors: kIo when the child cannot be started or its output not read; kParse for a crash or an
 * exit with an error (`what` names the parser); kLimitExceeded for the timeout (limit "import_timeout_s")
 * and for running out of memory (limit "memory"); kCancelled.
 */
Expected<std::vector<char>> run_in_child(const std::string& path, const std::string& what, const ChildLimits& limits,
                                         const grid::ProgressCallback& progress, const char* stage,
                                         const std::function<void(std::vector<char>& out)>& work,
                                         const std::vector<std::string>& helper_args = {});

//! How run_in_child starts its child.
enum class ChildStart { kFork, kHelper };

/**
 * kFork when this thread is the only one of the process or no helper exists, else kHelper. The
 * environment variable RIDGELINE_IMPORT_CHILD=fork or =helper overrides it, for tests and
 * diagnosis; with =helper and no helper, run_in_child fails (kIo) instead of forking.
 */
ChildStart choose_child_start();

/**
 * The import helper executable: `ridgeline-import` beside the library that holds this function
 * (the build tree), else in `../libexec/ridgeline/` from it (an installed tree); empty when
 * neither is an executable file.
 */
const std::string& import_helper_path();

/**
 * The work a helper runs by name: `args[0]` is the name, the rest its arguments; the reply goes
 * to `out`. Names: "mesh PATH MAX_POINTS" (read_mesh's assimp import) and "ply PATH" (PCL's PLY
 * reader). Returns false for an unknown name or malformed arguments.
 */
bool run_helper_work(const std::vector<std::string>& args, std::vector<char>& out);

/**
 * The helper's main(): `argv[1]` is the child's extra address space in bytes, `argv[2]...` the
 * work (run_helper_work). It writes the reply to descriptor 3 and ends as a forked child does.
 */
int import_helper_main(int argc, char** argv);

//! The work names of run_helper_work, implemented beside their parsers.
void import_mesh_work(const std::string& path, std::size_t max_points, std::vector<char>& out);
void read_ply_work(const std::string& path, std::vector<char>& out);

/**
 * The byte form of a child's reply, in the host's byte order (parent and child are one binary):
 * values are written as their bytes, strings as u32 length + bytes. The reader checks every length
 * against what arrived, so a truncated or malformed reply is a false return, never a bad read.
 */
class ReplyWriter {
 public:
  explicit ReplyWriter(std::vector<char>& out) : out_(out) {}
  //! Appends the bytes of a trivially copyable value.
  template <class T>
  void put(const T& v) {
    const auto* b = reinterpret_cast<const char*>(&v);
    out_.insert(out_.end(), b, b + sizeof v);
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  //! u64 length + the bytes.
  void put_bytes(const std::uint8_t* data, std::size_t size) {
    put(static_cast<std::uint64_t>(size));
    out_.insert(out_.end(), reinterpret_cast<const char*>(data), reinterpret_cast<const char*>(data) + size);
  }
  //! Replaces whatever was written with u8 1 and the Error (see ReplyReader::get_error).
  void put_error(const Error& e) {
    out_.clear();
    put(std::uint8_t{1});
    put(static_cast<std::uint32_t>(e.code));
    put_string(e.message);
    put_string(e.limit);
  }

 private:
  std::vector<char>& out_;
};

class ReplyReader {
 public:
  explicit ReplyReader(const std::vector<char>& in) : in_(in) {}
  template <class T>
  bool get(T& v) {
    if (in_.size() - at_ < sizeof v) {
      return false;
    }
    std::memcpy(&v, in_.data() + at_, sizeof v);
    at_ += sizeof v;
    return true;
  }
  bool get_string(std::string& s) {
    std::uint32_t n = 0;
    if (!get(n) || in_.size() - at_ < n) {
      return false;
    }
    s.assign(in_.data() + at_, n);
    at_ += n;
    return true;
  }
  bool get_bytes(std::vector<std::uint8_t>& bytes) {
    std::uint64_t n = 0;
    if (!get(n) || in_.size() - at_ < n) {
      return false;
    }
    bytes.assign(in_.data() + at_, in_.data() + at_ + n);
    at_ += static_cast<std::size_t>(n);
    return true;
  }
  //! Reads what put_error wrote after its u8 1; false when the bytes do not hold an Error.
  bool get_error(Error& e) {
    std::uint32_t code = 0;
    if (!get(code) || code > static_cast<std::uint32_t>(ErrorCode::kCancelled) || !get_string(e.message) ||
        !get_string(e.limit)) {
      return false;
    }
    e.code = static_cast<ErrorCode>(code);
    return true;
  }
  //! Whether `count` records of `size` bytes remain.
  bool has(std::uint64_t count, std::size_t size) const { return count <= (in_.size() - at_) / size; }
  bool done() const { return at_ == in_.size(); }

 private:
  const std::vector<char>& in_;
  std::size_t at_{0};
};

}  // namespace ridgeline::terrain::detail
