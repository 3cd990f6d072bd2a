#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridgeline/grid/EnumNames.hpp"
#include "ridgeline/grid/Expected.hpp"

namespace CLI {
class App;
}

namespace ridgeline::cli {

//! The documented exit codes of the `ridgeline` executable (see docs/limits.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitInternalError = 1,  //!< a bug: an unexpected exception
  kExitUsage = 2,          //!< bad command line (unknown option, missing argument, bad value)
  kExitBadInput = 3,       //!< an input file is missing, unreadable, malformed or over a limit
  kExitNoPath = 4,         //!< planning found no path (or the run did not reach its goal)
  kExitCheckFailed = 5,    //!< a check (test suite case, benchmark expectation) failed
  kExitInterrupted = 130,  //!< stopped by SIGINT or SIGTERM
};

//! An expected failure that ends the command with a given exit code; main() prints the message.
class CliError : public std::runtime_error {
 public:
  CliError(int exit_code, const std::string& message) : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

//! The exit code for a library Error (bad input for file problems, usage for bad parameters).
int exit_code_for(const Error& error);
//! Throws the CliError for a library Error; for kLimitExceeded the message ends with the option
//! that raises the limit (see Limits.hpp).
[[noreturn]] void throw_error(const Error& error);
//! Throws CliError for a failed Expected/Status; returns the value otherwise.
template <class T>
T value_or_exit(Expected<T> e) {
  if (!e) {
    throw_error(e.error());
  }
  return std::move(e).value();
}
void check_or_exit(const Status& s);
//! Creates `dir` and its parents if needed; throws CliError (bad input) naming it when that fails
//! or when it exists and is not a directory.
void ensure_directory(const std::string& dir);
//! For a data output option (--json, --junit): `-` means stdout, which from then on carries only
//! that data (the command's own text goes to stderr); returns the path to write, unchanged otherwise.
std::string data_output_path(const std::string& option);
//! The words of an enumeration's table (EnumNames.hpp), for CLI::IsMember.
template <class E>
std::vector<std::string> words(const EnumNames<E>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) {
    out.push_back(entry.first);
  }
  return out;
}

/**
 * For a command line that failed to parse: when a word where a subcommand belongs names none
 * (`ridgeline plna`, `ridgeline bench papr`), the message saying so, with the nearest name
 * ("did you mean 'plan'?", by edit distance, at most 2 edits or a prefix) and the list of names;
 * empty otherwise (CLI11's own message is then the right one).
 */
std::string unknown_subcommand_message(const CLI::App& app, int argc, const char* const* argv);

/**
 * While alive, SIGINT and SIGTERM set a flag instead of ending the process (the previous handlers
 * are restored on destruction), so that a long command can stop between steps, leave no partial
 * output that looks complete, and exit with kExitInterrupted. Guards nest; one per command is usual.
 */
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  //! True once SIGINT or SIGTERM arrived while a guard was alive.
  static bool interrupted();
  //! The flag itself, for library calls that take a cancellation flag.
  static const std::atomic<bool>& flag();
  //! Throws CliError(kExitInterrupted, "<what>: interrupted") when interrupted() is true.
  static void throw_if_interrupted(const std::string& what);

 private:
  struct Saved;  // the previous handlers
  std::unique_ptr<Saved> saved_;
};

//! What a subcommand's parse callback stores: the work to do once parsing has succeeded.
using Runner = std::function<int()>;

// One function per subcommand, each in its own file, adds the subcommand to the app.
void register_plan(CLI::App& app, Runner& run);
void register_movingai(CLI::App& app, Runner& run);
void register_bench(CLI::App& app, Runner& run);
void register_grid(CLI::App& app, Runner& run);
void register_terrain_gen(CLI::App& app, Runner& run);
void register_run(CLI::App& app, Runner& run);
void register_demo(CLI::App& app, Runner& run);
void register_simulate(CLI::App& app, Runner& run);
void register_check(CLI::App& app, Runner& run);
void register_render(CLI::App& app, Runner& run);
void register_report(CLI::App& app, Runner& run);

}  // namespace ridgeline::cli
