#pragma once
// Runs the ridgeline executable (RIDGELINE_EXE, set by the test's CMake target) through the
// shell, for the tests of the command line.

#include <sys/wait.h>

#include <array>
#include <cstdio>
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

//! `ridgeline ARGS 2>&1`; ARGS is shell text, so quote paths that may hold spaces.
inline CommandResult run(const std::string& args) { return run_shell(std::string(RIDGELINE_EXE) + " " + args + " 2>&1"); }

}  // namespace ridgeline::test
