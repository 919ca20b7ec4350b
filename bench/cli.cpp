// End to end through the CLI (a separate process, its own --timings per phase), and the mesh
// file readers and writers in memory to file and back.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "bench.hpp"
#include "nurbsub/formats/mesh_files.hpp"

extern char** environ;

namespace bench {

using namespace nurbsub;

namespace {

struct CliRun {
  int status = -1;
  std::map<std::string, double> phases;
  double wall = 0;
  std::int64_t maxrss = -1;
  std::string err;
};

CliRun run_cli(const std::vector<std::string>& args) {
  CliRun out;
  int fd[2];
  if (pipe(fd) != 0) return out;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addclose(&fa, fd[0]);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 2);
  posix_spawn_file_actions_addclose(&fa, fd[1]);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& x : a) argv.push_back(x.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const double t0 = now_s();
  const int rc = posix_spawn(&pid, a[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fd[1]);
  char buf[4096];
  ssize_t got;
  while ((got = read(fd[0], buf, sizeof buf)) > 0) out.err.append(buf, std::size_t(got));
  close(fd[0]);
  if (rc != 0) return out;
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  out.wall = now_s() - t0;
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  out.maxrss = std::int64_t(ru.ru_maxrss) * 1024;
  std::istringstream in(out.err);
  std::string name, unit;
  double t;
  while (in >> name >> t >> unit)
    if (unit == "s") out.phases[name] = t;
  return out;
}

std::int64_t file_bytes(const std::string& p) {
  std::error_code ec;
  auto s = std::filesystem::file_size(p, ec);
  return ec ? 0 : std::int64_t(s);
}

}  // namespace

void job_cli(Runner& r, Index n) {
  if (r.child()) return;  // the CLI's own peak is read from wait4 in the parent
  if (r.settings().cli.empty()) {
    std::fprintf(stderr, "  cli: not built, skipped\n");
    return;
  }
  const std::string dir = r.settings().scratch;
  for (const char* ext : {"obj", "om"}) {
    const std::string in = dir + "/cli-in." + ext, out = dir + "/cli-out." + ext;
    save_mesh_surface(in, clamped_nonuniform(3, n, 77));
    const int trials = r.settings().quick ? 1 : 3;
    std::map<std::string, std::vector<double>> ph;
    std::vector<double> wall;
    std::int64_t rss = 0;
    bool ok = true;
    for (int k = 0; k < trials; ++k) {
      CliRun c = run_cli({r.settings().cli, "subdivide", in, "-o", out, "--timings", "--force"});
      if (c.status != 0) {
        r.fail(std::string("CLI subdivide .") + ext + " failed (exit " + std::to_string(c.status) + "): " + c.err);
        ok = false;
        break;
      }
      for (auto& [name, t] : c.phases) ph[name].push_back(t);
      wall.push_back(c.wall);
      rss = std::max(rss, c.maxrss);
    }
    if (!ok) continue;
    const Index no = 2 * n - 3;
    for (const char* phase : {"read", "subdivide", "validate", "write", "total", "process"}) {
      Record rec;
      rec.case_name = "cli";
      rec.impl = "nurbsub";
      rec.degree = 3;
      rec.grid = n;
      rec.variant = std::string(phase) + " (." + ext + ")";
      rec.out_points = no * no;
      rec.in_bytes = n * n * 24;
      rec.out_bytes = no * no * 24;
      std::vector<double> v = std::string(phase) == "process" ? wall : ph[phase];
      if (v.empty()) continue;
      rec.trials = int(v.size());
      rec.median_s = median(v);
      rec.min_s = *std::min_element(v.begin(), v.end());
      if (std::string(phase) == "read") rec.io_bytes = file_bytes(in);
      if (std::string(phase) == "write") rec.io_bytes = file_bytes(out);
      rec.no_peak = true;  // phases of one process: its peak is on the "process" record
      if (std::string(phase) == "process") {
        rec.peak_bytes = rss;
        rec.note = "wall time of the process; peak = its ru_maxrss";
      }
      if (std::string(phase) == "total") rec.note = "nurbsub subdivide IN -o OUT --timings";
      r.records().push_back(rec);
      std::fprintf(stderr, "  cli     %-24s median %.4g s\n", rec.variant.c_str(), rec.median_s);
    }
  }
}

// Mesh files: our writers and readers on the mesh of a subdivided 1024^2 grid (about 4M
// vertices), through the library (no process start, no fsync).
void job_io(Runner& r, Index n) {
  r.mark_baseline();
  const std::string dir = r.settings().scratch;
  const Surface s = subdivide(clamped_nonuniform(3, n, 78));
  const Mesh m = surface_to_mesh(s);
  const int trials = 3;
  for (auto [ext, fmt] : {std::pair{"obj", MeshFormat::obj}, std::pair{"off", MeshFormat::off},
                          std::pair{"om", MeshFormat::om}}) {
    const std::string path = dir + "/io." + ext;
    Record w;
    w.case_name = "cli";
    w.impl = "nurbsub";
    w.degree = 3;
    w.grid = n;
    w.variant = std::string("io write ") + ext;
    w.out_points = s.points.nu * s.points.nv;
    w.note = "write_mesh(FILE*) of a " + std::to_string(s.points.nu) + "^2 mesh with knot data";
    Record& wr = r.time(w, trials, [&] {
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (!f) throw std::runtime_error("cannot write " + path);
      write_mesh(f, fmt, m);
      std::fclose(f);
    }, {}, 0, true);
    wr.io_bytes = file_bytes(path);
    // The kernel is still writing the new file back to disk; let it finish (untimed), so that
    // the reads below are not timed against our own writeback.
    if (const int fd = ::open(path.c_str(), O_RDONLY); fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
    Record rd = w;
    rd.variant = std::string("io read ") + ext;
    rd.note = "read_mesh (with knot data)";
    // Constructed in place and freed outside the timing: assigning an OpenMesh mesh copies it
    // (it has no move assignment).
    std::unique_ptr<Mesh> held;
    Record& rr = r.time(
        rd, trials, [&] { held.reset(new Mesh(read_mesh(path))); }, [&] { held.reset(); });
    rr.io_bytes = file_bytes(path);
    if (r.checking() && held) {
      const Mesh& back = *held;
      const bool same = back.n_vertices() == m.n_vertices() && back.n_faces() == m.n_faces() &&
                        back.point(back.vertex_handle(12345 % unsigned(m.n_vertices()))) ==
                            m.point(m.vertex_handle(12345 % unsigned(m.n_vertices())));
      r.check("nurbsub", rd.variant, same ? "read back equal" : "READ BACK DIFFERS");
      if (!same) r.fail(std::string("mesh file round trip ") + ext);
    }
  }
}

}  // namespace bench
