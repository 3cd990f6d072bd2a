#include "cli/Cli.hpp"

#include "cli/Limits.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"

#include <fcntl.h>
#include <unistd.h>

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

std::vector<std::string> camera_names() {
  std::vector<std::string> names;
  for (render::CameraMode mode : render::kCameraModes) {
    names.emplace_back(render::to_string(mode));
  }
  return names;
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

}  // namespace ridgeline::cli
