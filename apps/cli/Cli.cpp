#include "cli/Cli.hpp"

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

}  // namespace ridgeline::cli
