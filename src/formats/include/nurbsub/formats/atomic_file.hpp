#pragma once
// Files written so that a reader never sees a half-written result: the content goes to a
// temporary file in the target's directory, is flushed to disk and then renamed over the target.
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

namespace nurbsub {

// Writes `content` to `path` atomically. On failure the target is left untouched, the temporary
// file is removed, and IoError names the path and the system's reason.
void write_file_atomic(const std::string& path, std::string_view content);

// Same, for big outputs: `writer` writes to a buffered FILE* on the temporary file. If `writer`
// throws, the temporary is removed and the exception is passed on unchanged.
void write_file_atomic(const std::string& path, const std::function<void(std::FILE*)>& writer);

// The whole content of a file. Throws IoError naming the path.
std::string read_file(const std::string& path);

}  // namespace nurbsub
