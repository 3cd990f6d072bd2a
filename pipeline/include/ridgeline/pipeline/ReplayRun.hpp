#pragma once

#include <string>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::pipeline {

/**
 * A run directory as run::read_run_record reads it, and, when its run.json has no `camera` (a run
 * written before run.json recorded the scene's camera), the fixed camera of the scene file it names
 * (`camera:` or `render: camera:`), if that file is still there: beside the directory's own path,
 * or relative to the run directory. render parses no scene YAML; `ridgeline render` reads runs
 * through this.
 */
Expected<run::RunRecord> read_run_for_replay(const std::string& directory);

}  // namespace ridgeline::pipeline
