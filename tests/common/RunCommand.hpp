#pragma once
// Runs the ridgeline executable (RIDGELINE_EXE, set by the test's CMake target) through the
// shell, for the tests of the command line.

#include <sys/wait.h>

#include <array>
#include <cstddef>
#include <cstdio>
#include <string>

namespace ridgeline::test {

struct CommandResult {
  int exit_code{-1};   //!< the exit status, or -1 when the process did not exit (a signal)
  std::string output;  //!< stdout and stderr together
};

//! Runs shell text `cmd` (which should redirect stderr into stdout) and collects its output.
inline CommandResult run_shell(const std::string& cmd) {
  CommandResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) {
    r.output += buf.data();
  }
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

//! `ridgeline ARGS 2>&1`; ARGS is shell text, so quote paths that may hold spaces.
inline CommandResult run(const std::string& args) {
  return run_shell(std::string(RIDGELINE_EXE) + " " + args + " 2>&1");
}

//! run(args) with the address space limited to `max_bytes` (ulimit -v), for tests that check a
//! command's memory stays bounded: an allocation past it fails instead of taking the machine.
//! Under AddressSanitizer (which reserves terabytes of address space) the limit is left out: its
//! max_allocation_size_mb (scripts/sanitize.sh) catches a huge allocation instead.
inline CommandResult run_limited(const std::string& args, std::size_t max_bytes) {
#if defined(__SANITIZE_ADDRESS__)
  constexpr bool kAsan = true;
#elif defined(__has_feature)
  constexpr bool kAsan = __has_feature(address_sanitizer);
#else
  constexpr bool kAsan = false;
#endif
  if (kAsan) {
    return run(args);
  }
  return run_shell("(ulimit -v " + std::to_string(max_bytes >> 10) + " && exec " + std::string(RIDGELINE_EXE) + " " +
                   args + ") 2>&1");
}

}  // namespace ridgeline::test
