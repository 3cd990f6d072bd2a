#include "cli/Cli.hpp"

#include "cli/Limits.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"

#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace ridgeline::cli {

int exit_code_for(const Error& error) {
  switch (error.code) {
    case ErrorCode::kInvalidArgument:
      return kExitUsage;
    case ErrorCode::kCancelled:
      return kExitInterrupted;
    case ErrorCode::kIo:
    case ErrorCode::kParse:
    case ErrorCode::kLimitExceeded:
    case ErrorCode::kUnsupported:
      return kExitBadInput;
  }
  return kExitInternalError;
}

void throw_error(const Error& error) {
  std::string message = error.message;
  if (error.code == ErrorCode::kLimitExceeded) {
    const std::string option = option_for_limit(error.limit);
    if (!option.empty()) {
      message += " (raise it with " + option + ")";
    }
  }
  throw CliError(exit_code_for(error), message);
}

void check_or_exit(const Status& s) {
  if (!s) {
    throw_error(s.error());
  }
}

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt_signal(int /*signal*/) { g_interrupted.store(true); }
}  // namespace

struct InterruptGuard::Saved {
  struct sigaction int_action {};
  struct sigaction term_action {};
};

InterruptGuard::InterruptGuard() : saved_(std::make_unique<Saved>()) {
  g_interrupted.store(false);
  struct sigaction action {};
  action.sa_handler = on_interrupt_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &saved_->int_action);
  ::sigaction(SIGTERM, &action, &saved_->term_action);
}

InterruptGuard::~InterruptGuard() {
  ::sigaction(SIGINT, &saved_->int_action, nullptr);
  ::sigaction(SIGTERM, &saved_->term_action, nullptr);
}

bool InterruptGuard::interrupted() { return g_interrupted.load(); }
const std::atomic<bool>& InterruptGuard::flag() { return g_interrupted; }
void InterruptGuard::throw_if_interrupted(const std::string& what) {
  if (interrupted()) {
    throw CliError(kExitInterrupted, what + ": interrupted");
  }
}

std::string data_output_path(const std::string& option) {
  if (option != "-") {
    return option;
  }
  static const int data_fd = [] {
    std::fflush(stdout);
    const int fd = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
    if (fd < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
      throw CliError(kExitInternalError, std::string("cannot set stdout aside for `-`: ") + std::strerror(errno));
    }
    return fd;
  }();
  return "/proc/self/fd/" + std::to_string(data_fd);  // written in place (see AtomicFile)
}

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw CliError(kExitBadInput, dir + ": cannot create the output directory" +
                                      (ec ? ": " + ec.message() : std::string(": not a directory")));
  }
}

namespace {
// Levenshtein distance between two short words.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) {
    row[j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string unknown_subcommand_message(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* level = &app;
  std::string path = "ridgeline";  // get_name() is argv[0] after parsing
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    const auto subcommands = level->get_subcommands([](const CLI::App*) { return true; });
    if (subcommands.empty() || word.empty() || word[0] == '-') {
      return {};
    }
    const CLI::App* next = nullptr;
    std::string names;
    std::string nearest;
    std::size_t nearest_distance = 3;  // suggest only within 2 edits, or a prefix
    for (const CLI::App* sub : subcommands) {
      const std::string& name = sub->get_name();
      if (name == word) {
        next = sub;
        break;
      }
      names += (names.empty() ? "" : ", ") + name;
      const std::size_t d = name.rfind(word, 0) == 0 ? 1 : edit_distance(word, name);
      if (d < nearest_distance) {
        nearest_distance = d;
        nearest = name;
      }
    }
    if (next == nullptr) {
      std::string message = "'" + word + "' is not a " + path + " command";
      if (!nearest.empty()) {
        message += "; did you mean '" + nearest + "'?";
      }
      return message + "\nCommands: " + names;
    }
    level = next;
    path += " " + next->get_name();
  }
  return {};
}

}  // namespace ridgeline::cli
