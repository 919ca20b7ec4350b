// Atomic writes: content lands whole or not at all, no temporary is left behind, and failures
// name the path.
#include "nurbsub/formats/atomic_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "nurbsub/kernel/errors.hpp"
#include <cstring>

namespace nurbsub {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/nurbsub-atomic-XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    dir_ = name;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(AtomicFile, NewFile_WritesContentAndLeavesNoTemporary) {
  write_file_atomic(path("out.json"), "hello\n");
  EXPECT_EQ(read_file(path("out.json")), "hello\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

TEST_F(AtomicFile, NewFile_GetsModeFromUmask) {
  const mode_t old = ::umask(022);
  write_file_atomic(path("m.txt"), "x");
  ::umask(old);
  struct stat st;
  ASSERT_EQ(::stat(path("m.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST_F(AtomicFile, ExistingFile_ReplacedAndModeKept) {
  write_file_atomic(path("out.txt"), "old content that is longer");
  ASSERT_EQ(::chmod(path("out.txt").c_str(), 0640), 0);
  write_file_atomic(path("out.txt"), "new");
  EXPECT_EQ(read_file(path("out.txt")), "new");
  struct stat st;
  ASSERT_EQ(::stat(path("out.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFile, MissingDirectory_ThrowsIoErrorNamingPath) {
  const std::string target = path("no-such-dir/out.json");
  try {
    write_file_atomic(target, "x");
    FAIL() << "no error";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(target), std::string::npos) << m;
    EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, TargetIsDirectory_RefusedAsADirectoryAndNothingMade) {
  fs::create_directory(dir_ / "sub");
  write_file_atomic(path("sub/keep"), "mine");
  for (const std::string& target : {path("sub"), path("sub/")}) {
    try {
      write_file_atomic(target, "x");
      FAIL() << "no error";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot write " + target + ": it is a directory"), std::string::npos)
          << e.what();
    }
    EXPECT_THROW(check_output_path(target), IoError);
  }
  EXPECT_EQ(entries(), std::vector<std::string>{"sub"});
  EXPECT_EQ(read_file(path("sub/keep")), "mine");
  EXPECT_NO_THROW(check_output_path(path("new.obj")));
  EXPECT_NO_THROW(check_output_path("-"));
}

// A chain of links, an absolute one to a relative one: the links stay, the final target gets
// the content and keeps its mode, and the temporary was beside it.
TEST_F(AtomicFile, SymlinkChain_FollowedToItsTargetAndLinksKept) {
  write_file_atomic(path("target.txt"), "old");
  ASSERT_EQ(::chmod(path("target.txt").c_str(), 0640), 0);
  fs::create_symlink("target.txt", dir_ / "l1");
  fs::create_symlink(dir_ / "l1", dir_ / "l2");
  write_file_atomic(path("l2"), "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "l2"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "l1"));
  EXPECT_EQ(fs::read_symlink(dir_ / "l1"), "target.txt");
  EXPECT_EQ(read_file(path("target.txt")), "new");
  struct stat st;
  ASSERT_EQ(::stat(path("target.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(entries(), (std::vector<std::string>{"l1", "l2", "target.txt"}));
}

// A relative link is relative to its own directory, not to the working directory.
TEST_F(AtomicFile, RelativeSymlinkInAnotherDirectory_ResolvedFromThatDirectory) {
  fs::create_directory(dir_ / "data");
  fs::create_directory(dir_ / "links");
  fs::create_symlink("../data/out.txt", dir_ / "links" / "out.txt");
  write_file_atomic(path("links/out.txt"), [](std::FILE* f) { std::fputs("through the link", f); });
  EXPECT_EQ(read_file(path("data/out.txt")), "through the link");
  EXPECT_TRUE(fs::is_symlink(dir_ / "links" / "out.txt"));
  EXPECT_EQ(fs::directory_iterator(dir_ / "data")->path().filename(), "out.txt");
}

TEST_F(AtomicFile, SymlinkLoop_IsAnIoErrorNamingTheLink) {
  fs::create_symlink("b", dir_ / "a");
  fs::create_symlink("a", dir_ / "b");
  try {
    write_file_atomic(path("a"), "x");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path("a")), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), (std::vector<std::string>{"a", "b"}));
}

// A FIFO is written through to its reader, as the content is produced, and stays a FIFO.
TEST_F(AtomicFile, Fifo_WrittenThroughAndKept) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    const int fd = ::open(path("fifo").c_str(), O_RDONLY);
    char buf[4096];
    for (ssize_t n; fd >= 0 && (n = ::read(fd, buf, sizeof buf)) > 0;) got.append(buf, std::size_t(n));
    if (fd >= 0) ::close(fd);
  });
  int calls = 0;
  write_file_atomic(
      path("fifo"), [](std::FILE* f) { for (int i = 0; i < 100000; ++i) std::fprintf(f, "%d\n", i); },
      [&] { ++calls; });
  reader.join();
  EXPECT_EQ(calls, 1);  // before anything is written: a FIFO cannot be taken back
  EXPECT_EQ(std::count(got.begin(), got.end(), '\n'), 100000);
  EXPECT_EQ(got.substr(0, 4), "0\n1\n");
  struct stat st;
  ASSERT_EQ(::lstat(path("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(entries(), std::vector<std::string>{"fifo"});
}

// A reader that goes away: EPIPE, a write error naming the FIFO (not a SIGPIPE).
TEST_F(AtomicFile, FifoWhoseReaderLeaves_IsAWriteErrorNamingIt) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  std::thread reader([&] {
    const int fd = ::open(path("fifo").c_str(), O_RDONLY);
    char buf[16];
    if (fd >= 0) {
      (void)::read(fd, buf, sizeof buf);
      ::close(fd);
    }
  });
  try {
    write_file_atomic(path("fifo"), [](std::FILE* f) {
      for (int i = 0; i < 10000000; ++i)
        if (std::fprintf(f, "%d\n", i) < 0) throw StreamWriteError(errno);
    });
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + path("fifo") + ": Broken pipe"), std::string::npos)
        << e.what();
  }
  reader.join();
  EXPECT_EQ(entries(), std::vector<std::string>{"fifo"});
}

// A character device (made here with /dev/full's numbers) is written through, never replaced;
// its error names it.
TEST_F(AtomicFile, CharacterDevice_WrittenThroughAndItsErrorNamed) {
  if (::mknod(path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
      ::mknod(path("full").c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "mknod of a character device is not permitted here: " << std::strerror(errno);
  write_file_atomic(path("null"), "discarded");
  write_file_atomic(path("null"), [](std::FILE* f) { std::fputs("discarded", f); });
  for (bool stream : {false, true}) {
    try {
      if (stream)
        write_file_atomic(path("full"), [](std::FILE* f) { std::fputs("no room", f); });
      else
        write_file_atomic(path("full"), "no room");
      FAIL() << "no error";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot write " + path("full") + ": No space left on device"),
                std::string::npos)
          << e.what();
    }
  }
  struct stat st;
  ASSERT_EQ(::lstat(path("null").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(entries(), (std::vector<std::string>{"full", "null"}));
}

// A writer's failed write (StreamWriteError) comes out as IoError naming the path.
TEST_F(AtomicFile, StreamWriteError_BecomesAnIoErrorNamingThePath) {
  try {
    write_file_atomic(path("out.obj"), [](std::FILE*) { throw StreamWriteError(ENOSPC); });
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + path("out.obj") + ": No space left on device");
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, TemporaryCopy_HoldsTheBytesUntilDestroyed) {
  std::string name;
  {
    const TemporaryCopy copy(std::string("OM\0bytes", 8), ".om");
    name = copy.path();
    EXPECT_EQ(name.substr(name.size() - 3), ".om");
    EXPECT_EQ(read_file(name), std::string("OM\0bytes", 8));
  }
  EXPECT_FALSE(fs::exists(name));
}

// A probe child (fork_without_temporaries) inherits the handlers of remove_temporaries_on_signals
// but not the parent's temporaries: a signal that ends the child leaves the parent's files, and
// the child dies by that signal. The same signal in the parent then removes them (the handlers
// were armed all along).
TEST_F(AtomicFile, ProbeChildEndedByASignal_LeavesTheParentsTemporaries) {
  EXPECT_EXIT(
      {
        ::setenv("TMPDIR", dir_.c_str(), 1);
        remove_temporaries_on_signals();
        const TemporaryCopy copy("bytes", ".om");
        const pid_t child = fork_without_temporaries();
        if (child == 0) {
          std::raise(SIGTERM);
          _exit(0);
        }
        int status = 0;
        while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
        }
        if (!WIFSIGNALED(status) || WTERMSIG(status) != SIGTERM) {
          std::fprintf(stderr, "the child did not die by SIGTERM\n");
          _exit(1);
        }
        if (!fs::exists(copy.path())) {
          std::fprintf(stderr, "the child's handler removed the parent's temporary\n");
          _exit(1);
        }
        std::raise(SIGTERM);
        _exit(0);
      },
      ::testing::KilledBySignal(SIGTERM), "");
  EXPECT_TRUE(entries().empty()) << "the parent's own handler removed its temporary";
}

TEST_F(AtomicFile, ThrowingCallback_TargetUntouchedAndNoTemporary) {
  write_file_atomic(path("keep.txt"), "original");
  auto writer = [](std::FILE* f) {
    std::fputs("partial output", f);
    throw std::runtime_error("generator failed");
  };
  EXPECT_THROW(write_file_atomic(path("keep.txt"), writer), std::runtime_error);
  EXPECT_EQ(read_file(path("keep.txt")), "original");
  EXPECT_EQ(entries(), std::vector<std::string>{"keep.txt"});
}

TEST_F(AtomicFile, BeforeCommit_RunsOnceTheContentIsWrittenAndCanStillRefuseIt) {
  write_file_atomic(path("keep.txt"), "original");
  // Called with the new content complete in the temporary and the target not yet replaced.
  int calls = 0;
  write_file_atomic(path("keep.txt"), "replaced", [&] {
    ++calls;
    EXPECT_EQ(read_file(path("keep.txt")), "original");
    const std::vector<std::string> names = entries();
    ASSERT_EQ(names.size(), 2u);
    const std::string tmp = names[0] == "keep.txt" ? names[1] : names[0];
    EXPECT_EQ(tmp.rfind("keep.txt.nurbsub-tmp-", 0), 0u) << tmp;
    EXPECT_EQ(read_file(path(tmp)), "replaced");
  });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(read_file(path("keep.txt")), "replaced");
  EXPECT_EQ(entries(), std::vector<std::string>{"keep.txt"});
  // A check that throws: nothing replaced, no temporary left, the exception passed on.
  auto refuse = [] { throw ValidationError("the result failed its check"); };
  EXPECT_THROW(write_file_atomic(path("keep.txt"), "refused", refuse), ValidationError);
  EXPECT_THROW(write_file_atomic(path("keep.txt"), [](std::FILE* f) { std::fputs("refused", f); }, refuse),
               ValidationError);
  EXPECT_THROW(write_output(path("new.txt"), "refused", refuse), ValidationError);
  EXPECT_EQ(read_file(path("keep.txt")), "replaced");
  EXPECT_EQ(entries(), std::vector<std::string>{"keep.txt"});
}

TEST_F(AtomicFile, CallbackWriter_LargeOutputComplete) {
  const std::size_t lines = 200000;
  write_file_atomic(path("big.txt"), [&](std::FILE* f) {
    for (std::size_t i = 0; i < lines; ++i) std::fprintf(f, "%zu 0.123456789\n", i);
  });
  const std::string text = read_file(path("big.txt"));
  EXPECT_EQ(std::size_t(std::count(text.begin(), text.end(), '\n')), lines);
  EXPECT_EQ(text.substr(0, 14), "0 0.123456789\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"big.txt"});
}

TEST_F(AtomicFile, ReadMissingFile_ThrowsIoErrorNamingPath) {
  try {
    read_file(path("absent.json"));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path("absent.json")), std::string::npos) << e.what();
  }
}

TEST_F(AtomicFile, ReadDirectory_ThrowsIoError) { EXPECT_THROW(read_file(dir_.string()), IoError); }

TEST_F(AtomicFile, BinaryContent_RoundTrips) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += char(i);
  write_file_atomic(path("b.bin"), bytes);
  EXPECT_EQ(read_file(path("b.bin")), bytes);
}

}  // namespace
}  // namespace nurbsub
