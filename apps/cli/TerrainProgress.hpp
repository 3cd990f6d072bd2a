#pragma once

#include "ridgeline/grid/Progress.hpp"

namespace ridgeline::cli {

//! A progress callback that prints "stage NN%" lines on stderr (in place on a terminal), unless
//! `quiet`. It returns false (cancel) once InterruptGuard::interrupted(), so that a pipeline run
//! under an InterruptGuard stops with ErrorCode::kCancelled on SIGINT/SIGTERM.
grid::ProgressCallback stderr_progress(bool quiet);

}  // namespace ridgeline::cli
