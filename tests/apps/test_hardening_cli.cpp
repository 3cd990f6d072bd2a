// Hardening of the `ridgeline` executable: SIGINT/SIGTERM stop long commands with exit code 130
// and leave no output that looks complete; input limits fail with exit code 3 and name the file,
// the value, the limit and the option that raises it.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/RunCommand.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

using ridgeline::test::CommandResult;
using ridgeline::test::run;

// True once process `pid` catches `signal` (its handler is installed), from /proc/<pid>/status.
bool catches_signal(pid_t pid, int signal) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return ((mask >> (signal - 1)) & 1ULL) != 0;
    }
  }
  return false;
}

struct Interrupted {
  int exit_code{-1};      // -1 when the process did not exit normally
  bool signalled{false};  // the signal was sent while the command was still running
  std::string output;
};

// Starts `ridgeline args...`, waits until it has installed its SIGINT handler (the InterruptGuard
// of a long command) plus `delay`, sends `signal`, and waits for it to end.
Interrupted run_and_interrupt(const std::vector<std::string>& args, int signal, const std::string& log,
                              std::chrono::milliseconds delay) {
  std::vector<std::string> argv_storage = {RIDGELINE_EXE};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  Interrupted result;
  const int rc = posix_spawn(&pid, RIDGELINE_EXE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    return result;
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool ended = false;
  while (!catches_signal(pid, SIGINT) && std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ended = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!ended) {
    std::this_thread::sleep_for(delay);
    ended = ::waitpid(pid, &status, WNOHANG) == pid;
  }
  if (!ended) {
    result.signalled = ::kill(pid, signal) == 0;
    ::waitpid(pid, &status, 0);
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  result.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return result;
}

class HardeningCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ridgeline_hardening_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& content) const {
    std::ofstream(path(name), std::ios::binary) << content;
  }
  // An open width x height Moving AI map and a scenario of `problems` corner-to-corner problems.
  void write_movingai(int width, int height, int problems) const {
    std::ostringstream map;
    map << "type octile\nheight " << height << "\nwidth " << width << "\nmap\n";
    for (int y = 0; y < height; ++y) {
      map << std::string(static_cast<std::size_t>(width), '.') << '\n';
    }
    write("open.map", map.str());
    std::ostringstream scen;
    scen << "version 1\n";
    const double diagonal = (width - 1) * std::sqrt(2.0) - (width - 1) + (height - 1);  // width <= height
    for (int i = 0; i < problems; ++i) {
      scen << "0\topen.map\t" << width << '\t' << height << "\t0\t0\t" << width - 1 << '\t' << height - 1 << '\t'
           << diagonal << '\n';
    }
    write("open.map.scen", scen.str());
  }
  fs::path dir_;
};

TEST_F(HardeningCli, SigintStopsMovingAiWithExit130AndNoSummary) {
  write_movingai(256, 256, 100000);  // minutes of work: the signal always arrives in the loop
  const std::string json = path("summary.json");
  const Interrupted r = run_and_interrupt({"movingai", path("open.map"), path("open.map.scen"), "--json", json}, SIGINT,
                                          path("log.txt"), std::chrono::milliseconds(200));
  ASSERT_TRUE(r.signalled) << r.output;
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_NE(r.output.find("interrupted"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(json));
}

TEST_F(HardeningCli, SigtermStopsGridWithExit130AndNoCompleteLookingDirectory) {
  // A 600 x 600 m raster on 0.5 m cells: 1.4 million cells keep the pipeline busy for seconds.
  ASSERT_EQ(run("terrain-gen --seed 3 --size 600 --cell 0.5 --out " + path("big.tif")).exit_code, 0);
  const std::string out = path("grid");
  fs::create_directories(out);
  write("grid/summary.json", "{\"from\": \"an earlier run\"}\n");  // must not survive the interrupted run
  const Interrupted r = run_and_interrupt({"grid", "--input", path("big.tif"), "--out", out, "--no-png"}, SIGTERM,
                                          path("log.txt"), std::chrono::milliseconds(50));
  ASSERT_TRUE(r.signalled) << r.output;
  EXPECT_EQ(r.exit_code, 130) << r.output;
  // Either the run stopped before writing (the directory is the earlier run's, untouched) or it
  // stopped while writing: then the earlier summary.json is gone and no new one was written.
  std::size_t others = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    others += entry.path().filename() == "summary.json" ? 0 : 1;
  }
  if (fs::exists(out + "/summary.json")) {
    std::ifstream in(out + "/summary.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("an earlier run"), std::string::npos) << r.output;
    EXPECT_EQ(others, 0U) << "layers written next to an old summary.json: " << r.output;
  }
}

TEST_F(HardeningCli, LimitsNameTheFileTheValueAndTheOption) {
  write_movingai(20, 30, 2);
  const auto cells = run("plan --map " + path("open.map") + " --start 0,0 --goal 19,29 --cells --max-cells 100");
  EXPECT_EQ(cells.exit_code, 3) << cells.output;
  for (const char* part : {"open.map", "20x30", "100", "--max-cells"}) {
    EXPECT_NE(cells.output.find(part), std::string::npos) << part << " in " << cells.output;
  }
  const auto path_cells = run("plan --map " + path("open.map") +
                              " --start 0,0 --goal 19,29 --cells --max-path-cells 5 --json " + path("plan.json"));
  EXPECT_EQ(path_cells.exit_code, 3) << path_cells.output;
  EXPECT_NE(path_cells.output.find("--max-path-cells"), std::string::npos) << path_cells.output;
  EXPECT_FALSE(fs::exists(path("plan.json")));
  // With --prune too: refused the same way (and not pruned first).
  const auto pruned_cells = run("plan --map " + path("open.map") +
                                " --start 0,0 --goal 19,29 --prune --max-path-cells 5 --json " + path("plan.json"));
  EXPECT_EQ(pruned_cells.exit_code, 3) << pruned_cells.output;
  EXPECT_NE(pruned_cells.output.find("--max-path-cells"), std::string::npos) << pruned_cells.output;
  EXPECT_FALSE(fs::exists(path("plan.json")));

  write("cloud.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 1\n");
  const auto points = run("grid --input " + path("cloud.xyz") + " --cell 0.5 --out " + path("g") + " --max-points 3");
  EXPECT_EQ(points.exit_code, 3) << points.output;
  for (const char* part : {"cloud.xyz", "line 4", "3 points", "--max-points"}) {
    EXPECT_NE(points.output.find(part), std::string::npos) << part << " in " << points.output;
  }

  std::string big(1100 * 1024, '#');
  write("big.xyz", "0 0 0\n1 1 1\n2 0 1\n" + big + "\n");
  const auto file = run("grid --input " + path("big.xyz") + " --cell 0.5 --out " + path("g") + " --max-file-mb 1");
  EXPECT_EQ(file.exit_code, 3) << file.output;
  for (const char* part : {"big.xyz", "bytes", "1048576", "--max-file-mb"}) {
    EXPECT_NE(file.output.find(part), std::string::npos) << part << " in " << file.output;
  }

  // A mesh that takes assimp longer than --import-timeout: its child process is killed.
  {
    std::ostringstream obj;
    constexpr int kSide = 400;
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) {
        obj << "v " << x << ' ' << y << ' ' << ((x * 7 + y * 3) % 11) * 0.1 << '\n';
      }
    }
    for (int y = 0; y + 1 < kSide; ++y) {
      for (int x = 0; x + 1 < kSide; ++x) {
        const int a = y * kSide + x + 1;
        obj << "f " << a << ' ' << a + 1 << ' ' << a + kSide << "\nf " << a + 1 << ' ' << a + kSide + 1 << ' '
            << a + kSide << '\n';
      }
    }
    write("big.obj", obj.str());
  }
  const auto slow = run("grid --input " + path("big.obj") + " --cell 1 --out " + path("m") + " --import-timeout 0.05");
  EXPECT_EQ(slow.exit_code, 3) << slow.output;
  for (const char* part : {"big.obj", "did not finish within 0.05 s", "--import-timeout"}) {
    EXPECT_NE(slow.output.find(part), std::string::npos) << part << " in " << slow.output;
  }
  EXPECT_FALSE(fs::exists(path("m")));
  EXPECT_EQ(run("grid --input " + path("big.obj") + " --cell 1 --out " + path("m") + " --import-timeout 0").exit_code,
            2);

  const auto gen = run("terrain-gen --size 1000 --density 10 --out " + path("t.xyz") + " --max-points 1000");
  EXPECT_EQ(gen.exit_code, 3) << gen.output;
  EXPECT_NE(gen.output.find("--max-points"), std::string::npos) << gen.output;
  EXPECT_FALSE(fs::exists(path("t.xyz")));
}

}  // namespace
