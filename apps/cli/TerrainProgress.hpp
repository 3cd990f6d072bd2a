#pragma once

#include "ridgeline/terrain/Progress.hpp"

namespace ridgeline::cli {

//! A progress callback that prints "stage NN%" lines on stderr (in place on a terminal), unless
//! `quiet`.
terrain::ProgressCallback stderr_progress(bool quiet);

}  // namespace ridgeline::cli
