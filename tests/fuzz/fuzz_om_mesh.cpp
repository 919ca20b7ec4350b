// libFuzzer target: the .om reader (ours, and OpenMesh's for what ours leaves to it), through to
// the surface the mesh describes (or, for quad knot data, the knot comment and the quad-mesh
// path). Anything malformed must be an InputError. The reader takes a
// path, so each input is written to one scratch file first.
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <pthread.h>
#include <unistd.h>

// The sanitizers' runtime, when it is linked in (weak: absent in plain builds).
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/quad/quad_level.hpp"

namespace {

// Files older than version 2.2 are read by OpenMesh in a child process, where its memory errors
// on damaged files are expected and contained: there they must end the child (an input
// error for us), not make libFuzzer record the input as a crash of this process.
void quiet_child() {
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
}
[[maybe_unused]] const int registered = pthread_atfork(nullptr, nullptr, quiet_child);

const std::string& scratch_path() {
  static const std::string path = [] {
    char name[] = "/tmp/nurbsub-fuzz-om-XXXXXX";
    const int fd = mkstemp(name);
    if (fd < 0) std::abort();
    close(fd);
    const std::string p = std::string(name) + ".om";
    std::rename(name, p.c_str());
    std::atexit([] { std::remove(scratch_path().c_str()); });
    return p;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) std::abort();
  try {
    const nurbsub::Mesh mesh = nurbsub::read_mesh(path);
    if (nurbsub::knot_kind(mesh) == nurbsub::KnotKind::quad) {
      // Quad knot data (any doubles, NaN included, in .om): encoded for a comment, or
      // refused; a small mesh subdivides, or is refused.
      (void)nurbsub::encode_knot_comment(mesh);
      if (mesh.n_faces() < 500) (void)nurbsub::subdivide_quad_mesh(mesh, {});
      return 0;
    }
    nurbsub::Surface s = nurbsub::mesh_to_surface(mesh);
    if (s.points.nu * s.points.nv < 4000) nurbsub::subdivide(s);
  } catch (const nurbsub::InputError&) {
  }
  return 0;
}
