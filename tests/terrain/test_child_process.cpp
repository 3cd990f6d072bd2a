// run_in_child: the process wall around assimp. A crash, an abort, a hang, a non-zero exit and
// memory exhaustion in the child become Errors naming the file; the reply crosses the pipe whole.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ChildProcess.hpp"
#include "TestFiles.hpp"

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
                                           const ridgeline::terrain::ProgressCallback& progress = {}) {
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
