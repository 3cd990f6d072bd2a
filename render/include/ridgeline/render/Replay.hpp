#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/render/Camera.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"

namespace ridgeline::render {

//! Where and how often render_replay_frames writes frames.
struct ReplayFramesParams {
  //! The folder (it must exist): frame_000000.png, frame_000001.png, ... and frames.csv.
  std::string dir;
  //! Render every `every`-th trajectory step (>= 1).
  std::size_t every{1};
  //! PNG encoder threads working alongside the renderer (0: encode on the calling thread).
  int writers{1};
};

struct ReplayFrames {
  std::size_t frames{0};  //!< frames written (and listed in frames.csv)
  bool stopped{false};    //!< `keep_going` said stop before the last step
};

//! Frames a replay of `step_count` steps gives when every `every`-th step is rendered.
inline std::size_t replay_frame_count(std::size_t step_count, std::size_t every) {
  return every == 0 ? 0 : (step_count + every - 1) / every;
}

/**
 * The one replay loop of `ridgeline render` and `ridgeline run`: renders steps 0, every, 2 every,
 * ... of the run with `camera`, encodes each frame as PNG on the writer threads while the next is
 * drawn, and writes `frames.csv` (frame, step, t) for the frames written. After each frame
 * `keep_going(done, total)` is asked (when set); false stops the loop, and the frames already
 * submitted are finished and listed, so nothing half-written or unlisted is left. Fails with the
 * first render or write error.
 */
Expected<ReplayFrames> render_replay_frames(
    ReplayRenderer& renderer, const run::RunRecord& run, const CameraParams& camera, const ReplayFramesParams& params,
    const std::function<bool(std::size_t done, std::size_t total)>& keep_going = {});

}  // namespace ridgeline::render
