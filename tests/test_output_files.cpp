// Output files: atomic replacement, non-regular targets (symlink, FIFO, device, directory),
// write errors, staging of a command's outputs, stale and signalled temporary files.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/csv_writer.hpp"

namespace trotlab {
namespace {

namespace fs = std::filesystem;

class OutputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("trotlab_output_files_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    testing::setWriteFunction(nullptr);
    fs::remove_all(dir_);
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
  }
  /// Names in dir_ other than `keep`, e.g. temporary files left behind.
  std::vector<std::string> others(const std::set<std::string>& keep) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (!keep.count(n)) names.push_back(n);
    }
    return names;
  }
  fs::path dir_;
};

TEST_F(OutputFiles, NewAndRegularFilesAreReplacedWholeWithNoTemporaryLeft) {
  const fs::path p = dir_ / "a.csv";
  writeFileAtomically(p, "first\n");
  EXPECT_EQ(read(p), "first\n");
  writeFileAtomically(p, "second\n");
  EXPECT_EQ(read(p), "second\n");
  EXPECT_TRUE(others({"a.csv"}).empty());
}

TEST_F(OutputFiles, UncommittedFileWritesNothing) {
  const fs::path p = dir_ / "a.csv";
  write(p, "old\n");
  {
    AtomicFile f(p);
    f.stream() << "new\n";
  }
  EXPECT_EQ(read(p), "old\n");
  EXPECT_TRUE(others({"a.csv"}).empty());
}

TEST_F(OutputFiles, SymlinkIsFollowedTargetReplacedLinkKept) {
  const fs::path target = dir_ / "target.json";
  const fs::path link = dir_ / "link.json";
  write(target, "old");
  fs::create_symlink("target.json", link);  // relative, resolved against the link's folder
  writeFileAtomically(link, "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(fs::read_symlink(link), fs::path("target.json"));
  EXPECT_EQ(read(target), "new");
  EXPECT_TRUE(others({"target.json", "link.json"}).empty());
}

TEST_F(OutputFiles, DanglingSymlinkCreatesItsTarget) {
  const fs::path link = dir_ / "link.json";
  fs::create_symlink(dir_ / "made.json", link);
  writeFileAtomically(link, "x");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(read(dir_ / "made.json"), "x");
}

TEST_F(OutputFiles, SymlinkLoopIsAnInputError) {
  fs::create_symlink(dir_ / "b", dir_ / "a");
  fs::create_symlink(dir_ / "a", dir_ / "b");
  EXPECT_THROW(AtomicFile(dir_ / "a"), InputError);
}

TEST_F(OutputFiles, DirectoryWhereAFileMustGoIsAnInputErrorBeforeAnythingIsWritten) {
  fs::create_directories(dir_ / "out.csv");
  try {
    AtomicFile f(dir_ / "out.csv");
    FAIL() << "no error for a directory target";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  // A symlink to a directory is the same.
  fs::create_symlink(dir_ / "out.csv", dir_ / "link.csv");
  EXPECT_THROW(AtomicFile(dir_ / "link.csv"), InputError);
  EXPECT_TRUE(fs::is_directory(dir_ / "out.csv"));
  EXPECT_THROW(AtomicFile(dir_ / "missing_folder" / "x.csv"), InputError);
}

TEST_F(OutputFiles, FifoIsWrittenIntoAndStaysAFifo) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);  // blocks until the writer opens
    std::stringstream s;
    s << in.rdbuf();
    received = s.str();
  });
  // The writer opens without blocking and fails if nobody reads: wait for the reader.
  bool written = false;
  for (int i = 0; i < 200 && !written; ++i) {
    try {
      writeFileAtomically(fifo, "through the pipe\n");
      written = true;
    } catch (const OutputError&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  reader.join();
  EXPECT_TRUE(written);
  EXPECT_EQ(received, "through the pipe\n");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_TRUE(others({"pipe"}).empty());
}

TEST_F(OutputFiles, FifoWithoutReaderFailsAtOnceInsteadOfHanging) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(writeFileAtomically(fifo, "x"), OutputError);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST_F(OutputFiles, CharacterDeviceIsWrittenIntoNeverReplaced) {
  // A null device node of our own (root can make one); else the system's /dev/null.
  fs::path dev = dir_ / "null";
  if (::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) dev = "/dev/null";
  writeFileAtomically(dev, "discarded");
  struct stat st {};
  ASSERT_EQ(::lstat(dev.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(major(st.st_rdev), 1u);
  EXPECT_EQ(minor(st.st_rdev), 3u);
  EXPECT_TRUE(others({"null"}).empty());
}

TEST_F(OutputFiles, FullDeviceIsAnOutputError) {
  struct stat st {};
  if (::stat("/dev/full", &st) != 0) GTEST_SKIP() << "no /dev/full";
  try {
    writeFileAtomically("/dev/full", std::string(100000, 'x'));
    FAIL() << "no error writing /dev/full";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
}

ssize_t failNoSpace(int, const void*, size_t) {
  errno = ENOSPC;
  return -1;
}
ssize_t failAfterSomeBytes(int fd, const void* p, size_t n) {
  static thread_local size_t total = 0;
  if (total > 1000) {
    errno = EIO;
    return -1;
  }
  const size_t k = std::min<size_t>(n, 7);  // short writes are fine ...
  total += k;
  return ::write(fd, p, k);
}
ssize_t writeNothing(int, const void*, size_t) { return 0; }

TEST_F(OutputFiles, WriteErrorsAreOutputErrorsAndLeaveTheOldFileAndNoTemporary) {
  const fs::path p = dir_ / "a.csv";
  write(p, "old\n");
  for (auto f : {&failNoSpace, &failAfterSomeBytes, &writeNothing}) {
    testing::setWriteFunction(f);
    EXPECT_THROW(writeFileAtomically(p, std::string(5000, 'y')), OutputError);
    testing::setWriteFunction(nullptr);
    EXPECT_EQ(read(p), "old\n");
    EXPECT_TRUE(others({"a.csv"}).empty());
  }
  // Short writes alone are completed.
  std::string big(600, 'z');
  testing::setWriteFunction([](int fd, const void* d, size_t n) {
    return ::write(fd, d, std::min<size_t>(n, 5));
  });
  writeFileAtomically(p, big);
  testing::setWriteFunction(nullptr);
  EXPECT_EQ(read(p), big);
}

TEST_F(OutputFiles, StagingRenamesAllAtTheEndInCommitOrder) {
  const fs::path a = dir_ / "run.csv", s = dir_ / "summary.csv";
  {
    OutputStaging staging;
    writeFileAtomically(a, "run");
    writeFileAtomically(s, "summary");
    EXPECT_FALSE(fs::exists(a));
    EXPECT_FALSE(fs::exists(s));
    // While staged, a plot reads the run's CSV from its temporary file.
    const fs::path readable = findReadablePath(a);
    EXPECT_NE(readable, a);
    EXPECT_EQ(read(readable), "run");
    staging.commitAll();
  }
  EXPECT_EQ(read(a), "run");
  EXPECT_EQ(read(s), "summary");
  EXPECT_TRUE(fs::last_write_time(a) <= fs::last_write_time(s));
  EXPECT_TRUE(others({"run.csv", "summary.csv"}).empty());
}

TEST_F(OutputFiles, StagingAbandonedLeavesNothing) {
  const fs::path a = dir_ / "run.csv";
  write(a, "old");
  {
    OutputStaging staging;
    writeFileAtomically(a, "new");
    writeFileAtomically(dir_ / "b.csv", "b");
    // ... the command fails here
  }
  EXPECT_EQ(read(a), "old");
  EXPECT_TRUE(others({"run.csv"}).empty());
}

pid_t deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST_F(OutputFiles, StaleTemporaryFilesOfDeadProcessesAreRemovedOnRewrite) {
  const fs::path p = dir_ / "a.csv";
  const std::string dead = "a.csv.tmp." + std::to_string(deadPid());
  const std::string alive = "a.csv.tmp." + std::to_string(::getppid());
  write(dir_ / dead, "partial");
  write(dir_ / alive, "someone else's");
  write(dir_ / "b.csv.tmp.1234567", "another output's");
  writeFileAtomically(p, "x");
  EXPECT_FALSE(fs::exists(dir_ / dead));
  EXPECT_TRUE(fs::exists(dir_ / alive));
  EXPECT_TRUE(fs::exists(dir_ / "b.csv.tmp.1234567"));
}

TEST_F(OutputFiles, SigintAndSigtermRemoveRegisteredTemporaryFiles) {
  for (int sig : {SIGINT, SIGTERM}) {
    const fs::path tmp = dir_ / ("x.csv.tmp.sig" + std::to_string(sig));
    const pid_t child = ::fork();
    if (child == 0) {
      TempFileGuard guard(tmp);
      std::ofstream(tmp) << "partial";
      ::raise(sig);
      ::_exit(0);  // not reached: the signal's default action ends the process
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_FALSE(fs::exists(tmp)) << "signal " << sig;
  }
}

TEST(CsvFields, QuotedAsRfc4180Needs) {
  EXPECT_EQ(quoteCsvField("plain"), "plain");
  EXPECT_EQ(quoteCsvField("fell at t = 1, below 0.3 m"), "\"fell at t = 1, below 0.3 m\"");
  EXPECT_EQ(quoteCsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(quoteCsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(quoteCsvField(""), "");
}

TEST_F(OutputFiles, CsvRowWithACommaKeepsItsColumnCount) {
  const fs::path p = dir_ / "t.csv";
  CsvWriter csv(p, {"status", "reason", "x[m]"});
  csv.rowCells({"fell", "trunk low, tilted", "1"});
  csv.commit();
  EXPECT_EQ(read(p), "status,reason,x[m]\nfell,\"trunk low, tilted\",1\n");
}

}  // namespace
}  // namespace trotlab
