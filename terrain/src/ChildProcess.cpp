#include "ChildProcess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>

#include "ridgeline/terrain/Deadline.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RIDGELINE_CHILD_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RIDGELINE_CHILD_ASAN 1
#endif
#if defined(RIDGELINE_CHILD_ASAN)
#include <sanitizer/common_interface_defs.h>
#endif

namespace ridgeline::terrain::detail {
namespace {

constexpr int kExitWriteFailed = 3;
constexpr int kExitOutOfMemory = 4;
constexpr int kExitException = 5;

// Closes every descriptor from 3 up except `keep`, so that the child holds no write end of
// another thread's pipe (which would keep that reader from seeing its end of file).
void close_other_descriptors(int keep) {
  const auto k = static_cast<unsigned>(keep);
  if ((k <= 3 || ::close_range(3, k - 1, 0) == 0) && ::close_range(k + 1, ~0U, 0) == 0) {
    return;
  }
  const long max_fd = ::sysconf(_SC_OPEN_MAX);  // close_range needs Linux 5.9
  const int limit = max_fd > 0 && max_fd < 65536 ? static_cast<int>(max_fd) : 65536;
  for (int fd = 3; fd < limit; ++fd) {
    if (fd != keep) {
      ::close(fd);
    }
  }
}

// The limit is what the child inherits plus `extra_bytes`, so it also holds under ASan, whose
// terabytes of shadow and allocator space are mapped before main(): there it bounds the large
// allocations (each a new mapping), which is what malformed files ask for.
void limit_address_space(std::size_t extra_bytes) {
  long pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld", &pages) != 1) {
      pages = 0;
    }
    std::fclose(f);
  }
  if (pages > 0) {
    const auto inherited = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE));
    rlimit limit{};
    limit.rlim_cur = inherited + static_cast<rlim_t>(extra_bytes);
    limit.rlim_max = limit.rlim_cur;
    ::setrlimit(RLIMIT_AS, &limit);
  }
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// Kills and reaps the child; returns its wait status.
int reap(pid_t pid, bool kill_first) {
  if (kill_first) {
    ::kill(pid, SIGKILL);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

Expected<std::vector<char>> run_in_child(const std::string& path, const std::string& what, const ChildLimits& limits,
                                         const ProgressCallback& progress, const char* stage,
                                         const std::function<void(std::vector<char>& out)>& work) {
  int fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return Error{ErrorCode::kIo, path + ": cannot start the " + what + " process: " + std::strerror(errno)};
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return Error{ErrorCode::kIo, path + ": cannot start the " + what + " process: " + std::strerror(err)};
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until `work`, and _exit at the end.
    close_other_descriptors(fds[1]);
#if defined(RIDGELINE_CHILD_ASAN)
    // A crash here is reported to the parent as an Error; under libFuzzer the inherited death
    // callback would otherwise also save the input as if the parent had crashed.
    __sanitizer_set_death_callback(nullptr);
#endif
    ::signal(SIGPIPE, SIG_DFL);
    ::signal(SIGINT, SIG_IGN);  // the parent decides; it kills the child on cancellation
    ::signal(SIGTERM, SIG_DFL);
    limit_address_space(limits.extra_address_space_bytes);
    // Nothing may unwind out of here: the caller's frames above are the parent's, copied.
    try {
      std::vector<char> out;
      work(out);
      _exit(write_all(fds[1], out.data(), out.size()) ? 0 : kExitWriteFailed);
    } catch (const std::bad_alloc&) {
      _exit(kExitOutOfMemory);
    } catch (...) {
      _exit(kExitException);
    }
  }
  ::close(fds[1]);

  using Clock = std::chrono::steady_clock;
  const auto deadline = deadline_after(Clock::now(), limits.timeout_s);
  auto next_progress = Clock::now() + std::chrono::milliseconds(250);
  std::vector<char> reply;
  char buffer[65536];
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    const auto left_ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    const int ready = ::poll(&p, 1, static_cast<int>(std::clamp<long long>(left_ms + 1, 1, 250)));
    if (ready > 0) {
      const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
      if (n == 0) {
        break;  // the child closed its end: it has exited or is exiting
      }
      if (n > 0) {
        reply.insert(reply.end(), buffer, buffer + n);
      } else if (errno != EINTR && errno != EAGAIN) {
        const int err = errno;
        ::close(fds[0]);
        reap(pid, true);
        return Error{ErrorCode::kIo, path + ": cannot read the " + what + " process's reply: " + std::strerror(err)};
      }
    } else if (ready < 0 && errno != EINTR) {
      const int err = errno;
      ::close(fds[0]);
      reap(pid, true);
      return Error{ErrorCode::kIo, path + ": cannot wait for the " + what + " process: " + std::strerror(err)};
    }
    // The callback about four times a second, the deadline at every wake-up (so that a child
    // that keeps writing is stopped at the deadline too).
    const auto now = Clock::now();
    if (progress && now >= next_progress) {
      next_progress = now + std::chrono::milliseconds(250);
      if (!progress(stage, 0.0)) {
        ::close(fds[0]);
        reap(pid, true);
        return Error{ErrorCode::kCancelled, path + ": cancelled"};
      }
    }
    if (now > deadline) {
      ::close(fds[0]);
      reap(pid, true);
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%g", limits.timeout_s);
      return Error{ErrorCode::kLimitExceeded,
                   path + ": " + what + " did not finish within " + seconds + " s (the file may be malformed)",
                   "import_timeout_s"};
    }
  }
  ::close(fds[0]);
  const int status = reap(pid, false);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    std::string why = sig == SIGKILL || sig == SIGSEGV ? " (the file is malformed, or the import ran out of memory)"
                                                       : " (the file is malformed)";
    return Error{ErrorCode::kParse, path + ": " + what + " crashed on this file: signal " + std::to_string(sig) + " (" +
                                        (name != nullptr ? name : "unknown") + ")" + why};
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == kExitOutOfMemory) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": " + what + " ran out of memory on this file (it may be malformed, or too large)", "memory"};
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return Error{ErrorCode::kParse, path + ": " + what + " failed on this file (its process exited with status " +
                                        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")"};
  }
  return reply;
}

}  // namespace ridgeline::terrain::detail
