// AtomicFile: temp-and-rename for regular files, in-place writes for special files.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "../common/TestFiles.hpp"
#include "ridgeline/grid/AtomicFile.hpp"

namespace {

namespace fs = std::filesystem;
using ridgeline::write_file_atomically;
using ridgeline::test::read_text;
using ridgeline::test::temp_path;
using ridgeline::test::write_text;

mode_t file_type(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? (st.st_mode & S_IFMT) : 0;
}

// Reads a FIFO to its end on a thread while the test writes it.
class FifoReader {
 public:
  explicit FifoReader(const std::string& path) : thread_([this, path] { text_ = read_text(path); }) {}
  std::string finish() {
    thread_.join();
    return text_;
  }

 private:
  std::string text_;
  std::thread thread_;
};

TEST(AtomicFile, ReplacesARegularFileAndLeavesNoTemporary) {
  const std::string dir = temp_path("dir");
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_TRUE(write_file_atomically(dir + "/a.txt", "first"));
  ASSERT_TRUE(write_file_atomically(dir + "/a.txt", "second"));
  EXPECT_EQ(read_text(dir + "/a.txt"), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, WritesThroughASymlinkAndKeepsTheLink) {
  const std::string dir = temp_path("dir");
  fs::remove_all(dir);
  fs::create_directories(dir + "/real");
  write_text(dir + "/real/target.json", "old");
  fs::create_symlink("real/target.json", dir + "/link.json");
  ASSERT_TRUE(write_file_atomically(dir + "/link.json", "new"));
  EXPECT_EQ(file_type(dir + "/link.json"), S_IFLNK);
  EXPECT_EQ(read_text(dir + "/real/target.json"), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // no temporary beside the link
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/real"), fs::directory_iterator()), 1);
  // A dangling link is created through, too.
  fs::create_symlink("real/later.json", dir + "/dangling.json");
  ASSERT_TRUE(write_file_atomically(dir + "/dangling.json", "made"));
  EXPECT_EQ(file_type(dir + "/dangling.json"), S_IFLNK);
  EXPECT_EQ(read_text(dir + "/real/later.json"), "made");
  fs::remove_all(dir);
}

TEST(AtomicFile, WritesIntoAFifoWithoutReplacingIt) {
  const std::string dir = temp_path("dir");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  FifoReader reader(fifo);
  ASSERT_TRUE(write_file_atomically(fifo, "through the pipe"));
  EXPECT_EQ(reader.finish(), "through the pipe");
  EXPECT_EQ(file_type(fifo), S_IFIFO);
  // Also through a symlink to the FIFO, and with the AtomicFile interface the loaders use.
  fs::create_symlink("pipe", dir + "/link");
  FifoReader reader2(dir + "/link");
  {
    ridgeline::AtomicFile file(dir + "/link");
    std::FILE* f = std::fopen(file.temp_path().c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("by fopen", f);
    std::fclose(f);
    EXPECT_TRUE(file.commit());
  }
  EXPECT_EQ(reader2.finish(), "by fopen");
  EXPECT_EQ(file_type(fifo), S_IFIFO);
  EXPECT_EQ(file_type(dir + "/link"), S_IFLNK);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  fs::remove_all(dir);
}

TEST(AtomicFile, ADirectoryIsAnErrorNamingIt) {
  const std::string dir = temp_path("dir");
  fs::create_directories(dir);
  const ridgeline::Status s = write_file_atomically(dir, "x");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find(dir), std::string::npos) << s.error().message;
  EXPECT_TRUE(fs::is_directory(dir));
  fs::remove_all(dir);
}

// In a private mount namespace with a tmpfs on /dev (the real /dev is never touched):
// /dev/null stays a character device, /dev/stdout stays a symlink and its text reaches stdout.
TEST(AtomicFile, WritesDevNullAndDevStdoutInPlace) {
  if (std::getenv("RIDGELINE_TEST_PRIVATE_DEV") != nullptr) {
    ASSERT_EQ(file_type("/dev/null"), S_IFCHR);  // made by the parent below
    ASSERT_TRUE(write_file_atomically("/dev/null", "discarded"));
    EXPECT_EQ(file_type("/dev/null"), S_IFCHR);
    ASSERT_TRUE(write_file_atomically("/dev/stdout", "marker-through-dev-stdout\n"));
    EXPECT_EQ(file_type("/dev/stdout"), S_IFLNK);
    ASSERT_EQ(::mkfifo("/dev/fifo", 0600), 0);
    FifoReader reader("/dev/fifo");
    ASSERT_TRUE(write_file_atomically("/dev/fifo", "fifo"));
    EXPECT_EQ(reader.finish(), "fifo");
    EXPECT_EQ(std::distance(fs::directory_iterator("/dev"), fs::directory_iterator()), 3);  // no temporaries
    return;
  }
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  const std::string cmd =
      "unshare --mount --propagation private sh -c 'mount -t tmpfs tmpfs /dev && mknod -m 666 /dev/null c 1 3 && "
      "ln -s /proc/self/fd/1 /dev/stdout && echo private-dev-ready && "
      "RIDGELINE_TEST_PRIVATE_DEV=1 exec \"" +
      exe + "\" --gtest_filter=AtomicFile.WritesDevNullAndDevStdoutInPlace' 2>&1";
  std::string output;
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) {
    output += buf.data();
  }
  const int status = pclose(pipe);
  if (output.find("private-dev-ready") == std::string::npos) {
    GTEST_SKIP() << "no private mount namespace with a tmpfs /dev here (unshare -m needs CAP_SYS_ADMIN): " << output;
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  EXPECT_NE(output.find("marker-through-dev-stdout"), std::string::npos) << output;
  EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << output;
}

}  // namespace
