#include "nurbsub/formats/mesh_files.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_om.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "mesh_text.hpp"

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

// The quad knot properties, the sharp features and the legacy grid knot string of a mesh
// OpenMesh's own reader made (it does not mark them persistent, so they would not be written
// again).
void make_other_knot_data_persistent(Mesh& m) {
  OpenMesh::MPropHandleT<std::string> legacy;
  if (m.get_property_handle(legacy, kLegacyKnotsProperty)) m.mproperty(legacy).set_persistent(true);
  OpenMesh::HPropHandleT<double> r;
  if (m.get_property_handle(r, kQuadRatioProperty)) m.property(r).set_persistent(true);
  OpenMesh::MPropHandleT<int> d;
  if (m.get_property_handle(d, kQuadDegreeProperty)) m.mproperty(d).set_persistent(true);
  OpenMesh::EPropHandleT<float> sharpness;
  if (m.get_property_handle(sharpness, kSharpnessProperty)) m.property(sharpness).set_persistent(true);
  OpenMesh::VPropHandleT<float> corner;
  if (m.get_property_handle(corner, kCornerProperty)) m.property(corner).set_persistent(true);
  for (const char* rule : {kBoundaryRuleProperty, kCreaseMethodProperty, kTriangleRuleProperty}) {
    OpenMesh::MPropHandleT<int> rule_handle;
    if (m.get_property_handle(rule_handle, rule)) m.mproperty(rule_handle).set_persistent(true);
  }
}

// OBJ, OFF and PLY go through our own parsers.
MeshText parse_file(const std::string& path, MeshFormat format) {
  const FileBytes file(path);
  switch (format) {
    case MeshFormat::obj:
      return parse_obj(file.text(), path);
    case MeshFormat::off:
      return parse_off(file.text(), path);
    default:
      return parse_ply(file.text(), path);
  }
}

// .om files older than version 2.2 (OpenMesh 8 and before) go through OpenMesh's own reader,
// in a child process: Debian's OpenMesh is built with assertions, and its reader aborts on
// some damaged files, or writes out of bounds on others. The child writes what it read as a
// 2.2 file, which the checked reader then reads, so OpenMesh's reader never runs in this
// process and a damaged file becomes an input error. (Properties OpenMesh creates for other
// names are not persistent, and so are not carried over.)
void read_older_om(const std::string& path, Mesh& m) {
  // Empty until the child writes it; one of the temporaries a signal removes.
  const TemporaryCopy copy_file({}, ".om", "'" + path + "'");
  const std::string& copy = copy_file.path();
  std::fflush(nullptr);
  const pid_t child = fork_without_temporaries();  // its handlers leave our files alone
  if (child == 0) {
    // Its complaints and its exit status stay its own; it dies by the default action of any
    // signal that stops it (not by a handler of ours, a sanitizer's or a fuzzer's).
    if (std::FILE* null = std::fopen("/dev/null", "w")) dup2(fileno(null), STDERR_FILENO);
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    Mesh older;
    OpenMesh::IO::Options opt;
    if (!OpenMesh::IO::read_mesh(older, path, opt)) _exit(1);
    make_knot_data_persistent(older);
    make_other_knot_data_persistent(older);
    std::FILE* f = std::fopen(copy.c_str(), "wb");
    try {
      if (!f) _exit(2);
      write_om_chunks(f, older);
    } catch (...) {
      _exit(2);
    }
    _exit(std::fclose(f) == 0 ? 0 : 2);
  }
  if (child < 0) throw IoError("cannot start a process to read '" + path + "': " + system_reason());
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw InputError(path + ": damaged .om file (OpenMesh's reader stopped on signal " +
                     std::to_string(WTERMSIG(status)) + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) == 1)
    throw InputError(path + ": OpenMesh cannot read it as a .om file");
  if (WEXITSTATUS(status) != 0)
    throw IoError("cannot write a temporary copy of '" + path + "' as .om version 2.2");
  try {
    if (read_om_chunks(copy, m) != OmRead::done) throw InputError("not version 2.2");
  } catch (const Error& e) {
    // The copy's name means nothing to the user: the file is what is damaged.
    std::string what = e.what();
    if (what.rfind(copy + ": ", 0) == 0) what.erase(0, copy.size() + 2);
    throw InputError(path + ": damaged .om file (as OpenMesh read it: " + what + ")");
  }
}

Mesh read_om(const std::string& path) {
  Mesh m;
  if (read_om_chunks(path, m) == OmRead::unsupported) {
    m = Mesh();  // (an empty mesh: a cheap copy)
    read_older_om(path, m);
  }
  try {
    check_links(m);  // the file's links, as stored: before any circulator follows them
    convert_legacy_knot_data(m);  // files written before the typed layout
    (void)read_sharp_features(m);  // their values: a negative sharpness, a rule out of range
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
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
  MeshText text = parse_file(path, format);
  return build_mesh(text, path);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const MeshFormat format = mesh_format(path);
  write_file_atomic(path, [&](std::FILE* f) { write_mesh(f, format, mesh); });
}

Surface load_mesh_surface(const std::string& path, const MeshDefaults& defaults) {
  const MeshFormat format = mesh_format(path);
  if (format != MeshFormat::om) {
    // Straight from the knot comment to the surface: the grid is recovered once, and no
    // properties are made only to be read back.
    MeshText text = parse_file(path, format);
    const Mesh mesh = build_plain_mesh(text, path);  // (takes the points)
    try {
      return text.knot_json.empty() ? mesh_to_surface(mesh, defaults)
                                    : grid_comment_surface(mesh, text.knot_json, LinkCheck::trusted);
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
