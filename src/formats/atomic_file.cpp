#include "nurbsub/formats/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {

namespace {

[[noreturn]] void fail(const char* action, const std::string& path, int err) {
  throw IoError(std::string("cannot ") + action + " " + path + ": " + std::strerror(err));
}

// mkstemp creates files with mode 0600; give the result the mode the target would get from a
// plain open(): its current mode if it exists, else 0666 less the umask. (Reading the umask sets
// it briefly: harmless for a command-line tool writing its outputs from one thread.)
mode_t mode_for(const std::string& target) {
  struct stat st;
  if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return st.st_mode & 07777;
  mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// The directory part of a path, for the fsync that makes the rename itself durable.
std::string directory_of(const std::string& path) {
  auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// A temporary file beside the target; removed on destruction unless committed.
class TempFile {
 public:
  explicit TempFile(const std::string& target) : target_(target), name_(target + ".tmp-" + std::string(6, 'X')) {
    fd_ = ::mkstemp(name_.data());
    if (fd_ < 0) fail("write", target_, errno);
    if (::fchmod(fd_, mode_for(target_)) != 0) {
      int err = errno;  // the destructor does not run for a throwing constructor
      ::close(fd_);
      ::unlink(name_.c_str());
      fail("write", target_, err);
    }
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (file_)
      std::fclose(file_);
    else if (fd_ >= 0)
      ::close(fd_);
    if (!committed_) ::unlink(name_.c_str());
  }

  void write_all(std::string_view content) {
    const char* p = content.data();
    std::size_t left = content.size();
    while (left > 0) {
      ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail_here(errno);
      }
      p += n;
      left -= std::size_t(n);
    }
  }

  std::FILE* stream() {
    buffer_.resize(std::size_t(1) << 20);
    file_ = ::fdopen(fd_, "wb");
    if (!file_) fail_here(errno);
    fd_ = -1;  // now owned by file_
    if (std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size()) != 0) fail_here(errno);
    return file_;
  }

  void commit() {
    if (file_) {
      errno = 0;
      if (std::fflush(file_) != 0 || std::ferror(file_)) fail_here(errno ? errno : EIO);
      if (::fsync(::fileno(file_)) != 0) fail_here(errno);
      std::FILE* f = file_;
      file_ = nullptr;
      if (std::fclose(f) != 0) fail_here(errno);
    } else {
      if (::fsync(fd_) != 0) fail_here(errno);
      int fd = fd_;
      fd_ = -1;
      if (::close(fd) != 0) fail_here(errno);
    }
    if (std::rename(name_.c_str(), target_.c_str()) != 0) fail_here(errno);
    committed_ = true;
    // Best effort: without it a crash right after could forget the rename.
    int dir = ::open(directory_of(target_).c_str(), O_RDONLY | O_DIRECTORY);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }

 private:
  [[noreturn]] void fail_here(int err) const { fail("write", target_, err); }

  std::string target_, name_;
  int fd_ = -1;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;  // outlives file_: the destructor closes the stream first
  bool committed_ = false;
};

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  TempFile tmp(path);
  tmp.write_all(content);
  tmp.commit();
}

void write_file_atomic(const std::string& path, const std::function<void(std::FILE*)>& writer) {
  TempFile tmp(path);
  writer(tmp.stream());
  tmp.commit();
}

std::string read_file(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) fail("read", path, errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) != 0) fail("read", path, errno);
  if (S_ISDIR(st.st_mode)) fail("read", path, EISDIR);
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(std::size_t(st.st_size));
  char buf[1 << 16];
  for (;;) {
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("read", path, errno);
    }
    if (n == 0) break;
    text.append(buf, std::size_t(n));
  }
  return text;
}

}  // namespace nurbsub
