// Atomic writes: content lands whole or not at all, no temporary is left behind, and failures
// name the path.
#include "nurbsub/formats/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "nurbsub/kernel/errors.hpp"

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

TEST_F(AtomicFile, TargetIsDirectory_RenameFailsAndTemporaryRemoved) {
  fs::create_directory(dir_ / "sub");
  EXPECT_THROW(write_file_atomic(path("sub"), "x"), IoError);
  EXPECT_EQ(entries(), std::vector<std::string>{"sub"});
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
