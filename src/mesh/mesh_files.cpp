#include "mesh/mesh_files.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "mesh/mesh_om.hpp"
#include "mesh/mesh_text.hpp"

namespace nurbsub {

namespace {

std::string lower_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

std::string system_reason() { return std::strerror(errno); }

std::string read_whole_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw IoError("cannot open '" + path + "': " + system_reason());
  std::string data;
  char chunk[1 << 16];
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) data.reserve(std::size_t(size));
    std::rewind(f);
  }
  std::size_t got;
  while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) data.append(chunk, got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw IoError("cannot read '" + path + "': " + system_reason());
  return data;
}

// OBJ, OFF and PLY go through our own parsers.
MeshText parse_file(const std::string& path, MeshFormat format) {
  const std::string data = read_whole_file(path);
  switch (format) {
    case MeshFormat::obj:
      return parse_obj(data, path);
    case MeshFormat::off:
      return parse_off(data, path);
    default:
      return parse_ply(data, path);
  }
}

// OpenMesh's own reader, for the .om files ours leaves to it (older versions, normals and
// the like): into `m`, a fresh mesh.
void read_om_with_openmesh(const std::string& path, Mesh& m) {
  // Debian's OpenMesh is built with assertions, and its .om reader aborts on some damaged
  // files: read the file once in a child process first, so that a damaged file becomes an
  // input error instead of killing the program.
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    // The probe's complaints would only repeat the parent's; its exit status is the answer.
    if (std::FILE* null = std::fopen("/dev/null", "w")) dup2(fileno(null), STDERR_FILENO);
    Mesh probe;
    OpenMesh::IO::Options popt;
    const bool ok = OpenMesh::IO::read_mesh(probe, path, popt);
    _exit(ok ? 0 : 1);
  }
  if (child > 0) {
    int status = 0;
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFSIGNALED(status))
      throw InputError(path + ": damaged .om file (OpenMesh's reader stopped on signal " +
                       std::to_string(WTERMSIG(status)) + ")");
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
      throw InputError(path + ": OpenMesh cannot read it as a .om file");
  }
  // (If fork failed, read directly: the same as without the probe.) OpenMesh's complaints
  // about a file it still reads would only be noise on the user's terminal.
  OpenMesh::IO::Options opt;
  const bool err_was_enabled = omerr().is_enabled();
  omerr().disable();
  const bool ok = OpenMesh::IO::read_mesh(m, path, opt);
  if (err_was_enabled) omerr().enable();
  if (!ok) throw InputError(path + ": OpenMesh cannot read it as a .om file");
  make_knot_data_persistent(m);
}

Mesh read_om(const std::string& path) {
  Mesh m;
  if (read_om_chunks(path, m) == OmRead::unsupported) {
    m = Mesh();  // (an empty mesh: a cheap copy)
    read_om_with_openmesh(path, m);
  }
  return m;
}

}  // namespace

MeshFormat mesh_format(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".om") return MeshFormat::om;
  if (ext == ".ply") return MeshFormat::ply;
  throw UsageError("'" + path + "': unknown mesh format '" + ext +
                   "' (expected .obj, .off, .om or .ply)");
}

Mesh read_mesh(const std::string& path) {
  const MeshFormat format = mesh_format(path);
  if (format == MeshFormat::om) return read_om(path);
  return build_mesh(parse_file(path, format), path);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const MeshFormat format = mesh_format(path);
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw IoError("cannot write '" + tmp + "': " + system_reason());
  try {
    write_mesh(f, format, mesh);
  } catch (...) {
    std::fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  if (std::fclose(f) != 0) {
    const std::string reason = system_reason();
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + tmp + "': " + reason);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = system_reason();
    std::remove(tmp.c_str());
    throw IoError("cannot rename '" + tmp + "' to '" + path + "': " + reason);
  }
}

Surface load_mesh_surface(const std::string& path, const MeshDefaults& defaults) {
  const MeshFormat format = mesh_format(path);
  if (format != MeshFormat::om) {
    // Straight from the knot comment to the surface: the grid is recovered once, and no
    // properties are made only to be read back.
    const MeshText text = parse_file(path, format);
    const Mesh mesh = build_plain_mesh(text, path);
    try {
      return text.knot_json.empty() ? mesh_to_surface(mesh, defaults)
                                    : comment_to_surface(mesh, text.knot_json, LinkCheck::trusted);
    } catch (const MeshElementError& e) {
      throw locate(e, path, text);
    } catch (const InputError& e) {
      if (text.knot_json.empty()) throw InputError(path + ": " + e.what());
      std::ostringstream m;
      m << path << ':' << text.knot_line << ": " << e.what();
      throw InputError(m.str());
    }
  }
  const Mesh mesh = read_om(path);
  try {
    return mesh_to_surface(mesh, defaults);
  } catch (const MeshElementError& e) {
    throw MeshElementError(e.element, e.index, path + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

void save_mesh_surface(const std::string& path, const Surface& s) {
  write_mesh(path, surface_to_mesh(s));
}

}  // namespace nurbsub
