// ridgeline: plan routes for ground vehicles across terrain, and render what happened.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "cli/Cli.hpp"

namespace rc = ridgeline::cli;

int main(int argc, char** argv) {
  CLI::App app{"ridgeline: route planning for ground vehicles over mountainous terrain"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ridgeline 0.1.0");
  rc::Runner run;
  rc::register_plan(app, run);
  rc::register_movingai(app, run);
  rc::register_bench(app, run);
  rc::register_grid(app, run);
  rc::register_terrain_gen(app, run);
  rc::register_run(app, run);
  rc::register_demo(app, run);
  rc::register_simulate(app, run);
  rc::register_check(app, run);
  rc::register_render(app, run);
  rc::register_report(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (const std::string unknown = rc::unknown_subcommand_message(app, argc, argv); !unknown.empty()) {
      std::cerr << "ridgeline: error: " << unknown << "\n";
      return rc::kExitUsage;
    }
    const int code = app.exit(e);
    return code == 0 ? rc::kExitOk : rc::kExitUsage;
  }
  try {
    return run ? run() : rc::kExitUsage;
  } catch (const rc::CliError& e) {
    std::cerr << "ridgeline: error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "ridgeline: internal error: " << e.what() << "\n";
    return rc::kExitInternalError;
  }
}
