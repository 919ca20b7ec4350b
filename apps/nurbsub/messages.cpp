#include "messages.hpp"

#include <unistd.h>

#include <cstdio>

namespace nurbsub::cli {

namespace {
bool progress_pending = false;
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

void show_progress(const std::string& text) {
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
  progress_pending = true;
}

void end_progress() {
  if (progress_pending) std::fprintf(stderr, "\r\033[K");
  progress_pending = false;
}

void print_line(const std::string& line) {
  end_progress();
  std::fprintf(stderr, "%s\n", line.c_str());
}

void note(const std::string& text) { print_line("nurbsub: note: " + text); }

void print_error(const std::string& text) { print_line("nurbsub: error: " + text); }

}  // namespace nurbsub::cli
