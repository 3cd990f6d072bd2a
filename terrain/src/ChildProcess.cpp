#include "ChildProcess.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>

#include "ridgeline/grid/Deadline.hpp"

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
constexpr int kExitUnknownWork = 6;
// The helper's reply goes to this descriptor (stdout and stderr stay the caller's).
constexpr int kReplyFd = 3;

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

// Whether the calling thread is its process's only thread (num_threads, field 20 of
// /proc/self/stat); false when that cannot be read.
bool single_threaded() {
  std::ifstream in("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t paren = stat.rfind(')');
  if (paren == std::string::npos) {
    return false;
  }
  std::istringstream fields(stat.substr(paren + 1));
  std::string field;
  for (int k = 3; k <= 20 && fields >> field; ++k) {
    if (k == 20) {
      return field == "1";
    }
  }
  return false;
}

// The child's side, after its descriptors are closed: signals, limits, the work, the reply to
// `reply_fd`, _exit. Nothing may unwind out of here: in a forked child the frames above are the
// parent's, copied.
[[noreturn]] void child_body(int reply_fd, std::size_t extra_address_space_bytes,
                             const std::function<void(std::vector<char>& out)>& work) {
  ::signal(SIGPIPE, SIG_DFL);
  ::signal(SIGINT, SIG_IGN);  // the parent decides; it kills the child on cancellation
  ::signal(SIGTERM, SIG_DFL);
  limit_address_space(extra_address_space_bytes);
  try {
    std::vector<char> out;
    work(out);
    _exit(write_all(reply_fd, out.data(), out.size()) ? 0 : kExitWriteFailed);
  } catch (const std::bad_alloc&) {
    _exit(kExitOutOfMemory);
  } catch (...) {
    _exit(kExitException);
  }
}

// Starts the helper with its reply descriptor (kReplyFd) on the write end `write_fd`; -1 and
// `err` on failure.
pid_t spawn_helper(const std::string& exe, const std::vector<std::string>& args, std::size_t extra_address_space_bytes,
                   int write_fd, int& err) {
  std::vector<std::string> words{exe, std::to_string(extra_address_space_bytes)};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) {
    argv.push_back(w.data());
  }
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  ::posix_spawn_file_actions_init(&actions);
  ::posix_spawnattr_init(&attr);
  // dup2 onto itself would keep close-on-exec, so the write end is moved off kReplyFd first.
  int fd = write_fd;
  if (fd == kReplyFd) {
    fd = ::fcntl(write_fd, F_DUPFD_CLOEXEC, kReplyFd + 1);
  }
  sigset_t none;
  sigset_t defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  sigaddset(&defaults, SIGTERM);
  ::posix_spawnattr_setsigmask(&attr, &none);
  ::posix_spawnattr_setsigdefault(&attr, &defaults);
  ::posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  err = fd < 0 ? errno : ::posix_spawn_file_actions_adddup2(&actions, fd, kReplyFd);
  if (err == 0) {
    err = ::posix_spawn(&pid, exe.c_str(), &actions, &attr, argv.data(), environ);
  }
  if (fd != write_fd && fd >= 0) {
    ::close(fd);
  }
  ::posix_spawn_file_actions_destroy(&actions);
  ::posix_spawnattr_destroy(&attr);
  return err == 0 ? pid : -1;
}

}  // namespace

ChildStart choose_child_start() {
  const char* forced = std::getenv("RIDGELINE_IMPORT_CHILD");
  if (forced != nullptr && std::strcmp(forced, "fork") == 0) {
    return ChildStart::kFork;
  }
  if (forced != nullptr && std::strcmp(forced, "helper") == 0) {
    return ChildStart::kHelper;
  }
  if (import_helper_path().empty()) {
    return ChildStart::kFork;
  }
  return single_threaded() ? ChildStart::kFork : ChildStart::kHelper;
}

const std::string& import_helper_path() {
  static const std::string path = [] {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&import_helper_path), &info) == 0 || info.dli_fname == nullptr) {
      return std::string();
    }
    std::string dir = info.dli_fname;
    const std::size_t slash = dir.rfind('/');
    dir = slash == std::string::npos ? std::string(".") : dir.substr(0, slash);
    for (const std::string& candidate :
         {dir + "/ridgeline-import", dir + "/" + RIDGELINE_HELPER_FROM_LIBDIR + "/ridgeline-import"}) {
      if (::access(candidate.c_str(), X_OK) == 0) {
        return candidate;
      }
    }
    return std::string();
  }();
  return path;
}

int import_helper_main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "ridgeline-import: the ridgeline library's import helper, not a command to run by hand\n");
    return 2;
  }
  close_other_descriptors(kReplyFd);
  char* end = nullptr;
  const unsigned long long extra = std::strtoull(argv[1], &end, 10);
  const std::vector<std::string> args(argv + 2, argv + argc);
  child_body(kReplyFd, static_cast<std::size_t>(extra), [&args](std::vector<char>& out) {
    if (!run_helper_work(args, out)) {
      _exit(kExitUnknownWork);
    }
  });
}

Expected<std::vector<char>> run_in_child(const std::string& path, const std::string& what, const ChildLimits& limits,
                                         const grid::ProgressCallback& progress, const char* stage,
                                         const std::function<void(std::vector<char>& out)>& work,
                                         const std::vector<std::string>& helper_args) {
  int fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return Error{ErrorCode::kIo, path + ": cannot start the " + what + " process: " + std::strerror(errno)};
  }
  const bool helper = !helper_args.empty() && choose_child_start() == ChildStart::kHelper;
  if (helper && import_helper_path().empty()) {
    ::close(fds[0]);
    ::close(fds[1]);
    return Error{ErrorCode::kIo, path + ": cannot start the " + what +
                                     " process: RIDGELINE_IMPORT_CHILD=helper, but the import helper "
                                     "ridgeline-import is neither beside the ridgeline_terrain library nor in "
                                     "its ../libexec/ridgeline/"};
  }
  int spawn_error = 0;
  const pid_t pid =
      helper ? spawn_helper(import_helper_path(), helper_args, limits.extra_address_space_bytes, fds[1], spawn_error)
             : ::fork();
  if (pid < 0) {
    const int start_error = helper ? spawn_error : errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return Error{ErrorCode::kIo, path + ": cannot start the " + what + " process: " + std::strerror(start_error)};
  }
  if (pid == 0) {
    // The forked child: only async-signal-safe calls until `work`.
    close_other_descriptors(fds[1]);
#if defined(RIDGELINE_CHILD_ASAN)
    // A crash here is reported to the parent as an Error; under libFuzzer the inherited death
    // callback would otherwise also save the input as if the parent had crashed.
    __sanitizer_set_death_callback(nullptr);
#endif
    child_body(fds[1], limits.extra_address_space_bytes, work);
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
