// The `ridgeline` executable, run as a user would: outputs, exit codes and error messages.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../common/RunCommand.hpp"
#include "ridgeline/raster/Image.hpp"

namespace fs = std::filesystem;

namespace {

using ridgeline::test::CommandResult;
using ridgeline::test::run;
using ridgeline::test::run_shell;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ridgeline_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& content) const {
    std::ofstream(path(name), std::ios::binary) << content;
  }
  // A 20x10 map_server map at 0.5 m/cell with a wall that has a gap at the top.
  std::string write_map_server() const {
    std::ostringstream pgm;
    pgm << "P2\n20 10\n255\n";
    for (int row = 0; row < 10; ++row) {
      for (int x = 0; x < 20; ++x) {
        pgm << ((x == 10 && row > 2) ? 0 : 254) << ' ';
      }
      pgm << '\n';
    }
    write("room.pgm", pgm.str());
    write("room.yaml",
          "image: room.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
          "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    return path("room.yaml");
  }

  fs::path dir_;
};

TEST_F(CliTest, PlanWritesJsonAndFigure) {
  const std::string map = write_map_server();
  const CommandResult r = run("plan --map " + map + " --start -0.75,2.25 --goal 8.75,2.25 --prune --json " +
                              path("p.json") + " --image " + path("p.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("status      found"), std::string::npos) << r.output;
  std::ifstream in(path("p.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "found");
  EXPECT_EQ(j["grid"]["width"], 20);
  EXPECT_EQ(j["path"].front()["cell"], nlohmann::json::array({0, 0}));
  EXPECT_EQ(j["path"].back()["cell"], nlohmann::json::array({19, 0}));
  EXPECT_DOUBLE_EQ(j["path"].front()["world"][0].get<double>(), -0.75);
  EXPECT_GT(j["stats"]["expanded"].get<int>(), 0);
  // The path must pass the gap in the wall (rows 7..9 from the bottom, at x = 10).
  bool through_gap = false;
  for (const auto& c : j["path"]) {
    through_gap |= c["cell"][0] == 10 && c["cell"][1].get<int>() >= 7;
  }
  EXPECT_TRUE(through_gap);
  EXPECT_LT(j["pruned"]["waypoints"].size(), j["path"].size());
  EXPECT_LE(j["pruned"]["length_after_m"].get<double>(), j["pruned"]["length_before_m"].get<double>());
  const auto image = ridgeline::raster::read_image(path("p.png"));
  ASSERT_TRUE(image.has_value()) << image.error().message;
  EXPECT_EQ(image->width % 20, 0);
  EXPECT_EQ(image->width / 20 * 10, image->height);
}

TEST_F(CliTest, PlanInCellsAndAlgorithms) {
  const std::string map = write_map_server();
  for (const char* a : {"astar", "improved-heuristic", "exp-weighted", "improved-exp-weighted"}) {
    const CommandResult r = run("plan --map " + map + " --cells --start 0,0 --goal 19,0 --algorithm " + a);
    EXPECT_EQ(r.exit_code, 0) << a << "\n" << r.output;
  }
}

TEST_F(CliTest, NoPathExitsWithItsCodeAndStillWritesJson) {
  const std::string map = write_map_server();
  const CommandResult r = run("plan --map " + map + " --cells --start 0,0 --goal 10,0 --json " + path("p.json"));
  EXPECT_EQ(r.exit_code, 4) << r.output;
  std::ifstream in(path("p.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "goal_blocked");
  EXPECT_NE(j["message"].get<std::string>().find("(10, 0)"), std::string::npos);
}

TEST_F(CliTest, UsageErrorsExitTwo) {
  const std::string map = write_map_server();
  EXPECT_EQ(run("plan --map " + map + " --start 1 --goal 2,2").exit_code, 2);
  EXPECT_EQ(run("plan --map " + map + " --start 1,1 --goal 2,2 --algorithm dijkstra").exit_code, 2);
  EXPECT_EQ(run("plan --map " + map + " --cells --start 0.5,0 --goal 2,2").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  EXPECT_EQ(run("plan --help").exit_code, 0);
}

TEST_F(CliTest, AMistypedCommandGetsDidYouMean) {
  auto r = run("plna --map x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'plna' is not a ridgeline command; did you mean 'plan'?"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Commands: plan, movingai, bench, grid"), std::string::npos) << r.output;
  r = run("bench papr");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'papr' is not a ridgeline bench command; did you mean 'paper'?"), std::string::npos)
      << r.output;
  r = run("terrain");  // a prefix of terrain-gen
  EXPECT_NE(r.output.find("did you mean 'terrain-gen'?"), std::string::npos) << r.output;
  r = run("frobnicate");  // nothing near: no guess, but the list
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output.find("did you mean"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Commands: "), std::string::npos) << r.output;
  // A known command with a bad option keeps CLI11's own message.
  r = run("plan --bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output.find("is not a ridgeline command"), std::string::npos) << r.output;
}

TEST_F(CliTest, BadMapsNameTheFileAndTheProblem) {
  struct Case {
    std::string file;
    std::string content;
    std::string expected;
  };
  const Case cases[] = {
      {"missing_image.yaml",
       "image: nowhere.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
       "occupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "nowhere.pgm"},
      {"no_resolution.yaml", "image: x.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "missing key 'resolution'"},
      {"bad_yaml.yaml", "image: [unclosed\n", "invalid YAML"},
      {"rows.map", "type octile\nheight 3\nwidth 3\nmap\n...\n..\n...\n", "has 2 cells, expected 3"},
      {"char.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n", "unknown terrain character 'x'"},
      {"short.map", "type octile\nheight 4\nwidth 3\nmap\n...\n...\n", "truncated map"},
      {"header.map", "type octile\nheight 4\nmap\n", "truncated header"},
  };
  for (const auto& c : cases) {
    write(c.file, c.content);
    const CommandResult r = run("plan --map " + path(c.file) + " --start 0,0 --goal 1,1 --json " + path("out.json"));
    EXPECT_EQ(r.exit_code, 3) << c.file << "\n" << r.output;
    EXPECT_NE(r.output.find(c.file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("out.json"))) << "no output may be written for a bad input";
  }
  // A truncated binary PGM behind a valid YAML.
  write("t.pgm", std::string("P5\n4 4\n255\n") + std::string(7, '\xfe'));
  write("t.yaml",
        "image: t.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n");
  const CommandResult r = run("plan --map " + path("t.yaml") + " --start 0,0 --goal 1,1");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("truncated PGM data"), std::string::npos) << r.output;
}

TEST_F(CliTest, MovingAiReportsAndChecksLengths) {
  write("m.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n");
  write("ok.scen", "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t5\n0\tm.map\t4\t3\t0\t1\t3\t1\t5\n");
  CommandResult r = run("movingai " + path("m.map") + " " + path("ok.scen") + " --json " + path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(path("s.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["problems"], 2);
  EXPECT_EQ(j["mismatches"], 0);
  for (const char* key : {"max_rel_error", "seconds", "expansions_per_second"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // A wrong optimum is a check failure for the optimal variant only.
  write("bad.scen", "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.5\n");
  EXPECT_EQ(run("movingai " + path("m.map") + " " + path("bad.scen")).exit_code, 5);
  EXPECT_EQ(run("movingai " + path("m.map") + " " + path("bad.scen") + " --algorithm exp-weighted").exit_code, 0);
  // Settings the optima are not for are reported, not failed, and say why.
  for (const char* other : {"--turn-cost 1", "--connectivity 16", "--corner-cutting"}) {
    r = run("movingai " + path("m.map") + " " + path("bad.scen") + " " + other + " --json " + path("o.json"));
    EXPECT_EQ(r.exit_code, 0) << other << ": " << r.output;
    EXPECT_NE(r.output.find("check               off: "), std::string::npos) << r.output;
    std::ifstream o(path("o.json"));
    const nlohmann::json oj = nlohmann::json::parse(o);
    EXPECT_FALSE(oj["checked"].get<bool>());
    EXPECT_NE(oj["not_checked_because"].get<std::string>().find(std::string(other).substr(0, 8)), std::string::npos)
        << oj.dump();
  }
  EXPECT_TRUE(j["checked"].get<bool>());
  write("size.scen", "version 1\n0\tm.map\t5\t3\t0\t0\t3\t2\t3.82842712\n");
  r = run("movingai " + path("m.map") + " " + path("size.scen"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("5x3"), std::string::npos) << r.output;
  write("garbled.scen", "version 1\n0\tm.map\t4\t3\t0\n");
  r = run("movingai " + path("m.map") + " " + path("garbled.scen"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("garbled.scen: line 2"), std::string::npos) << r.output;
}

TEST_F(CliTest, BenchPaperPrintsTablesAndWritesFigures) {
  const CommandResult r = run("bench paper --repeats 3 --out " + path("paper"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("## Table 1"), std::string::npos);
  EXPECT_NE(r.output.find("## Table 2"), std::string::npos);
  // Figs. 6 and 7 with both profiles: the printed equations collide on Fig. 6(a).
  EXPECT_NE(r.output.find("## Figures 6 and 7"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| fig6_apf_only | paper | collided"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| fig7_mountain | default | reached"), std::string::npos) << r.output;
  for (const char* a : {"astar", "improved-heuristic", "exp-weighted", "improved-exp-weighted"}) {
    EXPECT_TRUE(fs::exists(path(std::string("paper/figure2_") + a + ".png"))) << a;
    EXPECT_TRUE(fs::exists(path(std::string("paper/figure3_") + a + ".png"))) << a;
  }
}

}  // namespace

// `-` is stdout for --json / --junit: stdout then holds only the JSON, the summary goes to stderr.
TEST_F(CliTest, DashWritesTheJsonToStdoutAlone) {
  const std::string map = write_map_server();
  const std::string args = "plan --map " + map + " --cells --start 0,0 --goal 19,0 --json -";
  // From the test's directory, where a file named `-` would appear.
  const CommandResult r =
      run_shell("cd '" + dir_.string() + "' && " + std::string(RIDGELINE_EXE) + " " + args + " 2>" + path("err.txt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);  // nothing else on stdout
  EXPECT_EQ(j["status"], "found");
  std::ifstream err(path("err.txt"));
  EXPECT_NE(std::string(std::istreambuf_iterator<char>(err), {}).find("status      found"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("-")));
  // Also to stdout redirected to a file (written in place, not renamed over).
  ASSERT_EQ(run_shell(std::string(RIDGELINE_EXE) + " " + args + " >" + path("out.json") + " 2>/dev/null").exit_code, 0);
  std::ifstream out(path("out.json"));
  EXPECT_EQ(nlohmann::json::parse(out)["status"], "found");
}

// In a private mount namespace with its own tmpfs /dev (never the real one): --json and --image
// into /dev/null leave a character device, --json /dev/stdout prints and keeps the symlink.
TEST_F(CliTest, SpecialFilesAreWrittenInPlaceNotReplaced) {
  const std::string map = write_map_server();
  const std::string exe = RIDGELINE_EXE;
  const std::string plan = "\"" + exe + "\" plan --map " + map + " --cells --start 0,0 --goal 19,0";
  write("m.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n");
  write("ok.scen", "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t5\n");
  const std::string script =
      "mount -t tmpfs tmpfs /dev && mknod -m 666 /dev/null c 1 3 && ln -s /proc/self/fd/1 /dev/stdout && "
      "echo private-dev-ready && " +
      plan + " --json /dev/null --image /dev/null >" + path("log1") + " && test -c /dev/null && " + plan +
      " --json /dev/stdout >" + path("stdout.json") + " && test -L /dev/stdout && \"" + exe + "\" movingai " +
      path("m.map") + " " + path("ok.scen") + " --json /dev/null >" + path("log2") +
      " && test -c /dev/null && ls -A /dev";
  const CommandResult r = run_shell("unshare --mount --propagation private sh -c \"" + script + "\" 2>&1");
  if (r.output.find("private-dev-ready") == std::string::npos) {
    GTEST_SKIP() << "no private mount namespace with a tmpfs /dev here (unshare -m needs CAP_SYS_ADMIN): " << r.output;
  }
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("null\nstdout\n"), std::string::npos) << r.output;  // nothing else in /dev
  std::ifstream in(path("stdout.json"));
  const std::string text(std::istreambuf_iterator<char>(in), {});
  EXPECT_NE(text.find("\"status\": \"found\""), std::string::npos) << text;
}
