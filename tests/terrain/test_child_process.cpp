// run_in_child: the process wall around assimp. A crash, an abort, a hang, a non-zero exit and
// memory exhaustion in the child become Errors naming the file; the reply crosses the pipe whole.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../common/TestFiles.hpp"
#include "ChildProcess.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rd = ridgeline::terrain::detail;
using ridgeline::ErrorCode;
using ridgeline::test::expect_error;

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TEST_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define TEST_UNDER_ASAN 1
#endif

namespace {

ridgeline::Expected<std::vector<char>> run(const std::function<void(std::vector<char>&)>& work,
                                           const rd::ChildLimits& limits = {},
                                           const ridgeline::grid::ProgressCallback& progress = {}) {
  return rd::run_in_child("/data/scan.obj", "the importer", limits, progress, "read", work);
}

}  // namespace

TEST(ChildProcess, ReturnsTheWholeReplyEvenWhenItExceedsThePipeBuffer) {
  const auto reply = run([](std::vector<char>& out) {
    out.resize(std::size_t{5} << 20);
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = static_cast<char>(i * 31 % 251);
    }
  });
  ASSERT_TRUE(reply) << reply.error().message;
  ASSERT_EQ(reply->size(), std::size_t{5} << 20);
  for (std::size_t i = 0; i < reply->size(); i += 4093) {
    ASSERT_EQ((*reply)[i], static_cast<char>(i * 31 % 251)) << i;
  }
}

TEST(ChildProcess, AnEmptyReplyIsAReply) {
  const auto reply = run([](std::vector<char>&) {});
  ASSERT_TRUE(reply) << reply.error().message;
  EXPECT_TRUE(reply->empty());
}

TEST(ChildProcess, TheChildCannotChangeTheCallersMemory) {
  int value = 1;
  const auto reply = run([&value](std::vector<char>& out) {
    value = 2;
    out.push_back('x');
  });
  ASSERT_TRUE(reply);
  EXPECT_EQ(value, 1);
}

TEST(ChildProcess, AnAbortIsAnErrorThatNamesTheFileAndTheSignal) {
  const auto reply = run([](std::vector<char>&) { std::abort(); });
  expect_error(reply, ErrorCode::kParse, {"/data/scan.obj", "the importer crashed", "signal 6"});
}

TEST(ChildProcess, ASegmentationFaultIsAnError) {
  const auto reply = run([](std::vector<char>&) { std::raise(SIGSEGV); });
  // Released builds die of the signal; under AddressSanitizer its handler reports and aborts (or
  // exits with 1), so only the file and the importer are certain.
  expect_error(reply, ErrorCode::kParse, {"/data/scan.obj", "the importer"});
}

TEST(ChildProcess, AnExceptionEndsTheChildOnly) {
  const auto reply = run([](std::vector<char>&) { throw std::runtime_error("boom"); });
  expect_error(reply, ErrorCode::kParse, {"/data/scan.obj", "the importer failed"});
}

TEST(ChildProcess, ANonZeroExitIsAnError) {
  const auto reply = run([](std::vector<char>&) { _exit(7); });
  expect_error(reply, ErrorCode::kParse, {"/data/scan.obj", "the importer failed", "status 7"});
}

TEST(ChildProcess, AHangIsKilledAtTheTimeout) {
  rd::ChildLimits limits;
  limits.timeout_s = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  const auto reply = run([](std::vector<char>&) { ::sleep(30); }, limits);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_error(reply, ErrorCode::kLimitExceeded, {"/data/scan.obj", "did not finish within 0.3 s"});
  EXPECT_EQ(reply.error().limit, "import_timeout_s");
  EXPECT_LT(seconds, 20.0);  // far below the child's 30 s: it was killed, not waited for
}

TEST(ChildProcess, CancellingFromTheProgressCallbackKillsTheChild) {
  int calls = 0;
  const auto reply = run([](std::vector<char>&) { ::sleep(30); }, {},
                         [&calls](const char* stage, double fraction) {
                           EXPECT_STREQ(stage, "read");
                           EXPECT_EQ(fraction, 0.0);
                           return ++calls < 3;
                         });
  expect_error(reply, ErrorCode::kCancelled, {"/data/scan.obj", "cancelled"});
  EXPECT_EQ(calls, 3);
}

TEST(ChildProcess, RunningOutOfAddressSpaceIsAnError) {
  rd::ChildLimits limits;
  limits.extra_address_space_bytes = std::size_t{256} << 20;
  const auto reply = run(
      [](std::vector<char>& out) {
        out.resize(std::size_t{4} << 30);  // std::bad_alloc; under ASan its allocator reports and dies
      },
      limits);
#if defined(TEST_UNDER_ASAN)
  expect_error(reply, ErrorCode::kParse, {"/data/scan.obj", "the importer"});
#else
  expect_error(reply, ErrorCode::kLimitExceeded, {"/data/scan.obj", "the importer ran out of memory"});
  EXPECT_EQ(reply.error().limit, "memory");
#endif
}

// Children started at once by several threads each see the end of their own pipe, so no child
// holds another's write end open (each closes every descriptor it does not need).
TEST(ChildProcess, ConcurrentChildrenFromSeveralThreads) {
  constexpr int kThreads = 4;
  std::vector<std::string> replies(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([t, &replies] {
      const auto reply = run([t](std::vector<char>& out) {
        ::usleep(static_cast<useconds_t>(50000 * (kThreads - t)));
        const std::string s = "child " + std::to_string(t);
        out.assign(s.begin(), s.end());
      });
      if (reply) {
        replies[static_cast<std::size_t>(t)].assign(reply->begin(), reply->end());
      }
    });
  }
  for (auto& th : threads) {
    th.join();
  }
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(replies[static_cast<std::size_t>(t)], "child " + std::to_string(t));
  }
}

// ---- The import helper: how a threaded process imports ---------------------------------------

namespace {

// A second thread for as long as it lives; with `allocate`, it allocates and frees all the while
// (as a renderer or a parallel suite case does next to an import).
class OtherThread {
 public:
  explicit OtherThread(bool allocate = false)
      : thread_([this, allocate] {
          std::size_t n = 1;
          std::unique_lock<std::mutex> lock(mutex_);
          while (!stop_) {
            if (!allocate) {
              wake_.wait(lock);
              continue;
            }
            lock.unlock();
            for (int k = 0; k < 1000; ++k) {
              n = n * 1103515245U + 12345U;
              auto block = std::make_unique<char[]>(16 + n % 200000);
              block[0] = static_cast<char>(n);
            }
            lock.lock();
          }
        }) {}
  OtherThread(const OtherThread&) = delete;
  OtherThread& operator=(const OtherThread&) = delete;
  ~OtherThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_{false};
  std::thread thread_;
};

// Sets an environment variable for its lifetime.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

std::string write_cube_obj() {
  const std::string path = ridgeline::test::temp_path("cube.obj");
  ridgeline::test::write_text(path,
                              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                              "f 1 2 3 4\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  return path;
}

}  // namespace

TEST(ImportHelper, IsBuiltBesideTheLibrary) {
  const std::string& helper = rd::import_helper_path();
  ASSERT_FALSE(helper.empty());
  EXPECT_EQ(helper.substr(helper.rfind('/') + 1), "ridgeline-import");
  // Run by hand, it says what it is and exits 2.
  const std::string cmd = "'" + helper + "' 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[256] = {};
  const bool got = std::fgets(line, sizeof line, p) != nullptr;
  const int status = ::pclose(p);
  EXPECT_TRUE(got);
  EXPECT_NE(std::string(line).find("import helper"), std::string::npos) << line;
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

TEST(ImportHelper, AThreadedCallerUsesTheHelperAndALoneThreadForks) {
  EXPECT_EQ(rd::choose_child_start(), rd::ChildStart::kFork);
  OtherThread other;
  EXPECT_EQ(rd::choose_child_start(), rd::ChildStart::kHelper);
  {
    ScopedEnv forced("RIDGELINE_IMPORT_CHILD", "fork");
    EXPECT_EQ(rd::choose_child_start(), rd::ChildStart::kFork);
  }
}

// The helper reads what a fork reads: assimp's mesh and PCL's PLY, replies compared whole.
TEST(ImportHelper, GivesTheSameRepliesAsAFork) {
  const std::string obj = write_cube_obj();
  const std::string ply = ridgeline::test::temp_path("ascii.ply");
  ridgeline::test::write_text(ply,
                              "ply\nformat ascii 1.0\nelement vertex 2\nproperty float quality\nproperty double x\n"
                              "property double y\nproperty double z\nend_header\n0.5 512345.125 4123456.5 10.25\n"
                              "0.1 1 2 3\n");
  const std::vector<std::vector<std::string>> works = {{"mesh", obj, "1000"}, {"ply", ply}, {"mesh", obj, "3"}};
  for (const auto& args : works) {
    std::vector<char> direct;
    ASSERT_TRUE(rd::run_helper_work(args, direct));
    std::vector<std::vector<char>> replies;
    for (const char* mode : {"fork", "helper"}) {
      ScopedEnv forced("RIDGELINE_IMPORT_CHILD", mode);
      const auto reply = rd::run_in_child(
          args[1], "the importer", {}, {}, "read", [&](std::vector<char>& out) { rd::run_helper_work(args, out); },
          args);
      ASSERT_TRUE(reply) << mode << ": " << reply.error().message;
      EXPECT_EQ(*reply, direct) << mode << " " << args[0];
    }
  }
  std::vector<char> out;
  EXPECT_FALSE(rd::run_helper_work({"nope", obj}, out));
  EXPECT_FALSE(rd::run_helper_work({"mesh", obj, "12x"}, out));
  ScopedEnv forced("RIDGELINE_IMPORT_CHILD", "helper");
  const auto unknown = rd::run_in_child(obj, "the importer", {}, {}, "read", [](std::vector<char>&) {}, {"nope"});
  expect_error(unknown, ErrorCode::kParse, {obj, "the importer failed", "status 6"});
}

// A crash in the helper is an Error naming the file, as in a forked child.
TEST(ImportHelper, ACrashInTheHelperIsAnError) {
  const std::string model =
      std::string(RIDGELINE_SOURCE_DIR) + "/tests/fuzz/regressions/fuzz_mesh/assimp_collada_accessor_stride_segv";
  OtherThread other;
  ASSERT_EQ(rd::choose_child_start(), rd::ChildStart::kHelper);
  const auto mesh = ridgeline::terrain::read_mesh(model);
  expect_error(mesh, ErrorCode::kParse, {model, "assimp"});
}

// The failure this exists for: a fork taken while another thread allocates inherits the
// allocator's locks as they were at that instant (AddressSanitizer's allocator is not fork-safe),
// and the child can hang on one. Imports from a threaded process go through the helper instead.
TEST(ImportHelper, ImportsWhileAnotherThreadAllocates) {
  const std::string obj = write_cube_obj();
  OtherThread allocating(true);
  ridgeline::terrain::LoadOptions options;
  options.import_timeout_s = 30.0;
  // Forced to fork (RIDGELINE_IMPORT_CHILD=fork), the ASan build hung within the first 20 imports
  // in each of two runs; through the helper, 400 imports passed.
  constexpr int kImports = 16;
  for (int k = 0; k < kImports; ++k) {
    const auto mesh = ridgeline::terrain::read_mesh(obj, options);
    ASSERT_TRUE(mesh) << k << ": " << mesh.error().message;
    EXPECT_EQ(mesh->triangles.size(), 12U);
  }
}
