#pragma once
// Files written so that a reader never sees a half-written result: the content goes to a
// temporary file in the target's directory (created by mkstemp, named TARGET.nurbsub-tmp- and six random characters,
// so no existing file is ever opened and concurrent writers never share one), is flushed to disk
// and then renamed over the target, keeping the target's permission bits. This is the one writer
// every output of the library goes through.
//
// Special outputs: a symlink is followed (through a chain of links, relative ones relative to
// the link's directory) and the replace happens beside its final target, so the link stays a
// link. A character device (/dev/null) or a FIFO is written through as the content is produced,
// never replaced; a failed write there is reported and nothing else is touched (a FIFO whose
// reader goes away is a write error, not a SIGPIPE). Directories, block devices and sockets are
// refused with IoError.
#include <sys/types.h>

#include <cstdio>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {

// Writes `content` to `path` atomically. On failure the target is left untouched, the temporary
// file is removed, and IoError names the path and the system's reason.
//
// `before_commit`, when given, is called once the content is written and flushed to disk, just
// before the temporary replaces the target: a last check that can still refuse the result (for
// example a validation that ran beside the writing). If it throws, the temporary is removed, the
// target is untouched and the exception is passed on unchanged. For a character device or FIFO,
// which cannot be taken back, it is called before anything is written.
void write_file_atomic(const std::string& path, std::string_view content,
                       const std::function<void()>& before_commit = {});

// Same, for big outputs: `writer` writes to a buffered FILE* on the temporary file. If `writer`
// throws, the temporary is removed and the exception is passed on unchanged, except for
// StreamWriteError, which becomes the IoError naming the path.
void write_file_atomic(const std::string& path, const std::function<void(std::FILE*)>& writer,
                       const std::function<void()>& before_commit = {});

// What a writer given a FILE* by these functions throws when a write to it fails (errno
// `error`): it does not know the file's name, and the function that gave it the stream rethrows
// it as IoError "cannot write PATH: reason".
struct StreamWriteError : IoError {
  explicit StreamWriteError(int err);
  int error;
};

// Throws the IoError write_file_atomic would for an output that can never be written (a
// directory, a block device, a socket), so that a program can refuse it before the work.
// Nothing for "-" (standard output) and for paths it cannot judge yet.
void check_output_path(const std::string& path);

// An output by name: write_file_atomic to a file, or straight to standard output for "-"
// (flushed; IoError names "<stdout>"). Standard output cannot be taken back, so there
// `before_commit` is called before anything is written.
void write_output(const std::string& path, std::string_view content,
                  const std::function<void()>& before_commit = {});
void write_output(const std::string& path, const std::function<void(std::FILE*)>& writer,
                  const std::function<void()>& before_commit = {});

// Makes every signal whose default action ends the process and that can be caught (SIGINT,
// SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGALRM, SIGUSR1, the real-time signals, SIGSEGV and the
// other fault signals, ...) remove the temporaries being written before the process ends as the
// signal would end it. SIGXFSZ (a file size limit, `ulimit -f`) is caught and ignored, so that
// the write crossing the limit fails with EFBIG: an IoError naming the file. Signals that are
// ignored stay ignored, and handlers installed before (a sanitizer's) stay. For programs: a
// library does not install signal handlers on its own. The target of an interrupted write is
// untouched.
void remove_temporaries_on_signals();

// fork() for a child that runs code of its own and ends with _exit (the probes that run a
// crash-prone reader apart: old .om files, STEP and IGES): the child starts with no temporaries
// registered, so that the handlers of remove_temporaries_on_signals it inherits remove none of
// this process's files when a signal ends it. Signals wait while the child forgets them, so none
// arrives in between. Returns what fork() returns.
pid_t fork_without_temporaries();

// A whole file's bytes, the one whole-file reader. A regular file is mapped read-only instead of
// copied: a large mesh file then costs no second copy and no fresh memory (which the kernel
// would have to zero): its pages are those of the page cache. Anything else (an empty file, a
// pipe such as standard input, a file that cannot be mapped) is read into memory. (As with any
// mapping, a file that another process truncates while it is read, or a disk error, ends the
// program with SIGBUS instead of an error.) "-" is standard input. Throws IoError naming the
// path (a directory included).
class FileBytes {
 public:
  explicit FileBytes(const std::string& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view text() const;

 private:
  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::string data_;
};

// A copy of some bytes in a new file of the temporary directory, for readers that read by name
// (OCCT's, the .om reader) given standard input, and for the .om version 2.2 copy of an older
// file. Removed on destruction, and by the handlers of remove_temporaries_on_signals. Its name
// ends in `suffix` (an extension); `of` names what it copies in the message of the IoError
// thrown if it cannot be made.
class TemporaryCopy {
 public:
  TemporaryCopy(std::string_view bytes, const std::string& suffix, const std::string& of = "<stdin>");
  ~TemporaryCopy();
  TemporaryCopy(const TemporaryCopy&) = delete;
  TemporaryCopy& operator=(const TemporaryCopy&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

// The whole content of a file as a string (FileBytes, copied). Throws IoError naming the path.
std::string read_file(const std::string& path);

}  // namespace nurbsub
