#pragma once
// Everything the program writes on stderr goes through these: a progress line (shown only on a
// terminal, rewritten in place) is ended before any other message, so that a note or an error
// never runs into it.
#include <string>

namespace nurbsub::cli {

// True when stderr is a terminal (progress is shown only there).
bool stderr_is_terminal();
// Replaces the pending progress line with `text` (no newline: the next one overwrites it).
void show_progress(const std::string& text);
// Erases a pending progress line, if any.
void end_progress();
// Ends a pending progress line, then writes `line` and a newline.
void print_line(const std::string& line);
// "nurbsub: note: TEXT" and "nurbsub: error: TEXT", through print_line.
void note(const std::string& text);
void print_error(const std::string& text);

}  // namespace nurbsub::cli
