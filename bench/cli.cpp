// End to end through the CLI (a separate process, its own --timings per phase), and the mesh
// file readers and writers in memory to file and back.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "bench.hpp"
#include "cc_match.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/kernel/memory.hpp"
#include "nurbsub/mesh/knot_properties.hpp"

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

// Runs args[0] (looked up on PATH when it has no slash) with stdout to /dev/null and stderr
// captured; wall time from spawn to exit, and the child's ru_maxrss from wait4.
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
  const int rc = posix_spawnp(&pid, a[0].c_str(), &fa, nullptr, argv.data(), environ);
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
  while (in >> name >> t >> unit) {
    if (unit == "s") out.phases[name] = t;
    // The program's own VmHWM: ru_maxrss of a posix_spawn'ed child also counts the parent's
    // high-water mark (the child shares the parent's memory until it execs).
    if (unit == "MB" && name == "peak") out.maxrss = std::int64_t(t * 1e6);
  }
  return out;
}

std::int64_t file_bytes(const std::string& p) {
  std::error_code ec;
  auto s = std::filesystem::file_size(p, ec);
  return ec ? 0 : std::int64_t(s);
}


Record cli_record(Index n, const std::string& impl, const std::string& variant) {
  Record rec;
  rec.case_name = "cli";
  rec.impl = impl;
  rec.degree = 3;
  rec.grid = n;
  rec.variant = variant;
  const Index no = 2 * n - 3;
  rec.out_points = no * no;
  rec.in_bytes = n * n * 24;
  rec.out_bytes = no * no * 24;
  rec.no_peak = true;
  return rec;
}

Record& push_times(Runner& r, Record rec, const std::vector<double>& v) {
  rec.trials = int(v.size());
  rec.median_s = median(v);
  rec.min_s = *std::min_element(v.begin(), v.end());
  r.records().push_back(rec);
  std::fprintf(stderr, "  cli     %-32s median %.4g s\n", rec.variant.c_str(), rec.median_s);
  return r.records().back();
}

}  // namespace

void job_cli(Runner& r, Index n) {
  if (r.child()) return;  // the CLI's own peak is read from wait4 in the parent
  if (r.settings().cli.empty()) {
    std::fprintf(stderr, "  cli: not built, skipped\n");
    return;
  }
  const std::string dir = r.settings().scratch;
  const int trials = r.settings().trials > 0 ? r.settings().trials : r.settings().quick ? 1 : 3;
  for (const char* ext : {"obj", "om"}) {
    const std::string in = dir + "/cli-in." + ext, out = dir + "/cli-out." + ext,
                      lib_out = dir + "/lib-out." + ext;
    save_mesh_surface(in, clamped_nonuniform(3, n, 77));
    std::map<std::string, std::vector<double>> ph;
    std::vector<double> wall, wall_unvalidated, lib_read, lib_write;
    std::int64_t rss = 0;
    bool ok = true;
    // The library's own reading of the input and writing of the output (write_mesh to a path:
    // the same atomic, fsync'd writer as the CLI's), in a fresh process as the CLI runs in,
    // alternating with the CLI runs so that both see the same machine. Each timed run starts
    // with the disk idle (sync, untimed): otherwise the writeback of the run before (400 MB)
    // competes with this run's own fsync.
    for (int k = 0; k < trials && ok; ++k) {
      ::sync();
      CliRun c = run_cli({r.settings().cli, "subdivide", in, "-o", out, "--timings", "--force"});
      if (c.status != 0) {
        r.fail(std::string("CLI subdivide .") + ext + " failed (exit " + std::to_string(c.status) + "): " + c.err);
        ok = false;
        break;
      }
      for (auto& [name, t] : c.phases) ph[name].push_back(t);
      wall.push_back(c.wall);
      rss = std::max(rss, c.maxrss);
      // The same run without validation: the validation runs beside the writing, so what it
      // costs is the difference of the two wall times, not its own time.
      ::sync();
      CliRun u = run_cli({r.settings().cli, "subdivide", in, "-o", out, "--force", "--no-validate"});
      if (u.status != 0) {
        r.fail(std::string("CLI subdivide --no-validate .") + ext + " failed (exit " + std::to_string(u.status) +
               "): " + u.err);
        ok = false;
        break;
      }
      wall_unvalidated.push_back(u.wall);
      ::sync();
      CliRun f = run_cli({r.settings().self, "--io-floor", in, lib_out});
      if (f.status != 0 || !f.phases.count("libread") || !f.phases.count("libwrite")) {
        r.fail(std::string("library read and write of .") + ext + " failed: " + f.err);
        ok = false;
        break;
      }
      lib_read.push_back(f.phases["libread"]);
      lib_write.push_back(f.phases["libwrite"]);
    }
    if (!ok) continue;
    const std::string x = std::string(" (.") + ext + ")";
    for (const char* phase : {"read", "subdivide", "validate", "write", "total"}) {
      if (ph[phase].empty()) continue;
      Record rec = cli_record(n, "nurbsub", phase + x);
      if (std::string(phase) == "read") rec.io_bytes = file_bytes(in);
      if (std::string(phase) == "write") rec.io_bytes = file_bytes(out);
      if (std::string(phase) == "total") rec.note = "nurbsub subdivide IN -o OUT --timings";
      push_times(r, rec, ph[phase]);
    }
    Record proc = cli_record(n, "nurbsub", "process" + x);
    proc.peak_bytes = rss;
    proc.note = "wall time of the process; peak = its VmHWM";
    const double process = push_times(r, proc, wall).median_s;
    Record unval = cli_record(n, "nurbsub", "process, no validation" + x);
    unval.note = "nurbsub subdivide IN -o OUT --no-validate";
    push_times(r, unval, wall_unvalidated);
    Record lr = cli_record(n, "nurbsub", "library read" + x);
    lr.io_bytes = file_bytes(in);
    lr.note = "read_mesh(IN), in a process of its own";
    const double read = push_times(r, lr, lib_read).median_s;
    Record lw = cli_record(n, "nurbsub", "library write" + x);
    lw.io_bytes = file_bytes(lib_out);
    lw.note = "write_mesh(OUT, mesh), in that process (atomic, fsync)";
    const double write = push_times(r, lw, lib_write).median_s;
    Record fl = cli_record(n, "nurbsub", "process / (library read + write)" + x);
    fl.trials = trials;
    fl.median_s = read + write;
    fl.note = "floor " + std::to_string(read + write).substr(0, 5) + " s; CLI process / floor = " +
              std::to_string(process / (read + write)).substr(0, 4);
    r.records().push_back(fl);
    std::fprintf(stderr, "  cli     %s: %s\n", fl.variant.c_str(), fl.note.c_str());
    std::error_code ec;
    for (const std::string& f : {in, out, lib_out}) std::filesystem::remove(f, ec);
  }
}

int io_floor(const std::string& in, const std::string& out) {
  try {
    // As in the CLI: no huge-page advice unless asked for (see docs/performance.md).
    if (!std::getenv("NURBSUB_HUGE_PAGES")) set_huge_pages(false);
    double t0 = now_s();
    std::unique_ptr<Mesh> input(new Mesh(read_mesh(in)));
    const double read = now_s() - t0;
    std::unique_ptr<Mesh> result(new Mesh(subdivide_mesh(*input, {}, {})));  // untimed
    input.reset();
    ::sync();
    t0 = now_s();
    write_mesh(out, *result);
    const double write = now_s() - t0;
    std::fprintf(stderr, "libread %.6f s\nlibwrite %.6f s\n", read, write);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "io-floor: %s\n", e.what());
    return 1;
  }
}

namespace {

// Where MeshLab's result lies against ours: positions matched by topology (cc_match), the
// largest distance over the bounding-box diagonal of ours.
std::string meshlab_deviation(Index n, const std::string& theirs_path, double& dev) {
  dev = -1;
  const CcMesh c = cc_mesh_of(read_mesh(theirs_path));
  const Surface s = uniform_torus(n);
  const Grid ours = subdivide(s).points;
  std::vector<double> placed;
  const std::string why = place_cc(n, c, placed);
  if (!why.empty()) return why;
  // By kind of point: grid node (2i, 2j) is a vertex point, (2i+1, 2j+1) a face point, the
  // others edge points.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, worst[3] = {0, 0, 0};
  const std::size_t side = std::size_t(2 * n);
  for (std::size_t p = 0; p < ours.coords.size() / 3; ++p) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double a = ours.coords[3 * p + std::size_t(k)], b = placed[3 * p + std::size_t(k)];
      lo[k] = std::min(lo[k], a);
      hi[k] = std::max(hi[k], a);
      d2 += (a - b) * (a - b);
    }
    const int kind = int((p / side) % 2 + (p % side) % 2);  // 0 vertex, 1 edge, 2 face point
    worst[kind] = std::max(worst[kind], d2);
  }
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  dev = std::sqrt(std::max({worst[0], worst[1], worst[2]})) / diag;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "matched by topology, max distance / bbox diagonal %.2g (vertex points %.2g, edge "
                "points %.2g, face points %.2g)",
                dev, std::sqrt(worst[0]) / diag, std::sqrt(worst[1]) / diag, std::sqrt(worst[2]) / diag);
  return buf;
}

}  // namespace

// MeshLab's Catmull-Clark filter through pymeshlab, file to file, one iteration, against ours
// (the CLI, degree 3 periodic, same file), on the uniform torus.
void job_meshlab(Runner& r, Index n) {
  if (r.child()) return;  // both are processes: their peaks come from wait4
  if (r.settings().cli.empty()) return;
  const std::string dir = r.settings().scratch;
  const std::string script = dir + "/meshlab_cc.py";
  std::FILE* f = std::fopen(script.c_str(), "w");
  if (!f) return;
  std::fputs(
      "import sys\n"
      "try:\n"
      "    import pymeshlab\n"
      "except ImportError:\n"
      "    sys.exit(3)\n"
      "if len(sys.argv) < 3:\n"
      "    sys.exit(0)\n"
      "ms = pymeshlab.MeshSet()\n"
      "ms.load_new_mesh(sys.argv[1])\n"
      "ms.meshing_surface_subdivision_catmull_clark(iterations=1)\n"
      "ms.save_current_mesh(sys.argv[2])\n"
      "for line in open('/proc/self/status'):\n"
      "    if line.startswith('VmHWM:'):\n"
      "        sys.stderr.write('peak %.1f MB\\n' % (int(line.split()[1]) * 1024 / 1e6))\n",
      f);
  std::fclose(f);
  if (run_cli({"python3", script}).status != 0) {
    std::fprintf(stderr, "  cli: pymeshlab not available (python3 -c 'import pymeshlab'), meshlab-cc skipped\n");
    return;
  }
  // The deviation on a small torus (faces far from planar) and on this one.
  std::vector<std::pair<Index, double>> devs;
  std::string check;
  for (Index m : {Index(16), n}) {
    const std::string in = dir + "/ml-in.obj", theirs = dir + "/ml-out.obj", ours = dir + "/ours-out.obj";
    save_mesh_surface(in, uniform_torus(m));
    const int trials = m == n ? (r.settings().trials > 0 ? r.settings().trials : r.settings().quick ? 1 : 3) : 1;
    std::vector<double> t_ml, t_ours;
    std::int64_t rss_ml = 0, rss_ours = 0;
    // MeshLab once per size (about 40 s at 1024^2, 7 times ours or more: one run settles a 5x
    // target and keeps the full benchmark under 10 minutes); ours after it, `trials` times.
    ::sync();
    CliRun ml_run = run_cli({"python3", script, in, theirs});
    if (ml_run.status != 0) {
      r.fail("meshlab-cc run failed (exit " + std::to_string(ml_run.status) + "): " + ml_run.err);
      return;
    }
    t_ml.push_back(ml_run.wall);
    rss_ml = ml_run.maxrss;
    for (int k = 0; k < trials; ++k) {
      ::sync();
      CliRun b = run_cli({r.settings().cli, "subdivide", in, "-o", ours, "--force", "--timings"});
      if (b.status != 0) {
        r.fail("nurbsub beside meshlab-cc failed (exit " + std::to_string(b.status) + "): " + b.err);
        return;
      }
      t_ours.push_back(b.wall);
      rss_ours = std::max(rss_ours, b.maxrss);
    }
    double dev = -1;
    const std::string c = meshlab_deviation(m, theirs, dev);
    check += (check.empty() ? "" : "; ") + std::to_string(m) + "^2: " + c;
    devs.push_back({m, dev});
    if (m == n) {
      Record ml;
      ml.case_name = "cli";
      ml.impl = "meshlab-cc";
      ml.degree = 3;
      ml.grid = n;
      ml.variant = "torus .obj -> .obj";
      ml.out_points = 4 * n * n;
      ml.no_peak = true;
      ml.io_bytes = file_bytes(theirs);
      ml.note = "python3: pymeshlab load, meshing_surface_subdivision_catmull_clark(iterations=1), save";
      Record& a = push_times(r, ml, t_ml);
      a.peak_bytes = rss_ml;
      a.check = check;
      Record us = ml;
      us.impl = "nurbsub";
      us.variant = "torus .obj -> .obj (beside meshlab-cc)";
      us.io_bytes = file_bytes(ours);
      us.note = "nurbsub subdivide IN -o OUT (degree 3, periodic)";
      us.check.clear();
      Record& b = push_times(r, us, t_ours);
      b.peak_bytes = rss_ours;
      std::fprintf(stderr, "  cli     meshlab-cc / ours: %.3g; %s\n", a.median_s / b.median_s, check.c_str());
    }
    std::error_code ec;
    for (const std::string& p : {in, theirs, ours}) std::filesystem::remove(p, ec);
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
