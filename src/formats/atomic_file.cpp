#include "nurbsub/formats/atomic_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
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

// The temporaries being written, for the signal handler: a fixed table of pointers to their
// names (lock-free atomics, so that the handler may read them), a slot per live temporary.
constexpr int kTempSlots = 16;
std::atomic<const char*> live_temporaries[kTempSlots];

int register_temporary(const char* name) {
  for (int i = 0; i < kTempSlots; ++i) {
    const char* expected = nullptr;
    if (live_temporaries[i].compare_exchange_strong(expected, name)) return i;
  }
  return -1;  // more at once than the table holds: such a one is not cleaned up on a signal
}

void unregister_temporary(int slot) {
  if (slot >= 0) live_temporaries[slot].store(nullptr);
}

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (auto& slot : live_temporaries)
    if (const char* name = slot.load()) ::unlink(name);  // async-signal-safe
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// A temporary file beside the target, named after it with a unique suffix (mkstemp, so no
// existing file is ever opened); removed on destruction unless committed.
class TempFile {
 public:
  explicit TempFile(const std::string& target)
      : target_(target), name_(target + ".nurbsub-tmp-" + std::string(6, 'X')) {
    // The signals whose handler removes temporaries wait while the file is created and
    // registered: one arriving in between would leave the new file behind.
    sigset_t block, old;
    sigemptyset(&block);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&block, sig);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    fd_ = ::mkstemp(name_.data());
    const int created = errno;
    if (fd_ >= 0) slot_ = register_temporary(name_.c_str());
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    if (fd_ < 0) fail("write", target_, created);
    if (::fchmod(fd_, mode_for(target_)) != 0) {
      int err = errno;  // the destructor does not run for a throwing constructor
      ::close(fd_);
      ::unlink(name_.c_str());
      unregister_temporary(slot_);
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
    unregister_temporary(slot_);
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

  void commit(const std::function<void()>& before_rename) {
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
    if (before_rename) before_rename();  // throws: the destructor removes the temporary
    if (std::rename(name_.c_str(), target_.c_str()) != 0) fail_here(errno);
    committed_ = true;
    unregister_temporary(slot_);
    slot_ = -1;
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
  int slot_ = -1;
};

}  // namespace

void remove_temporaries_on_signals() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0) continue;
    if (old.sa_handler == SIG_IGN) continue;  // e.g. nohup: keep ignoring it
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

void write_file_atomic(const std::string& path, std::string_view content,
                       const std::function<void()>& before_commit) {
  TempFile tmp(path);
  tmp.write_all(content);
  tmp.commit(before_commit);
}

void write_file_atomic(const std::string& path, const std::function<void(std::FILE*)>& writer,
                       const std::function<void()>& before_commit) {
  TempFile tmp(path);
  writer(tmp.stream());
  tmp.commit(before_commit);
}

void write_output(const std::string& path, std::string_view content,
                  const std::function<void()>& before_commit) {
  write_output(
      path,
      [&](std::FILE* f) {
        if (std::fwrite(content.data(), 1, content.size(), f) != content.size())
          fail("write", path == "-" ? "<stdout>" : path, errno);
      },
      before_commit);
}

void write_output(const std::string& path, const std::function<void(std::FILE*)>& writer,
                  const std::function<void()>& before_commit) {
  if (path != "-") return write_file_atomic(path, writer, before_commit);
  if (before_commit) before_commit();
  writer(stdout);
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) fail("write", "<stdout>", errno ? errno : EIO);
}

FileBytes::FileBytes(const std::string& path) {
  const bool standard_input = path == "-";
  const int fd = standard_input ? ::dup(STDIN_FILENO) : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("open", path, errno);
  struct stat st;
  const bool stat_ok = ::fstat(fd, &st) == 0;
  if (stat_ok && S_ISDIR(st.st_mode)) {
    ::close(fd);
    fail("read", path, EISDIR);
  }
  if (stat_ok && S_ISREG(st.st_mode) && st.st_size > 0) {
    const std::size_t size = std::size_t(st.st_size);
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p != MAP_FAILED) {
      ::madvise(p, size, MADV_SEQUENTIAL);  // read once, front to back: read ahead far
      map_ = p;
      size_ = size;
      ::close(fd);
      return;
    }
  }
  char chunk[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got > 0) {
      data_.append(chunk, std::size_t(got));
    } else if (got == 0) {
      break;
    } else if (errno != EINTR) {
      const int err = errno;
      ::close(fd);
      fail("read", path, err);
    }
  }
  ::close(fd);
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, size_);
}

std::string_view FileBytes::text() const {
  return map_ ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(data_);
}

std::string read_file(const std::string& path) { return std::string(FileBytes(path).text()); }

}  // namespace nurbsub
