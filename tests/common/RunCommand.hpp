#pragma once
// Runs commands through the shell for the tests: the ridgeline executable (RIDGELINE_EXE, set by the
// test's CMake target) and GDAL's tools (ogrinfo, gdaltransform).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

namespace ridgeline::test {

struct CommandResult {
  int exit_code{-1};   //!< the exit status, or -1 when the process did not exit (a signal)
  std::string output;  //!< stdout and stderr together
};

//! `sh -c COMMAND` with stdout and stderr read together (COMMAND is shell text, quote it as such).
inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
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

#ifdef RIDGELINE_EXE
//! `ridgeline ARGS 2>&1`; ARGS is shell text, so quote paths that may hold spaces.
inline CommandResult run(const std::string& args) {
  return run_shell(std::string(RIDGELINE_EXE) + " " + args + " 2>&1");
}
#endif

//! Runs a shell command; its stdout and stderr together and its exit status.
inline CommandResult shell(const std::string& cmd) { return run_shell(cmd + " 2>&1"); }

//! An empty directory for the running test: <TempDir>/<prefix><test name>.
inline std::filesystem::path fresh_test_dir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / (prefix + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

#ifdef RIDGELINE_EXE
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
#endif

}  // namespace ridgeline::test
