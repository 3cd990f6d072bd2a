// Replay rendering speed: a 300-frame replay of a 512x512 terrain at 1280x720, PNG writing
// included, against peers in the same run: the full-resolution terrain mesh (no level of detail)
// and writing each PNG on the rendering thread (no pipeline); anti-aliased by 4x MSAA, by nothing
// and by the FXAA-like post pass.
//
//   bench_render [--frames N] [--cells N] [--cameras top,orbit,chase] [--keep DIR]
//
// --keep DIR keeps the run and, to compare the images of the rows, the middle frame of each row as
// DIR/<camera>_<row>.png (row: full, lod_inline, lod, lod_no_msaa, lod_fxaa).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/SyntheticRun.hpp"
#include "ridgeline/pipeline/VehicleModel.hpp"
#include "ridgeline/render/FrameWriter.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace rr = ridgeline::render;
namespace run = ridgeline::run;

namespace {

struct Case {
  rr::CameraMode camera;
  bool lod;
  bool pipeline;
  int msaa{4};
  bool fxaa{false};
};

struct Result {
  double fps{0.0};
  std::size_t triangles{0};
  double render_ms{0.0};  //!< rendering thread time per frame, waiting for the writer included
};

Result run_case(const run::RunRecord& run, const Case& c, int frames, const std::string& out_dir,
                const std::string& keep_middle) {
  rr::RenderParams params;
  params.level_of_detail = c.lod;
  params.msaa_samples = c.msaa;
  params.fxaa = c.fxaa;
  // The rover `ridgeline render` draws by default.
  static const auto model = ridgeline::pipeline::load_vehicle_model("");
  if (!model) {
    std::fprintf(stderr, "bench_render: %s\n", model.error().message.c_str());
    std::exit(1);
  }
  params.vehicle_model = *model;
  auto renderer = rr::ReplayRenderer::create(run, params);
  if (!renderer) {
    std::fprintf(stderr, "bench_render: %s\n", renderer.error().message.c_str());
    std::exit(1);
  }
  rr::CameraParams cam;
  cam.mode = c.camera;
  std::filesystem::remove_all(out_dir);
  std::filesystem::create_directories(out_dir);
  Result result;
  result.triangles = (*renderer)->terrain_triangle_count();
  (void)(*renderer)->render_frame(0, cam);  // compiles the shaders (llvmpipe JIT): not part of a replay's rate
  const auto start = std::chrono::steady_clock::now();
  {
    rr::FrameWriter writer(c.pipeline ? 1 : 0, 4);
    const std::size_t steps = (*renderer)->step_count();
    for (int i = 0; i < frames; ++i) {
      ridgeline::Expected<ridgeline::raster::Image> image = (*renderer)->render_frame(i % steps, cam);
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%06d.png", i);
      if (!image || !writer.submit(std::move(*image), out_dir + name)) {
        std::fprintf(stderr, "bench_render: frame %d failed\n", i);
        std::exit(1);
      }
    }
    if (!writer.finish()) {
      std::fprintf(stderr, "bench_render: a frame could not be written\n");
      std::exit(1);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!keep_middle.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.png", frames / 2);
    std::filesystem::copy_file(out_dir + name, keep_middle, std::filesystem::copy_options::overwrite_existing);
  }
  result.fps = frames / seconds;
  result.render_ms = 1000.0 * seconds / frames;
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  int cells = 512;
  std::string cameras = "top,orbit,chase";
  std::string keep;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--frames") {
      frames = std::atoi(argv[i + 1]);
    } else if (flag == "--cells") {
      cells = std::atoi(argv[i + 1]);
    } else if (flag == "--cameras") {
      cameras = argv[i + 1];
    } else if (flag == "--keep") {
      keep = argv[i + 1];
    }
  }
  const std::string base =
      keep.empty() ? (std::filesystem::temp_directory_path() / "ridgeline_bench_render").string() : keep;
  ridgeline::testing::SyntheticRunSpec spec;
  spec.cells = cells;
  spec.steps = frames;
  spec.relief_m = 0.12 * cells;
  ridgeline::testing::write_synthetic_run(base + "/run", spec);
  const auto run = run::read_run_record(base + "/run");
  if (!run) {
    std::fprintf(stderr, "bench_render: %s\n", run.error().message.c_str());
    return 1;
  }
  std::string load = "?";
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    char buffer[64] = {};
    if (std::fgets(buffer, sizeof buffer, f) != nullptr) {
      load = std::string(buffer).substr(0, std::string(buffer).find(' '));
    }
    std::fclose(f);
  }
  std::printf("replay of %d frames, %dx%d terrain, 1280x720, 4x MSAA unless said, PNG writing included\n", frames,
              cells, cells);
  std::printf("%u hardware threads, load average %s at the start (other work on the machine slows every row)\n\n",
              std::thread::hardware_concurrency(), load.c_str());
  std::printf("%-7s %-12s %10s %-10s %8s %10s %9s\n", "camera", "mesh", "triangles", "png", "fps", "ms/frame",
              "vs peer");
  std::stringstream list(cameras);
  std::string name;
  bool below_target = false;
  while (std::getline(list, name, ',')) {
    rr::CameraMode mode = rr::CameraMode::kTop;
    if (name == "orbit") {
      mode = rr::CameraMode::kOrbit;
    } else if (name == "chase") {
      mode = rr::CameraMode::kChase;
    } else if (name != "top") {
      std::fprintf(stderr, "bench_render: unknown camera '%s'\n", name.c_str());
      return 2;
    }
    const auto measure = [&](const Case& c, const char* row) {
      return run_case(*run, c, frames, base + "/frames", keep.empty() ? "" : base + "/" + name + "_" + row + ".png");
    };
    const Result peer = measure({mode, false, true}, "full");
    const Result sequential = measure({mode, true, false}, "lod_inline");
    const Result best = measure({mode, true, true}, "lod");
    const Result no_msaa = measure({mode, true, true, 1}, "lod_no_msaa");
    const Result fxaa = measure({mode, true, true, 1, true}, "lod_fxaa");
    const auto row = [&](const char* mesh, const char* png, const Result& r) {
      std::printf("%-7s %-12s %10zu %-10s %8.1f %10.1f %8.2fx\n", name.c_str(), mesh, r.triangles, png, r.fps,
                  r.render_ms, r.fps / peer.fps);
    };
    row("full", "pipelined", peer);
    row("LOD", "inline", sequential);
    row("LOD", "pipelined", best);
    row("LOD no MSAA", "pipelined", no_msaa);
    row("LOD FXAA", "pipelined", fxaa);
    below_target = below_target || std::max(best.fps, fxaa.fps) < 30.0;
  }
  std::printf("\ntarget: >= 30 fps anti-aliased (LOD, pipeline, 4x MSAA or FXAA): %s\n",
              below_target ? "NOT MET for some camera" : "met");
  if (keep.empty()) {
    std::filesystem::remove_all(base);
  }
  return 0;
}
