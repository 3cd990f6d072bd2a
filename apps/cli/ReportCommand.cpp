// ridgeline report RUN_DIR: (re)writes RUN_DIR/report.html from the run's files.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/Cli.hpp"
#include "ridgeline/report/RunReport.hpp"

namespace ridgeline::cli {
namespace {

struct ReportOptions {
  std::string run_dir;
  std::size_t max_plot_points{report::ReportParams{}.max_plot_points};
  std::size_t max_image_mib{report::ReportParams{}.max_image_bytes >> 20};
};

int run_report(const ReportOptions& o) {
  report::ReportParams params;
  params.max_plot_points = o.max_plot_points;
  params.max_image_bytes = o.max_image_mib << 20;
  check_or_exit(report::write_run_report(o.run_dir, params));
  const std::string path = (std::filesystem::path(o.run_dir) / "report.html").string();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  std::printf("report  %s (%.0f kB)\n", path.c_str(), ec ? 0.0 : static_cast<double>(bytes) / 1024.0);
  return kExitOk;
}

}  // namespace

void register_report(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* sub = app.add_subcommand("report", "Write RUN_DIR/report.html: one self-contained page of a run");
  sub->add_option("run_dir", o->run_dir, "Run directory (run.json, trajectory.csv, events.json, PNGs, grid/ ...)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--max-plot-points", o->max_plot_points, "Most points per curve of the route profile")
      ->check(CLI::Range(2, 1000000));
  sub->add_option("--max-image-mib", o->max_image_mib, "Leave out images larger than this [MiB]")
      ->check(CLI::Range(1, 4096));
  sub->callback([o, &run] { run = [o] { return run_report(*o); }; });
}

}  // namespace ridgeline::cli
