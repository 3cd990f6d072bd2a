#include "cli/TerrainProgress.hpp"

#include "cli/Cli.hpp"

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

namespace ridgeline::cli {

grid::ProgressCallback stderr_progress(bool quiet) {
  if (quiet) {
    return [](const char* /*stage*/, double /*fraction*/) { return !InterruptGuard::interrupted(); };
  }
  struct State {
    std::string stage;
    int percent{-1};
    bool tty{isatty(STDERR_FILENO) != 0};
  };
  auto state = std::make_shared<State>();
  return [state](const char* stage, double fraction) {
    const int percent = static_cast<int>(fraction * 100.0);
    if (state->stage != stage) {
      if (state->tty && !state->stage.empty()) {
        std::fputc('\n', stderr);
      }
      state->stage = stage;
      state->percent = -1;
    }
    // On a terminal every percent in place; in a log every 25 %.
    if (percent != state->percent && (state->tty || percent % 25 == 0 || percent == 100)) {
      if (state->tty) {
        std::fprintf(stderr, "\rridgeline: %-10s %3d%%", stage, percent);
        if (percent >= 100) {
          std::fputc('\n', stderr);
          state->stage.clear();
        }
      } else if (percent != state->percent) {
        std::fprintf(stderr, "ridgeline: %s %d%%\n", stage, percent);
      }
      std::fflush(stderr);
      state->percent = percent;
    }
    return !InterruptGuard::interrupted();
  };
}

}  // namespace ridgeline::cli
