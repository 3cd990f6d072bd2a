#include "ridgeline/render/Replay.hpp"

#include <cstdio>
#include <sstream>

#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/render/FrameWriter.hpp"

namespace ridgeline::render {

Expected<ReplayFrames> render_replay_frames(ReplayRenderer& renderer, const run::RunRecord& run,
                                            const CameraParams& camera, const ReplayFramesParams& params,
                                            const std::function<bool(std::size_t, std::size_t)>& keep_going) {
  if (params.every == 0 || params.writers < 0) {
    return Error{ErrorCode::kInvalidArgument, "render every K-th step needs K >= 1 and writers >= 0"};
  }
  if (run.trajectory.size() < renderer.step_count()) {
    return Error{ErrorCode::kInvalidArgument, "the run has fewer trajectory steps than the renderer"};
  }
  const std::size_t total = replay_frame_count(renderer.step_count(), params.every);
  ReplayFrames result;
  std::ostringstream index;
  index << "frame,step,t\n";
  FrameWriter writer(params.writers, 4);
  for (std::size_t step = 0; step < renderer.step_count(); step += params.every) {
    Expected<raster::Image> image = renderer.render_frame(step, camera);
    if (!image) {
      return image.error();
    }
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06zu.png", result.frames);
    if (Status s = writer.submit(std::move(*image), params.dir + name); !s) {
      return s.error();
    }
    index << result.frames << ',' << step << ',' << run.trajectory[step].t_s << '\n';
    ++result.frames;
    if (keep_going && !keep_going(result.frames, total) && result.frames < total) {
      result.stopped = true;
      break;
    }
  }
  if (Status s = writer.finish(); !s) {
    return s.error();
  }
  if (Status s = write_file_atomically(params.dir + "/frames.csv", index.str()); !s) {
    return s.error();
  }
  return result;
}

}  // namespace ridgeline::render
