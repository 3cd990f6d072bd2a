#include "cli/Cli.hpp"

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

void check_or_exit(const Status& s) {
  if (!s) {
    throw CliError(exit_code_for(s.error()), s.error().message);
  }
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
