// `ridgeline report RUN_DIR` run as a user would, on a run that `ridgeline simulate` wrote.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../common/RunCommand.hpp"

namespace fs = std::filesystem;

namespace {

using ridgeline::test::CommandResult;
using ridgeline::test::run;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(ReportCli, WritesTheReportOfASimulatedRunAndNamesBrokenFiles) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ridgeline_report_cli";
  fs::remove_all(dir);
  const std::string scene = std::string(RIDGELINE_SOURCE_DIR) + "/data/scenes/terrain_ridge.yaml";
  const CommandResult sim = run("simulate '" + scene + "' --out '" + dir.string() + "'");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;

  const CommandResult report = run("report '" + dir.string() + "'");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_NE(report.output.find("report.html"), std::string::npos) << report.output;
  const std::string html = read_text(dir / "report.html");
  EXPECT_NE(html.find("<span class=\"badge ok\">reached</span>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"key\">path_length_m</td>"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,"), std::string::npos);  // run.png
  EXPECT_EQ(html.find("http"), std::string::npos);

  std::ofstream(dir / "run.json", std::ios::trunc) << "{\"status\": ";
  const CommandResult broken = run("report '" + dir.string() + "'");
  EXPECT_EQ(broken.exit_code, 3) << broken.output;
  EXPECT_NE(broken.output.find("run.json: line 1"), std::string::npos) << broken.output;
  EXPECT_EQ(read_text(dir / "report.html"), html) << "a failed report must leave the last one alone";

  const CommandResult missing = run("report '" + (dir / "no_such_run").string() + "'");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  fs::remove_all(dir);
}
