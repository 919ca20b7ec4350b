#include "nurbsub/formats/atomic_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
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
  std::raise(sig);  // blocked until the handler returns, then the default action ends the process
}

// SIGXFSZ (a file size limit, `ulimit -f`): caught and nothing more, so that the write that
// crossed the limit fails with EFBIG and is reported as a write error naming the file.
extern "C" void ignore_file_size_signal(int) {}

// Every signal whose default action ends the process and that can be caught (SIGKILL and
// SIGSTOP cannot), SIGXFSZ aside.
std::vector<int> terminating_signals() {
  std::vector<int> s = {SIGHUP,  SIGINT,  SIGQUIT, SIGILL,  SIGTRAP,   SIGABRT, SIGBUS,  SIGFPE,
                        SIGUSR1, SIGSEGV, SIGUSR2, SIGPIPE, SIGALRM,   SIGTERM, SIGXCPU, SIGVTALRM,
                        SIGPROF, SIGIO,   SIGSYS};
#ifdef SIGSTKFLT
  s.push_back(SIGSTKFLT);
#endif
#ifdef SIGPWR
  s.push_back(SIGPWR);
#endif
  for (int r = SIGRTMIN; r <= SIGRTMAX; ++r) s.push_back(r);
  return s;
}

// Every signal waits while a temporary is created and registered (one arriving in between would
// leave the new file behind); the old mask comes back on destruction.
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old_);
  }
  ~SignalsHeld() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t old_;
};

// A temporary file beside the target, named after it with a unique suffix (mkstemp, so no
// existing file is ever opened); removed on destruction unless committed.
class TempFile {
 public:
  // `target`: the file to replace (a symlink's final target); `shown`: its name in messages.
  TempFile(const std::string& target, const std::string& shown)
      : target_(target), shown_(shown), name_(target + ".nurbsub-tmp-" + std::string(6, 'X')) {
    int created = 0;
    {
      SignalsHeld held;
      fd_ = ::mkstemp(name_.data());
      created = errno;
      if (fd_ >= 0) slot_ = register_temporary(name_.c_str());
    }
    if (fd_ < 0) fail("write", shown_, created);
    if (::fchmod(fd_, mode_for(target_)) != 0) {
      int err = errno;  // the destructor does not run for a throwing constructor
      ::close(fd_);
      ::unlink(name_.c_str());
      unregister_temporary(slot_);
      fail("write", shown_, err);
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
  [[noreturn]] void fail_here(int err) const { fail("write", shown_, err); }

  std::string target_, shown_, name_;
  int fd_ = -1;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;  // outlives file_: the destructor closes the stream first
  bool committed_ = false;
  int slot_ = -1;
};

// What an output path names once its symlinks are followed: a file to replace atomically (or to
// create), or a character device or FIFO, written through. Directories and other special files
// are refused (IoError naming `path`).
struct OutputTarget {
  std::string path;
  bool stream = false;
};

OutputTarget resolve_output(const std::string& path) {
  std::string at = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st;
    if (::lstat(at.c_str(), &st) != 0) return {at, false};  // new (or unreachable: mkstemp says why)
    if (S_ISLNK(st.st_mode)) {
      std::string link(std::size_t(st.st_size > 0 ? st.st_size : 255) + 1, '\0');
      const ssize_t n = ::readlink(at.c_str(), link.data(), link.size());
      if (n <= 0) fail("write", path, n < 0 ? errno : ENOENT);
      link.resize(std::size_t(n));
      // A relative link is relative to the directory holding it.
      const std::string dir = directory_of(at);
      at = link.front() == '/' || at.find('/') == std::string::npos ? link : dir + (dir == "/" ? "" : "/") + link;
      continue;
    }
    if (S_ISREG(st.st_mode)) return {at, false};
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return {at, true};
    const char* what = S_ISDIR(st.st_mode)    ? "it is a directory"
                       : S_ISBLK(st.st_mode)  ? "it is a block device"
                       : S_ISSOCK(st.st_mode) ? "it is a socket"
                                              : "it is a special file";
    throw IoError("cannot write " + path + ": " + what +
                  " (nurbsub writes regular files, character devices and FIFOs)");
  }
  fail("write", path, ELOOP);
}

// Runs a writer on a stream, reporting its failed writes (StreamWriteError) as write errors of
// the file shown as `shown`.
void run_writer(const std::function<void(std::FILE*)>& writer, std::FILE* f, const std::string& shown) {
  try {
    writer(f);
  } catch (const StreamWriteError& e) {
    fail("write", shown, e.error);
  }
}

// SIGPIPE held for this thread while a FIFO is written, so that a reader that goes away makes
// the write fail with EPIPE (reported, exit 5) instead of ending the process; one that arrived
// meanwhile is taken back before the old mask returns.
class PipeSignalHeld {
 public:
  PipeSignalHeld() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~PipeSignalHeld() {
    const struct timespec now {};
    while (::sigtimedwait(&pipe_, nullptr, &now) == SIGPIPE) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  PipeSignalHeld(const PipeSignalHeld&) = delete;
  PipeSignalHeld& operator=(const PipeSignalHeld&) = delete;

 private:
  sigset_t pipe_, old_;
};

// A character device or FIFO: written through as it is produced, never replaced. It cannot be
// taken back, so `before_commit` runs before anything is written (once it is open: a FIFO's
// reader then sees an empty output if the check refuses, instead of waiting for a writer).
void write_through(const OutputTarget& t, const std::string& shown, const std::function<void(std::FILE*)>& writer,
                   const std::function<void()>& before_commit) {
  PipeSignalHeld held;
  const int fd = ::open(t.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) fail("write", shown, errno);
  std::FILE* f = ::fdopen(fd, "wb");
  if (!f) {
    const int err = errno;
    ::close(fd);
    fail("write", shown, err);
  }
  std::vector<char> buffer(std::size_t(1) << 20);
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  try {
    if (before_commit) before_commit();
    run_writer(writer, f, shown);
  } catch (...) {
    std::fclose(f);
    throw;
  }
  errno = 0;
  int err = 0;
  if (std::fflush(f) != 0 || std::ferror(f)) err = errno ? errno : EIO;
  if (std::fclose(f) != 0 && err == 0) err = errno ? errno : EIO;
  if (err != 0) fail("write", shown, err);
}

}  // namespace

StreamWriteError::StreamWriteError(int err)
    : IoError(std::string("a write failed: ") + std::strerror(err)), error(err) {}

void remove_temporaries_on_signals() {
  struct sigaction sa {};
  sigemptyset(&sa.sa_mask);
  std::vector<int> signals = terminating_signals();
  signals.push_back(SIGXFSZ);
  for (int sig : signals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0) continue;
    // Only signals at their default action: an ignored one stays ignored (nohup), and a
    // handler someone else installed (a sanitizer's) stays in place.
    if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
    sa.sa_handler = sig == SIGXFSZ ? ignore_file_size_signal : remove_temporaries_and_reraise;
    ::sigaction(sig, &sa, nullptr);
  }
}

pid_t fork_without_temporaries() {
  SignalsHeld held;  // (restored in both processes)
  const pid_t child = ::fork();
  if (child == 0)
    for (auto& slot : live_temporaries) slot.store(nullptr);
  return child;
}

void check_output_path(const std::string& path) {
  if (path != "-") (void)resolve_output(path);
}

void write_file_atomic(const std::string& path, std::string_view content,
                       const std::function<void()>& before_commit) {
  const OutputTarget t = resolve_output(path);
  if (t.stream)
    return write_through(t, path, [&](std::FILE* f) {
      if (std::fwrite(content.data(), 1, content.size(), f) != content.size()) throw StreamWriteError(errno);
    }, before_commit);
  TempFile tmp(t.path, path);
  tmp.write_all(content);
  tmp.commit(before_commit);
}

void write_file_atomic(const std::string& path, const std::function<void(std::FILE*)>& writer,
                       const std::function<void()>& before_commit) {
  const OutputTarget t = resolve_output(path);
  if (t.stream) return write_through(t, path, writer, before_commit);
  TempFile tmp(t.path, path);
  run_writer(writer, tmp.stream(), path);
  tmp.commit(before_commit);
}

void write_output(const std::string& path, std::string_view content,
                  const std::function<void()>& before_commit) {
  if (path != "-") return write_file_atomic(path, content, before_commit);
  write_output(
      path,
      [&](std::FILE* f) {
        if (std::fwrite(content.data(), 1, content.size(), f) != content.size()) throw StreamWriteError(errno);
      },
      before_commit);
}

void write_output(const std::string& path, const std::function<void(std::FILE*)>& writer,
                  const std::function<void()>& before_commit) {
  if (path != "-") return write_file_atomic(path, writer, before_commit);
  if (before_commit) before_commit();
  run_writer(writer, stdout, "<stdout>");
  errno = 0;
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

TemporaryCopy::TemporaryCopy(std::string_view bytes, const std::string& suffix, const std::string& of) {
  const char* dir = std::getenv("TMPDIR");
  path_ = std::string(dir && *dir ? dir : "/tmp") + (of == "<stdin>" ? "/nurbsub-stdin-" : "/nurbsub-copy-") +
          std::string(6, 'X') + suffix;
  int fd = -1, err = 0;
  {
    SignalsHeld held;
    fd = ::mkstemps(path_.data(), int(suffix.size()));
    err = errno;
    if (fd >= 0) slot_ = register_temporary(path_.c_str());
  }
  if (fd < 0) throw IoError("cannot make a temporary copy of " + of + " in " + directory_of(path_) + ": " + std::strerror(err));
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      err = errno;
      ::close(fd);
      ::unlink(path_.c_str());
      unregister_temporary(slot_);
      throw IoError("cannot make a temporary copy of " + of + " in " + directory_of(path_) + ": " + std::strerror(err));
    }
    bytes.remove_prefix(std::size_t(n));
  }
  ::close(fd);
}

TemporaryCopy::~TemporaryCopy() {
  ::unlink(path_.c_str());
  unregister_temporary(slot_);
}

std::string read_file(const std::string& path) { return std::string(FileBytes(path).text()); }

}  // namespace nurbsub
