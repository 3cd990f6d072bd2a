#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <vector>

#include "../common/SyntheticRun.hpp"
#include "cli/Cli.hpp"
#include "ridgeline/raster/Image.hpp"

namespace ridgeline::cli {
namespace {

// Runs `ridgeline <args>` in-process, as main() does: the exit code, CliError mapped to its code.
int run_cli(std::vector<std::string> args) {
  CLI::App app;
  Runner run;
  register_render(app, run);
  args.insert(args.begin(), "ridgeline");
  std::vector<const char*> argv;
  for (const std::string& a : args) {
    argv.push_back(a.c_str());
  }
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  try {
    return run();
  } catch (const CliError& e) {
    return e.exit_code();
  }
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ridgeline_cli_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(RenderCommand, WritesNumberedFramesAndASummary) {
  const std::string run_dir = fresh_dir("render_run");
  const std::string out = fresh_dir("render_out");
  testing::SyntheticRunSpec spec;
  spec.cells = 32;
  spec.steps = 20;
  testing::write_synthetic_run(run_dir, spec);
  ASSERT_EQ(run_cli({"render", run_dir, "--out", out, "--every", "5", "--width", "160", "--height", "120", "--camera",
                     "chase", "--layer", "slope", "--fxaa"}),
            kExitOk);
  for (int i = 0; i < 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.png", i);
    EXPECT_TRUE(std::filesystem::exists(out + name)) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/frame_000004.png"));
  std::ifstream index(out + "/frames.csv");
  std::string header;
  std::string last;
  std::getline(index, header);
  for (std::string line; std::getline(index, line);) {
    last = line;
  }
  EXPECT_EQ(header, "frame,step,t");
  EXPECT_EQ(last.substr(0, 5), "3,15,");  // frame 3 shows step 15 with --every 5
  const Expected<raster::Image> summary = raster::read_image(out + "/summary.png");
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->width, 160);
  EXPECT_EQ(summary->height, 120);
}

TEST(RenderCommand, BadRequestsGetTheirExitCodes) {
  const std::string run_dir = fresh_dir("render_bad");
  const std::string out = fresh_dir("render_bad_out");
  testing::SyntheticRunSpec spec;
  spec.cells = 16;
  spec.steps = 4;
  testing::write_synthetic_run(run_dir, spec);
  EXPECT_EQ(run_cli({"render", run_dir, "--out", out, "--camera", "fixed", "--width", "64", "--height", "48"}),
            kExitUsage);
  EXPECT_EQ(run_cli({"render", run_dir, "--out", out, "--camera", "sideways"}), kExitUsage);
  EXPECT_EQ(run_cli({"render", run_dir, "--out", out, "--eye", "1,2", "--target", "3,4,5", "--camera", "fixed"}),
            kExitUsage);
  std::filesystem::remove(run_dir + "/plan.json");
  EXPECT_EQ(run_cli({"render", run_dir, "--out", out}), kExitBadInput);
}

}  // namespace
}  // namespace ridgeline::cli
