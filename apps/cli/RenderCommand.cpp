// `ridgeline render`: PNG frames, a summary image and optionally a video of a saved run.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/Limits.hpp"
#include "ridgeline/pipeline/ReplayRun.hpp"
#include "ridgeline/pipeline/VehicleModel.hpp"
#include "ridgeline/render/Replay.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::cli {
namespace {

struct RenderOptions {
  InputLimits limits;
  std::string run_dir;
  std::string out_dir;
  std::string camera{"top"};
  std::string layer{"elevation"};
  std::string colormap{"viridis"};
  int width{1280};
  int height{720};
  int every{1};
  int msaa{4};
  bool fxaa{false};
  double z_scale{1.0};
  double trail_s{3.0};
  double orbit_turns{0.25};
  std::string model;
  std::string eye;
  std::string target;
  double fov_deg{50.0};
  bool no_overlay{false};
  bool full_mesh{false};
  bool no_summary{false};
  bool video{false};
  std::string video_format{"mp4"};
  double fps{0.0};
  int writers{1};
};

Eigen::Vector3d parse_triple(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  Eigen::Vector3d v;
  char c1 = 0;
  char c2 = 0;
  std::string rest;
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || (in >> rest) || !v.allFinite()) {
    throw CliError(kExitUsage, what + ": expected X,Y,Z (three numbers separated by commas), got '" + text + "'");
  }
  return v;
}

// The full path of `program` when it is an executable on PATH, else empty.
std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) {
    return {};
  }
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return {};
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

void progress(std::size_t done, std::size_t total, double seconds, bool tty) {
  const int width = 30;
  const int filled = total > 0 ? static_cast<int>(width * done / total) : width;
  const double fps = seconds > 0.0 ? done / seconds : 0.0;
  if (tty) {
    std::fprintf(stderr, "\rrender [%s%s] %zu/%zu frames  %.1f fps", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total, fps);
  } else if (done == total || (total >= 10 && done % (total / 10) == 0)) {
    std::fprintf(stderr, "render: %zu/%zu frames, %.1f fps\n", done, total, fps);
  }
}

int run_render(const RenderOptions& o) {
  render::RenderParams params;
  params.width_px = o.width;
  params.height_px = o.height;
  params.msaa_samples = o.msaa;
  params.fxaa = o.fxaa;
  params.z_scale = o.z_scale;
  params.trail_s = o.trail_s;
  params.overlay = !o.no_overlay;
  params.level_of_detail = !o.full_mesh;
  params.layer = render::color_layer_names().at(o.layer);      // checked by --layer
  params.colormap = render::color_map_names().at(o.colormap);  // checked by --colormap

  render::CameraParams camera;
  camera.mode = render::camera_mode_from_string(o.camera).value();  // checked by --camera
  camera.fov_deg = o.fov_deg;
  camera.orbit_revolutions = o.orbit_turns;
  if (!o.eye.empty() || !o.target.empty()) {
    if (o.eye.empty() || o.target.empty()) {
      throw CliError(kExitUsage, "--eye and --target go together");
    }
    run::CameraPose pose;
    pose.eye_m = parse_triple(o.eye, "--eye");
    pose.target_m = parse_triple(o.target, "--target");
    pose.fov_deg = o.fov_deg;
    camera.fixed = pose;
  }

  const run::RunRecord run = value_or_exit(pipeline::read_run_for_replay(o.run_dir));
  if (camera.mode == render::CameraMode::kFixed && !camera.fixed && !run.fixed_camera) {
    throw CliError(kExitUsage,
                   "--camera fixed needs --eye X,Y,Z --target X,Y,Z, or a camera: {eye, target} in the "
                   "run's scene file");
  }
  params.vehicle_model = value_or_exit(pipeline::load_vehicle_model(o.model));
  ensure_directory(o.out_dir);
  std::unique_ptr<render::ReplayRenderer> renderer = value_or_exit(render::ReplayRenderer::create(run, params));

  InterruptGuard interrupt_guard;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const std::size_t every = static_cast<std::size_t>(o.every);
  const std::size_t total = render::replay_frame_count(renderer->step_count(), every);
  if (total > o.limits.max_frames) {
    throw CliError(kExitBadInput, o.run_dir + ": " + std::to_string(total) + " frames exceed the limit of " +
                                      std::to_string(o.limits.max_frames) +
                                      " (raise it with --max-frames, or render every K-th step with --every)");
  }
  std::fprintf(stderr, "render: %zu of %zu steps, %dx%d, camera %s, layer %s, terrain %zu triangles (stride %d)\n",
               total, renderer->step_count(), o.width, o.height, o.camera.c_str(), o.layer.c_str(),
               renderer->terrain_triangle_count(), renderer->terrain_lod_stride());
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  render::ReplayFramesParams frames_params;
  frames_params.dir = o.out_dir;
  frames_params.every = every;
  frames_params.writers = o.writers;
  const std::size_t done = value_or_exit(render::render_replay_frames(*renderer, run, camera, frames_params,
                                                                      [&](std::size_t frames, std::size_t all) {
                                                                        progress(frames, all, elapsed_s(), tty);
                                                                        return !InterruptGuard::interrupted();
                                                                      }))
                               .frames;
  const double seconds = elapsed_s();
  if (tty) {
    std::fprintf(stderr, "\n");
  }
  if (InterruptGuard::interrupted()) {
    std::fprintf(stderr, "render: interrupted after %zu frames\n", done);
    return kExitInterrupted;
  }
  std::printf("frames      %zu in %s/frame_%06d.png ...\n", done, o.out_dir.c_str(), 0);
  std::printf("speed       %.1f frames/s (%.2f s, PNG writing included)\n", seconds > 0 ? done / seconds : 0.0,
              seconds);
  if (!o.no_summary) {
    render::CameraParams top;
    top.mode = render::CameraMode::kTop;
    const raster::Image summary = value_or_exit(renderer->render_summary(top));
    check_or_exit(raster::write_png(o.out_dir + "/summary.png", summary));
    std::printf("summary     %s/summary.png\n", o.out_dir.c_str());
  }
  if (o.video) {
    const std::string ffmpeg = find_on_path("ffmpeg");
    const double fps = o.fps > 0.0 ? o.fps : std::max(1.0, 1.0 / (std::max(run.dt_s, 1e-3) * o.every));
    const std::string input = shell_quote(o.out_dir + "/frame_%06d.png");
    const std::string output = o.out_dir + "/replay." + o.video_format;
    std::string command = "-y -loglevel error -framerate " + std::to_string(fps) + " -i " + input;
    if (o.video_format == "gif") {
      command += " -vf 'scale=trunc(iw/2):-1:flags=lanczos,split[a][b];[a]palettegen[p];[b][p]paletteuse' ";
    } else {
      command += " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p ";
    }
    command += shell_quote(output);
    if (ffmpeg.empty()) {
      std::fprintf(stderr,
                   "render: --video: ffmpeg is not on PATH, so no video was made; the PNG frames are complete.\n"
                   "        Install it (Debian: apt-get install ffmpeg) and run:\n        ffmpeg %s\n",
                   command.c_str());
    } else if (std::system((shell_quote(ffmpeg) + " " + command).c_str()) != 0) {
      throw CliError(kExitInternalError, "ffmpeg failed to make " + output);
    } else {
      std::printf("video       %s\n", output.c_str());
    }
  }
  return kExitOk;
}

}  // namespace

void register_render(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "Render a saved run (ridgeline simulate --out DIR) to PNG frames");
  sub->add_option("run_dir", o->run_dir, "Run directory (run.json, trajectory.csv, plan.json, grid/cost.asc, ...)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", o->out_dir, "Directory for frame_000000.png ..., summary.png and the video")
      ->check(non_empty_path())
      ->required();
  sub->add_option("--camera", o->camera, "top (orthographic, north up), orbit, chase, or fixed")
      ->check(CLI::IsMember(words(render::camera_mode_names())));
  sub->add_option("--width", o->width, "Image width [px]")->check(CLI::Range(16, 8192));
  sub->add_option("--height", o->height, "Image height [px]")->check(CLI::Range(16, 8192));
  sub->add_option("--every", o->every, "Render every K-th trajectory step")->check(CLI::Range(1, 1000000));
  sub->add_option("--layer", o->layer,
                  "Terrain colouring: elevation, slope, cost or class (traversable/lethal/unknown)")
      ->check(CLI::IsMember(words(render::color_layer_names())));
  sub->add_option("--colormap", o->colormap, "viridis or cividis")
      ->check(CLI::IsMember(words(render::color_map_names())));
  sub->add_option("--msaa", o->msaa, "Anti-aliasing samples: 1 (off), 2 or 4")->check(CLI::IsMember({1, 2, 4}));
  sub->add_flag("--fxaa", o->fxaa,
                "Anti-alias by smoothing edges (FXAA-like) instead of --msaa: as smooth, ~2x faster");
  sub->add_option("--z-scale", o->z_scale, "Vertical exaggeration of the terrain")
      ->check(finite_number(NumberRange::kPositive));
  sub->add_option("--trail", o->trail_s, "Length of the moving obstacles' trails [s]")
      ->check(finite_number(NumberRange::kNonNegative));
  sub->add_option("--orbit-turns", o->orbit_turns, "Turns of the orbit camera over the replay")->check(finite_number());
  sub->add_option("--model", o->model, "Vehicle model (OBJ, glTF, ...; default data/models/rover.obj)");
  sub->add_option("--eye", o->eye, "Fixed camera position X,Y,Z [m, map frame]");
  sub->add_option("--target", o->target, "Fixed camera target X,Y,Z [m, map frame]");
  sub->add_option("--fov", o->fov_deg, "Vertical field of view of the perspective cameras [deg]")
      ->check(finite_number())
      ->check(CLI::Range(5.0, 150.0));
  sub->add_flag("--no-overlay", o->no_overlay, "No text overlay or legend");
  sub->add_flag("--full-mesh", o->full_mesh, "Draw the full-resolution terrain mesh (no level of detail)");
  sub->add_flag("--no-summary", o->no_summary, "Do not write summary.png");
  sub->add_flag("--video", o->video, "Also make a video from the frames with ffmpeg (when it is on PATH)");
  sub->add_option("--video-format", o->video_format, "mp4 or gif")->check(CLI::IsMember({"mp4", "gif"}));
  sub->add_option("--fps", o->fps, "Video frame rate (default: real time, 1 / (dt * every))")
      ->check(finite_number(NumberRange::kPositive));
  add_limit_options(*sub, o->limits, kLimitFrames);
  sub->add_option("--writers", o->writers, "PNG encoder threads working alongside the renderer")
      ->check(CLI::Range(1, 16));
  sub->callback([o, &run] { run = [o] { return run_render(*o); }; });
}

}  // namespace ridgeline::cli
