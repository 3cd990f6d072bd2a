// `ridgeline run SCENE.yaml --out DIR`, `ridgeline demo [--out DIR]` and `ridgeline simulate`: a scene
// through the whole pipeline (terrain -> grid -> plan -> simulation -> run directory -> replay).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/DemoScene.hpp"
#include "cli/Limits.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"

namespace ridgeline::cli {
namespace {

struct RunCliOptions {
  std::string scene;
  std::string out;
  bool quiet{false};
  bool no_render{false};
  bool no_report{false};
  std::vector<std::string> cameras;
  int every{0};
  bool fxaa{false};
  InputLimits limits;
};

void print_summary(const pipeline::Scene& scene, const pipeline::RunOutcome& outcome, const std::string& out) {
  const auto& m = outcome.result.metrics;
  std::printf("scene                  %s\n", scene.name.c_str());
  std::printf("status                 %s (%s)\n", planning::to_string(m.status), m.reason.c_str());
  if (m.time_to_goal_s >= 0.0) {
    std::printf("time_to_goal           %.2f s\n", m.time_to_goal_s);
  }
  std::printf("path_length            %.2f m (3D %.2f m; A* plan %.2f m)\n", m.path_length_m, m.path_length_3d_m,
              outcome.astar_length_m);
  std::printf("min_clearance_static   %.3f m (margin %.2f)\n", m.min_clearance_static_m,
              scene.params.safety.static_margin_m);
  if (std::isfinite(m.min_clearance_moving_m)) {
    std::printf("min_clearance_moving   %.3f m (margin %.2f)\n", m.min_clearance_moving_m,
                scene.params.safety.moving_margin_m);
  }
  if (std::isfinite(outcome.max_slope_deg)) {
    std::printf("max_slope / max_step   %.1f deg / %.3f m along the driven route\n", outcome.max_slope_deg,
                outcome.max_step_m);
  }
  std::printf("replans                %d (local minima %d)\n", m.replans, m.local_minima);
  if (m.margin_violations > 0 && planning::uses_safety_filter(scene.params)) {
    // Whether the safety filter saw them coming (events.json's filter_unsafe_s says how far ahead).
    std::printf("margin_violations      %d (%d unforeseen by the safety filter)\n", m.margin_violations,
                m.unforeseen_violations);
  } else {
    std::printf("margin_violations      %d\n", m.margin_violations);
  }
  std::printf("step_compute           %.2f us mean, %.1f us max over %d steps\n", m.step_compute_us,
              m.step_compute_max_us, m.steps);
  if (outcome.frames > 0) {
    std::printf("frames                 %zu\n", outcome.frames);
  }
  std::printf("run directory          %s\n", out.c_str());
}

int run_scene(pipeline::Scene scene, const RunCliOptions& o, bool render) {
  if (!o.cameras.empty()) {
    scene.render.cameras.clear();
    for (const std::string& c : o.cameras) {
      scene.render.cameras.push_back(render::camera_mode_from_string(c).value());  // checked by --camera
      if (c == "fixed" && !scene.camera) {
        throw CliError(kExitUsage, "--camera fixed needs a `camera: {eye, target}` section in " + scene.path);
      }
    }
  }
  if (o.fxaa) {
    scene.render.fxaa = true;
  }
  if (o.every > 0) {
    scene.render.every = o.every;
  }
  InterruptGuard guard;
  pipeline::RunOptions options;
  options.out_dir = o.out;
  options.render = render && !o.no_render;
  options.report = !o.no_report;
  options.cancel = &InterruptGuard::flag();
  if (!o.quiet) {
    options.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  }
  pipeline::SceneRunner runner(std::move(scene));
  const pipeline::RunOutcome outcome = value_or_exit(runner.run(options));
  if (!o.quiet) {
    print_summary(runner.scene(), outcome, o.out);
  }
  switch (outcome.result.metrics.status) {
    case planning::RunStatus::kReached:
      return kExitOk;
    case planning::RunStatus::kCollision:
      return kExitCheckFailed;
    default:
      return kExitNoPath;
  }
}

void add_common(CLI::App* sub, RunCliOptions& o) {
  sub->add_flag("--quiet", o.quiet, "Print nothing on success");
  sub->add_flag("--no-report", o.no_report, "Do not write report.html");
  add_limit_options(*sub, o.limits, kLimitYamlSize | kLimitObstacles);
}

void add_render_options(CLI::App* sub, RunCliOptions& o) {
  sub->add_flag("--no-render", o.no_render, "Skip the rendered replay (frames/, summary.png)");
  sub->add_option("--camera", o.cameras, "Render these cameras instead of the scene's (top, orbit, chase, fixed)")
      ->check(CLI::IsMember(words(render::camera_mode_names())));
  sub->add_option("--every", o.every, "Render every K-th step (overrides render.every)")->check(CLI::Range(1, 1000000));
  sub->add_flag("--fxaa", o.fxaa, "Anti-alias by edge smoothing instead of multisampling (as render.fxaa: true)");
}

}  // namespace

void register_run(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "run", "Run a scene end to end: terrain -> grid -> plan -> simulation -> run directory and rendered replay");
  sub->add_option("scene", o->scene, "Scene YAML (see docs/running.md, \"Scene files\")")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Run directory to write (created if needed)")->check(non_empty_path())->required();
  add_common(sub, *o);
  add_render_options(sub, *o);
  sub->callback([o, &run] {
    run = [o] { return run_scene(value_or_exit(pipeline::load_scene(o->scene, scene_limits(o->limits))), *o, true); };
  });
}

void register_demo(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RunCliOptions>();
  o->out = "ridgeline-demo";
  CLI::App* sub = app.add_subcommand(
      "demo", "Run the shipped demo scene (generated mountains, three moving obstacles, chase-camera replay)");
  sub->add_option("--out", o->out, "Run directory to write")->check(non_empty_path())->capture_default_str();
  add_common(sub, *o);
  add_render_options(sub, *o);
  sub->callback([o, &run] {
    run = [o] {
      return run_scene(
          value_or_exit(pipeline::parse_scene(demo_scene_yaml(), "demo.yaml (built in)", ".", scene_limits(o->limits))),
          *o, true);
    };
  });
}

void register_simulate(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Run the A*-APF fusion (or APF alone) on a scene in closed loop and write the run directory");
  sub->add_option("scene", o->scene, "Scene YAML (see docs/running.md, \"Scene files\")")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Run directory to write (created if needed)")->check(non_empty_path())->required();
  add_common(sub, *o);
  sub->callback([o, &run] {
    run = [o] { return run_scene(value_or_exit(pipeline::load_scene(o->scene, scene_limits(o->limits))), *o, false); };
  });
}

}  // namespace ridgeline::cli
