#pragma once
// Error classes shared by every layer. Each class maps to one process exit code so that
// scripts can tell a bad command line from a bad file from a failed check.
#include <stdexcept>
#include <string>

namespace nurbsub {

enum class ErrorKind : int {
  usage = 2,       // bad command line or options
  input = 3,       // malformed or inconsistent input data
  validation = 4,  // output failed a validity check
  io = 5,          // a file could not be read or written
  resource = 6,    // the job would exceed a resource limit
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }
  int exit_code() const noexcept { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

struct UsageError : Error {
  explicit UsageError(const std::string& w) : Error(ErrorKind::usage, w) {}
};
struct InputError : Error {
  explicit InputError(const std::string& w) : Error(ErrorKind::input, w) {}
};
struct ValidationError : Error {
  explicit ValidationError(const std::string& w) : Error(ErrorKind::validation, w) {}
};
struct IoError : Error {
  explicit IoError(const std::string& w) : Error(ErrorKind::io, w) {}
};
struct ResourceError : Error {
  explicit ResourceError(const std::string& w) : Error(ErrorKind::resource, w) {}
};

}  // namespace nurbsub
