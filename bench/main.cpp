// nurbsub-bench: measures nurbsub and its peers in one run, on the same inputs, checks that the
// outputs agree, and prints the times, the ratios and the peak memory.
//
//   nurbsub-bench                 the full run (docs/performance.md)
//   nurbsub-bench --quick         the smoke size (ctest: bench_quick)
//   nurbsub-bench --json FILE     also write the records as JSON
//   nurbsub-bench --only kernel,torus,...   some cases only (kernel, occt, torus, mesh, quadmesh, creased, cli, io)
//   nurbsub-bench --trials N --threads T --no-peak
//   (internal: --child KEY for a stage's peak memory, --io-floor IN OUT for the cli case)
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "bench.hpp"
#include "peers.hpp"
#include "quadmesh.hpp"

#ifndef NURBSUB_BENCH_FLAGS
#define NURBSUB_BENCH_FLAGS "?"
#endif

using namespace bench;

namespace {

struct Plan {
  std::vector<int> degrees;
  std::vector<Index> kernel_grids, torus_grids, mesh_grids;
  Index cli_grid = 1024, io_grid = 1024;
};

std::vector<Index> g_grids;
std::vector<int> g_degrees;

Plan make_plan(const Settings& s) {
  Plan p;
  p.degrees = {2, 3, 5, 7};
  if (s.quick) {
    p.kernel_grids = {24, 48};
    p.torus_grids = {16, 32};
    p.mesh_grids = {16};
    p.cli_grid = 32;
    p.io_grid = 32;
  } else {
    p.kernel_grids = {256, 1024, 2048};
    p.torus_grids = {256, 1024, 2048};
    p.mesh_grids = {256, 1024};
  }
  if (!g_grids.empty()) p.kernel_grids = p.torus_grids = p.mesh_grids = g_grids;
  if (!g_degrees.empty()) p.degrees = g_degrees;
  return p;
}

bool wanted(const Settings& s, const std::string& c) {
  return s.only.empty() || std::find(s.only.begin(), s.only.end(), c) != s.only.end();
}

// Runs one job: its stages are timed, then each stage's peak is measured in a child.
void run(Runner& r, const std::function<void(Runner&)>& job) {
  const std::size_t first = r.records().size();
  try {
    job(r);
  } catch (const std::exception& e) {
    r.fail(std::string("job threw: ") + e.what());
  }
  r.measure_peaks(first);
}

// A child process runs the job that owns one stage.
int run_child(Runner& r, const StageKey& k) {
  r.set_child(k);
  const std::string& c = k.case_name;
  const std::string& i = k.impl;
  if (c == "kernel" && i == "nurbsub" && k.threads > 1) job_kernel_threads(r, k.degree, k.grid);
  else if (c == "kernel" && i == "nurbsub") job_kernel(r, k.degree, k.grid);
  else if (c == "kernel" && i == "memcpy") job_floor(r, k.degree, k.grid);
  else if (c == "kernel" && i == "occt") job_occt(r, k.degree, k.grid);
  else if (c == "torus" && i == "nurbsub") job_torus(r, k.grid);
  else if (c == "torus") job_opensubdiv(r, k.grid);
  else if (c == "mesh" && i == "openmesh-cc") job_openmesh(r, k.grid);
  else if (c == "mesh" && i == "cgal-cc") job_cgal(r, k.grid);
  else if (c == "mesh") job_mesh_ours(r, k.grid);
  else if (c == "cli" && k.variant.rfind("io ", 0) == 0) job_io(r, k.grid);
  else if (c == "cli") job_cli(r, k.grid);
  return 0;  // no PEAK line: the stage was not reached
}

// ---------------------------------------------------------------------------------------------
// Reporting.

std::string read_first(const char* path, const char* key) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) {
      auto p = line.find(':');
      std::string v = p == std::string::npos ? line : line.substr(p + 1);
      while (!v.empty() && v.front() == ' ') v.erase(v.begin());
      return v;
    }
  return "?";
}

std::string loadavg() {
  std::string load = "?";
  std::ifstream("/proc/loadavg") >> load;
  return load;
}

std::string g_load_at_start = "?";

std::string machine() {
  std::ostringstream m;
  utsname u{};
  uname(&u);
  m << "- machine: " << read_first("/proc/cpuinfo", "model name") << ", "
    << std::thread::hardware_concurrency() << " cores, L1d " << sysconf(_SC_LEVEL1_DCACHE_SIZE) / 1024
    << " KB, L2 " << sysconf(_SC_LEVEL2_CACHE_SIZE) / 1024 << " KB, L3 "
    << sysconf(_SC_LEVEL3_CACHE_SIZE) / 1024 / 1024 << " MB (as reported), "
    << read_first("/proc/meminfo", "MemTotal") << " RAM, Linux " << u.release
    << "; THP: " << [] {
         std::string t = "?";
         std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
         std::getline(f, t);
         return t;
       }() << "\n";
  m << "- compiler: GCC " << __VERSION__ << ", -std=c++20 " << NURBSUB_BENCH_FLAGS
    << "; library kernels: "
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    << (__builtin_cpu_supports("avx2") ? "AVX2 versions selected at run time" : "SSE2 baseline versions selected")
#else
    << "portable versions"
#endif
    << ", no FMA\n";
  m << "- peers: " << peer_versions() << "\n";
  m << "- load average (1 min) at start: " << g_load_at_start
    << " (the machine is shared: others' jobs compete for the 2 cores)\n";
  return m.str();
}

std::string today() {
  std::time_t t = std::time(nullptr);
  char b[64];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M %Z", std::localtime(&t));
  return b;
}

const Record* find(const std::vector<Record>& rs, const std::string& c, const std::string& impl,
                   const std::string& variant, int degree, Index grid, int threads = 1) {
  for (auto& r : rs)
    if (r.case_name == c && r.impl == impl && r.variant == variant && r.degree == degree &&
        r.grid == grid && r.threads == threads)
      return &r;
  return nullptr;
}

std::string fmt_time(const Record* r) {
  if (!r) return "-";
  char b[32];
  const double t = r->median_s;
  if (t < 1e-3) std::snprintf(b, sizeof b, "%.1f us", t * 1e6);
  else if (t < 1) std::snprintf(b, sizeof b, "%.2f ms", t * 1e3);
  else std::snprintf(b, sizeof b, "%.2f s", t);
  return b;
}
std::string fmt_ratio(const Record* a, const Record* b) {
  if (!a || !b || b->median_s <= 0) return "-";
  char s[32];
  const double x = a->median_s / b->median_s;
  std::snprintf(s, sizeof s, x < 10 ? "%.2f" : "%.0f", x);
  return s;
}
std::string fmt_mb(std::int64_t b) {
  if (b < 0) return "-";
  char s[32];
  std::snprintf(s, sizeof s, "%.1f", double(b) / 1e6);
  return s;
}
std::string fmt(double x, const char* f = "%.2f") {
  char s[32];
  std::snprintf(s, sizeof s, f, x);
  return s;
}

struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
  void print(std::ostream& o) const {
    std::vector<std::size_t> w(head.size());
    for (std::size_t c = 0; c < head.size(); ++c) w[c] = head[c].size();
    for (auto& r : rows)
      for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
    auto line = [&](const std::vector<std::string>& r) {
      o << "|";
      for (std::size_t c = 0; c < head.size(); ++c) {
        std::string v = c < r.size() ? r[c] : "";
        o << " " << v << std::string(w[c] - v.size(), ' ') << " |";
      }
      o << "\n";
    };
    line(head);
    o << "|";
    for (std::size_t c = 0; c < head.size(); ++c) o << std::string(w[c] + 2, '-') << "|";
    o << "\n";
    for (auto& r : rows) line(r);
  }
};

struct Target {
  std::string what, measured;
  int met = -1;  // 1 met, 0 missed, -1 not measured, -2 not measurable (cores busy)
};

void report(std::ostream& o, const std::vector<Record>& rs, const Plan& p, const Settings& s,
            double wall) {
  std::vector<Target> targets;
  o << "\n## nurbsub-bench " << (s.quick ? "--quick " : "") << "(" << today() << ")\n\n";
  o << machine() << "\n";
  o << "Times are medians over the trials shown; ratios are of medians measured in this one "
       "process. Peak memory: resident-set high-water mark of a child process running the "
       "stage once (its input included), minus its resident set before the input was "
       "built.\n\n";

  // 1. Kernel.
  o << "### 1 and 5. Kernel (one level, tensor product, clamped non-uniform knots, 3D points) and its floor\n\n"
       "`nurbsub` = plan both directions + fused tensor pass into an existing output grid "
       "(`of which plan`: the planning alone); `new output` = the same, the call allocating the "
       "output; `memcpy` = copying the output's bytes into memory touched before; `first touch` "
       "= malloc + memset + free of the output's bytes (THP: with madvise(MADV_HUGEPAGE), as "
       "apply_tensor does for new outputs); `subdivide()` = the public Surface API; `before` = "
       "the previous two-pass implementation, planning included; `speedup` = 1 thread over T "
       "threads, from trials alternating between the two.\n\n";
  Table k;
  k.head = {"d", "grid", "out pts", "nurbsub", "ns/pt", "of which plan", "new output",
            std::to_string(s.threads) + " threads", "speedup", "memcpy", "first touch (THP)",
            "ours/memcpy", "subdivide()", "before", "before/ours", "peak MB", "peak/(in+out)"};
  double worst_ratio = 0, worst_ratio_big = 0, worst_speedup = 1e9, worst_peak = 0, least_cores = 1e9;
  double best_speedup = 0;
  std::string worst_ratio_at, worst_speedup_at, worst_peak_at;
  std::map<int, std::vector<double>> ns_by_degree;  // per grid
  for (int d : p.degrees)
    for (Index n : p.kernel_grids) {
      const Record* ours = find(rs, "kernel", "nurbsub", "", d, n);
      if (!ours) continue;
      const Record* fresh = find(rs, "kernel", "nurbsub", "new-output", d, n);
      const Record* thr = find(rs, "kernel", "nurbsub", "", d, n, s.threads);
      const Record* paired = find(rs, "kernel", "nurbsub", "paired with " + std::to_string(s.threads) + " threads", d, n);
      const Record* mc = find(rs, "kernel", "memcpy", "", d, n);
      const Record* ft = find(rs, "kernel", "memcpy", "first-touch", d, n);
      const Record* fth = find(rs, "kernel", "memcpy", "first-touch THP", d, n);
      const Record* pl = find(rs, "kernel", "nurbsub", "plan only", d, n);
      const Record* api = find(rs, "kernel", "nurbsub", "subdivide()", d, n);
      const Record* before = find(rs, "kernel", "nurbsub", "two-pass (before)", d, n);
      const double ns = ours->median_s / double(ours->out_points) * 1e9;
      // Across sizes, the trials that went round the sizes are the fair comparison.
      const Record* inter = find(rs, "kernel", "nurbsub", "sizes interleaved", d, n);
      ns_by_degree[d].push_back(inter ? inter->median_s / double(inter->out_points) * 1e9 : ns);
      const std::string touch = fmt_time(ft) + " (" + fmt_time(fth) + ")";
      const double peak_ratio =
          ours->peak_bytes > 0 ? double(ours->peak_bytes) / double(ours->in_bytes + ours->out_bytes) : -1;
      k.rows.push_back({std::to_string(d), std::to_string(n) + "^2", std::to_string(ours->out_points),
                        fmt_time(ours), fmt(ns, "%.2f"), fmt_time(pl), fmt_time(fresh), fmt_time(thr),
                        fmt_ratio(paired, thr), fmt_time(mc), touch, fmt_ratio(ours, mc),
                        fmt_time(api), fmt_time(before), fmt_ratio(before, ours),
                        fmt_mb(ours->peak_bytes), peak_ratio > 0 ? fmt(peak_ratio) : "-"});
      if (mc && n >= 1024 && ours->median_s / mc->median_s > worst_ratio_big)
        worst_ratio_big = ours->median_s / mc->median_s,
        worst_ratio_at = "d=" + std::to_string(d) + " " + std::to_string(n) + "^2";
      if (mc) worst_ratio = std::max(worst_ratio, ours->median_s / mc->median_s);
      if (thr && paired && n >= 1024) {
        least_cores = std::min(least_cores, thr->cores);
        best_speedup = std::max(best_speedup, paired->median_s / thr->median_s);
      }
      if (thr && paired && n >= 1024 && paired->median_s / thr->median_s < worst_speedup)
        worst_speedup = paired->median_s / thr->median_s,
        worst_speedup_at = "d=" + std::to_string(d) + " " + std::to_string(n) + "^2";
      if (peak_ratio > worst_peak)
        worst_peak = peak_ratio, worst_peak_at = "d=" + std::to_string(d) + " " + std::to_string(n) + "^2";
    }
  k.print(o);
  for (auto& r : rs)
    if (r.case_name == "kernel" && r.threads > 1)
      o << "\n- " << r.threads << " threads, d=" << r.degree << " " << r.grid << "^2: " << r.note
        << "; speedup of the fastest trials " << fmt(find(rs, "kernel", "nurbsub", "paired with " + std::to_string(r.threads) + " threads", r.degree, r.grid)->min_s / r.min_s);
  for (int d : p.degrees) {
    std::string line;
    for (Index n : p.kernel_grids)
      if (const Record* inter = find(rs, "kernel", "nurbsub", "sizes interleaved", d, n))
        line += (line.empty() ? "" : ", ") + std::to_string(n) + "^2 " +
                fmt(inter->median_s / double(inter->out_points) * 1e9, "%.2f") + " ns";
    if (!line.empty())
      o << "\n- time per output point, trials going round the sizes, d=" << d << ": " << line;
  }
  for (auto& r : rs)
    if (r.case_name == "kernel" && !r.check.empty())
      o << "\n- check d=" << r.degree << " " << r.grid << "^2 " << r.impl
        << (r.threads > 1 ? " (" + std::to_string(r.threads) + " threads)" : "") << ": " << r.check;
  o << "\n\n";
  if (worst_ratio_big > 0)
    targets.push_back({"kernel, d <= 7, 1024^2 and 2048^2: at most 2x memcpy of its output",
                       "worst " + fmt(worst_ratio_big) + "x (" + worst_ratio_at + ")",
                       worst_ratio_big <= 2 ? 1 : 0});
  if (worst_speedup < 1e9) {
    Target t{"kernel with " + std::to_string(s.threads) + " threads: at least 1.7x over 1 thread",
             "worst " + fmt(worst_speedup) + "x (" + worst_speedup_at + "), best " + fmt(best_speedup) +
                 "x; cores obtained by the threaded trials: at least " + fmt(least_cores),
             worst_speedup >= 1.7 ? 1 : 0};
    // With another job holding a core, no speedup is possible: say so rather than "missed".
    if (t.met == 0 && least_cores < 0.85 * s.threads) t.met = -2;
    targets.push_back(t);
  }
  if (worst_peak > 0)
    targets.push_back({"peak memory of a one-level run at most 1.3x input plus output",
                       "worst " + fmt(worst_peak) + "x (" + worst_peak_at + ")", worst_peak <= 1.3 ? 1 : 0});
  {
    double spread = 0;
    std::string at;
    for (auto& [d, v] : ns_by_degree) {
      if (v.size() < 2) continue;
      const double x = *std::max_element(v.begin(), v.end()) / *std::min_element(v.begin(), v.end()) - 1;
      if (x > spread) spread = x, at = "d=" + std::to_string(d);
    }
    if (!ns_by_degree.empty() && ns_by_degree.begin()->second.size() >= 2)
      targets.push_back({"time per output point flat (within 15%) across grid sizes (trials going round the sizes)",
                         "worst spread " + fmt(100 * spread, "%.0f") + "% (" + at + ")", spread <= 0.15 ? 1 : 0});
    // Growth with the degree: time per point relative to the lowest degree, against d / d0.
    if (ns_by_degree.size() >= 2) {
      const int d0 = ns_by_degree.begin()->first;
      double worst = 0;
      std::string wat;
      for (auto& [d, v] : ns_by_degree) {
        if (d == d0) continue;
        for (std::size_t g = 0; g < v.size() && g < ns_by_degree[d0].size(); ++g) {
          const double growth = v[g] / ns_by_degree[d0][g], linear = double(d) / double(d0);
          if (growth / linear > worst) worst = growth / linear, wat = "d=" + std::to_string(d);
        }
      }
      targets.push_back({"growth with d at most linear (time per point at d over d=" + std::to_string(d0) +
                             ", divided by d/" + std::to_string(d0) + ")",
                         "worst " + fmt(worst) + " (" + wat + ")", worst <= 1 ? 1 : 0});
    }
  }

  // 2. OCCT.
  o << "### 2. OCCT exact knot insertion (Geom_BSplineSurface::InsertUKnots + InsertVKnots), same "
       "surfaces and knots\n\n";
  Table oc;
  oc.head = {"d", "grid", "OCCT", "trials", "nurbsub", "OCCT/ours", "check", "peak MB (OCCT)"};
  double worst_occt = 1e18;
  std::string worst_occt_at;
  bool occt_any = false;
  for (int d : p.degrees)
    for (Index n : p.kernel_grids) {
      const Record* occ = find(rs, "kernel", "occt", "", d, n);
      const Record* ours = find(rs, "kernel", "nurbsub", "", d, n);
      if (!occ) continue;
      if (occ->trials == 0) {
        oc.rows.push_back({std::to_string(d), std::to_string(n) + "^2", "skipped", "0", fmt_time(ours), "-",
                           occ->note, "-"});
        continue;
      }
      occt_any = true;
      oc.rows.push_back({std::to_string(d), std::to_string(n) + "^2", fmt_time(occ), std::to_string(occ->trials),
                         fmt_time(ours), fmt_ratio(occ, ours), occ->check, fmt_mb(occ->peak_bytes)});
      if (ours && occ->median_s / ours->median_s < worst_occt)
        worst_occt = occ->median_s / ours->median_s,
        worst_occt_at = "d=" + std::to_string(d) + " " + std::to_string(n) + "^2";
    }
  oc.print(o);
  o << "\n";
  if (occt_any)
    targets.push_back({"at least 10x faster than OCCT's exact knot insertion, every degree",
                       "worst " + fmt(worst_occt, "%.0f") + "x (" + worst_occt_at + ")", worst_occt >= 10 ? 1 : 0});

  // 3. Torus.
  o << "### 3. Uniform closed torus, degree 3 = one Catmull-Clark level: OpenSubdiv 3.5 (Far)\n\n"
       "`refine` = TopologyRefinerFactory::Create + RefineUniform(1); `interpolate` = "
       "PrimvarRefinerReal<double>::Interpolate into a buffer allocated before.\n\n";
  Table to;
  to.head = {"grid", "nurbsub", "new output", "OSD refine", "OSD interpolate", "interpolate/ours",
             "(refine+interp)/ours", "check", "peak MB ours", "peak MB OSD"};
  double worst_osd = 1e18;
  std::string worst_osd_at;
  for (Index n : p.torus_grids) {
    const Record* ours = find(rs, "torus", "nurbsub", "", 3, n);
    if (!ours) continue;
    const Record* fresh = find(rs, "torus", "nurbsub", "new-output", 3, n);
    const Record* ref = find(rs, "torus", "opensubdiv-refine", "", 3, n);
    const Record* in = find(rs, "torus", "opensubdiv-interpolate", "", 3, n);
    std::string both = "-";
    if (ref && in) both = fmt((ref->median_s + in->median_s) / ours->median_s, "%.1f");
    to.rows.push_back({std::to_string(n) + "^2", fmt_time(ours), fmt_time(fresh), fmt_time(ref), fmt_time(in),
                       fmt_ratio(in, ours), both, in ? in->check : "-", fmt_mb(ours->peak_bytes),
                       fmt_mb(in ? in->peak_bytes : -1)});
    if (in && in->median_s / ours->median_s < worst_osd)
      worst_osd = in->median_s / ours->median_s, worst_osd_at = std::to_string(n) + "^2";
  }
  to.print(o);
  o << "\n";
  if (worst_osd < 1e18)
    targets.push_back({"at least 2x faster than OpenSubdiv's Interpolate alone, uniform torus",
                       "worst " + fmt(worst_osd) + "x (" + worst_osd_at + ")", worst_osd >= 2 ? 1 : 0});

  // 4. Mesh to mesh.
  o << "### 4. Mesh to mesh, same torus: OpenMesh CatmullClarkT, CGAL CatmullClark_subdivision, "
       "and ours (OpenMesh mesh in, recover grid, subdivide, OpenMesh mesh out with knot "
       "properties)\n\n";
  Table me;
  me.head = {"grid", "nurbsub mesh", "OpenMesh CC", "CGAL CC", "OpenMesh/ours", "CGAL/ours", "checks",
             "peak MB ours", "peak MB OpenMesh", "peak MB CGAL"};
  double worst_mesh = 1e18;
  std::string worst_mesh_at;
  for (Index n : p.mesh_grids) {
    const Record* ours = find(rs, "mesh", "nurbsub", "", 3, n);
    const Record* om = find(rs, "mesh", "openmesh-cc", "", 3, n);
    const Record* cg = find(rs, "mesh", "cgal-cc", "", 3, n);
    if (!ours && !om && !cg) continue;
    std::string checks = (om ? "OpenMesh: " + om->check : "") + (cg ? "; CGAL: " + cg->check : "");
    me.rows.push_back({std::to_string(n) + "^2", fmt_time(ours), fmt_time(om), fmt_time(cg), fmt_ratio(om, ours),
                       fmt_ratio(cg, ours), checks, fmt_mb(ours ? ours->peak_bytes : -1),
                       fmt_mb(om ? om->peak_bytes : -1), fmt_mb(cg ? cg->peak_bytes : -1)});
    if (ours)
      for (const Record* peer : {om, cg})
        if (peer && peer->median_s / ours->median_s < worst_mesh)
          worst_mesh = peer->median_s / ours->median_s,
          worst_mesh_at = peer->impl + " " + std::to_string(n) + "^2";
  }
  me.print(o);
  for (auto& r : rs)
    if (r.case_name == "mesh" && r.impl == "nurbsub" && !r.note.empty()) {
      o << "\nOur mesh path: " << r.note
        << ". The general path (mesh_to_surface + subdivide + surface_to_mesh), each step timed alone:";
      break;
    }
  for (Index n : p.mesh_grids) {
    const Record* a = find(rs, "mesh", "nurbsub", "phase: mesh_to_surface", 3, n);
    const Record* b = find(rs, "mesh", "nurbsub", "phase: subdivide", 3, n);
    const Record* c = find(rs, "mesh", "nurbsub", "phase: surface_to_mesh", 3, n);
    if (a && b && c)
      o << " " << n << "^2: mesh_to_surface " << fmt_time(a) << ", subdivide " << fmt_time(b)
        << ", surface_to_mesh " << fmt_time(c) << ";";
  }
  o << "\n";
  for (Index n : p.mesh_grids) {
    const Record* a = find(rs, "mesh", "nurbsub", "validate: validate_mesh", 3, n);
    const Record* b = find(rs, "mesh", "nurbsub", "validate: CGAL path", 3, n);
    if (a && b)
      o << "\nValidating the output mesh (" << n << "^2): validate_mesh " << fmt_time(a)
        << ", the element-by-element path with CGAL's checks " << fmt_time(b) << " ("
        << fmt(b->median_s / a->median_s) << "x); " << a->check << ".\n";
  }
  std::string floor_note;
  for (Index n : p.mesh_grids) {
    const Record* f = find(rs, "mesh", "nurbsub", "floor: output mesh", 3, n);
    const Record* cg = find(rs, "mesh", "cgal-cc", "", 3, n);
    const Record* om = find(rs, "mesh", "openmesh-cc", "", 3, n);
    const Record* ours = find(rs, "mesh", "nurbsub", "", 3, n);
    if (!f) continue;
    o << "\nFloor (" << n << "^2): an OpenMesh mesh of the output's size, allocated by one resize and every "
      << "point written once (no connectivity, no knot data): " << fmt_time(f);
    if (ours) o << "; ours " << fmt(ours->median_s / f->median_s) << "x the floor";
    if (cg) o << "; CGAL " << fmt(cg->median_s / f->median_s) << "x";
    if (om) o << "; OpenMesh " << fmt(om->median_s / f->median_s) << "x";
    o << ". A path whose result is an OpenMesh mesh is at most (peer / floor) times faster than a peer.\n";
    if (cg && om)
      floor_note = "; the floor allows at most " + fmt(std::min(cg->median_s, om->median_s) / f->median_s) + "x";
  }
  o << "\n";
  if (worst_mesh < 1e18)
    targets.push_back({"mesh to mesh at least 4x faster than CGAL's and OpenMesh's Catmull-Clark",
                       "worst " + fmt(worst_mesh) + "x (" + worst_mesh_at + ")" + floor_note, worst_mesh >= 4 ? 1 : 0});

  // 5/6. CLI and I/O.
  o << "### 6. End to end through the CLI, and mesh file I/O\n\n";
  Table cl;
  cl.head = {"stage", "grid", "time", "bytes", "MB/s", "peak MB", "note"};
  double worst_text = 1e18, om_write = 0, om_read = 0, best_text_write = 0, best_text_read = 0;
  std::string worst_text_at;
  for (auto& r : rs)
    if (r.case_name == "cli") {
      std::string mbs = "-";
      if (r.io_bytes > 0 && r.median_s > 0) {
        const double v = double(r.io_bytes) / r.median_s / 1e6;
        mbs = fmt(v, "%.0f");
        const bool text = r.variant.find("obj") != std::string::npos || r.variant.find("off") != std::string::npos;
        const bool om = r.variant.find(" om") != std::string::npos;
        const bool write = r.variant.find("write") != std::string::npos;
        if (r.variant.rfind("io ", 0) == 0 && text) {
          if (v < worst_text) worst_text = v, worst_text_at = r.variant;
          (write ? best_text_write : best_text_read) = std::max(write ? best_text_write : best_text_read, v);
        }
        if (r.variant.rfind("io ", 0) == 0 && om) (write ? om_write : om_read) = v;
      }
      cl.rows.push_back({r.variant, std::to_string(r.grid) + "^2", fmt_time(&r),
                         r.io_bytes > 0 ? fmt_mb(r.io_bytes) + " MB" : "-", mbs, fmt_mb(r.peak_bytes), r.note});
    }
  if (cl.rows.empty()) o << "(not measured: " << (s.cli.empty() ? "the CLI was not built" : "skipped") << ")\n";
  else cl.print(o);
  o << "\n";
  for (const char* ext : {"obj", "om"}) {
    const std::string x = std::string(" (.") + ext + ")";
    const Index n = p.cli_grid;
    const Record* proc = find(rs, "cli", "nurbsub", "process" + x, 3, n);
    const Record* rd = find(rs, "cli", "nurbsub", "library read" + x, 3, n);
    const Record* wr = find(rs, "cli", "nurbsub", "library write" + x, 3, n);
    const Record* val = find(rs, "cli", "nurbsub", "validate" + x, 3, n);
    const Record* tot = find(rs, "cli", "nurbsub", "total" + x, 3, n);
    if (proc && rd && wr) {
      const double ratio = proc->median_s / (rd->median_s + wr->median_s);
      targets.push_back({std::string("CLI .") + ext + " -> ." + ext +
                             " at most 1.3x the library's read of the input + write of the output",
                         fmt(ratio) + "x (" + fmt_time(proc) + " vs " + fmt_time(rd) + " + " + fmt_time(wr) + ")",
                         ratio <= 1.3 ? 1 : 0});
    }
    const Record* unval = find(rs, "cli", "nurbsub", "process, no validation" + x, 3, n);
    if (val && tot && proc && unval && proc->median_s > 0) {
      // Validation runs on a second thread while the output is written: its share of the total
      // is what the process takes longer with it than without (--no-validate).
      const double share = (proc->median_s - unval->median_s) / proc->median_s;
      targets.push_back({std::string("validation at most 10% of the CLI's total (.") + ext + ")",
                         fmt(100 * share, "%.1f") + "% (process " + fmt_time(proc) + ", " + fmt_time(unval) +
                             " with --no-validate; the validation's own time " + fmt_time(val) +
                             ", beside the writing)",
                         share <= 0.10 ? 1 : 0});
    }
    if (proc && proc->peak_bytes > 0 && std::string(ext) == "obj")
      targets.push_back({"peak resident memory of the CLI (.obj) at most 1.5 GB",
                         fmt_mb(proc->peak_bytes) + " MB", proc->peak_bytes <= 1500000000 ? 1 : 0});
  }
  {
    const Record* ml = nullptr;
    const Record* us = nullptr;
    for (auto& r : rs) {
      if (r.case_name == "cli" && r.impl == "meshlab-cc") ml = &r;
      if (r.case_name == "cli" && r.variant == "torus .obj -> .obj (beside meshlab-cc)") us = &r;
    }
    if (ml && us) {
      o << "MeshLab (pymeshlab " << "Catmull-Clark, one iteration, file to file) on the uniform torus "
        << ml->grid << "^2: " << fmt_time(ml) << ", ours " << fmt_time(us) << " (" << fmt(ml->median_s / us->median_s)
        << "x); its result against ours: " << ml->check << ".\n\n";
      targets.push_back({"ours at least 5x faster than MeshLab's Catmull-Clark, file to file",
                         fmt(ml->median_s / us->median_s) + "x", ml->median_s >= 5 * us->median_s ? 1 : 0});
    }
  }
  if (worst_text < 1e18) {
    targets.push_back({"OBJ and OFF writing and reading at least 150 MB/s of text",
                       "worst " + fmt(worst_text, "%.0f") + " MB/s (" + worst_text_at + ")",
                       worst_text >= 150 ? 1 : 0});
    if (om_write > 0 && om_read > 0)
      targets.push_back({"the .om path faster still",
                         "om write " + fmt(om_write, "%.0f") + ", read " + fmt(om_read, "%.0f") +
                             " MB/s (bytes of the .om file) vs best text write " + fmt(best_text_write, "%.0f") +
                             ", read " + fmt(best_text_read, "%.0f"),
                         om_write > best_text_write && om_read > best_text_read ? 1 : 0});
  }

  report_quadmesh(o, rs);  // its own table and targets
  report_creased(o, rs);
  o << "\n### Targets\n\n";
  Table tt;
  tt.head = {"target", "measured", "status"};
  for (auto& t : targets)
    tt.rows.push_back({t.what, t.measured,
                       s.quick      ? "n/a (smoke size)"
                       : t.met == 1  ? "met"
                       : t.met == 0  ? "MISSED"
                       : t.met == -2 ? "not measurable in this run: the other core was busy"
                                     : "not measured"});
  tt.print(o);
  o << "\nWall time of this run: " << fmt(wall, "%.0f") << " s; load average at the end: " << loadavg() << ".\n";
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else o += c;
  }
  return o;
}

void write_json(const std::string& path, const std::vector<Record>& rs) {
  std::ofstream f(path);
  f << "[\n";
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const Record& r = rs[i];
    char t[64], m[64];
    std::snprintf(t, sizeof t, "%.9g", r.median_s);
    std::snprintf(m, sizeof m, "%.9g", r.min_s);
    f << "  {\"case\": \"" << r.case_name << "\", \"impl\": \"" << r.impl << "\", \"degree\": " << r.degree
      << ", \"grid\": " << r.grid << ", \"median_s\": " << t << ", \"peak_bytes\": ";
    if (r.peak_bytes >= 0) f << r.peak_bytes;
    else f << "null";
    f << ", \"variant\": \"" << json_escape(r.variant) << "\", \"threads\": " << r.threads
      << ", \"trials\": " << r.trials << ", \"min_s\": " << m << ", \"out_points\": " << r.out_points
      << ", \"in_bytes\": " << r.in_bytes << ", \"out_bytes\": " << r.out_bytes
      << ", \"io_bytes\": " << r.io_bytes;
    if (r.cores > 0) f << ", \"cores\": " << fmt(r.cores, "%.3f");
    f << ", \"check\": \"" << json_escape(r.check) << "\"}"
      << (i + 1 < rs.size() ? "," : "") << "\n";
  }
  f << "]\n";
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ',')) v.push_back(x);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  s.self = std::filesystem::canonical("/proc/self/exe").string();
  std::string json, child;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "nurbsub-bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--quick") s.quick = true;
    else if (a == "--json") json = next();
    else if (a == "--trials") s.trials = std::atoi(next().c_str());
    else if (a == "--threads") s.threads = std::atoi(next().c_str());
    else if (a == "--no-peak") s.peak = false;
    else if (a == "--only") s.only = split(next());
    else if (a == "--grids") for (auto& g : split(next())) g_grids.push_back(std::atoll(g.c_str()));
    else if (a == "--degrees") for (auto& g : split(next())) g_degrees.push_back(std::atoi(g.c_str()));
    else if (a == "--cli") s.cli = next();
    else if (a == "--scratch") s.scratch = next();
    else if (a == "--child") child = next();
    else if (a == "--io-floor") {
      // Internal (job_cli): the library's read and write in a process of their own.
      const std::string in = next(), out = next();
      return io_floor(in, out);
    }
    else if (a == "--help" || a == "-h") {
      std::printf(
          "usage: nurbsub-bench [--quick] [--json FILE] [--only kernel,occt,torus,mesh,quadmesh,creased,cli,io]\n"
          "                     [--trials N] [--threads T] [--no-peak] [--cli PATH]\n"
          "                     [--grids N,N,...] [--degrees D,D,...]\n");
      return 0;
    } else {
      std::fprintf(stderr, "nurbsub-bench: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (s.cli.empty()) {
#ifdef NURBSUB_BENCH_CLI
    if (std::filesystem::exists(NURBSUB_BENCH_CLI)) s.cli = NURBSUB_BENCH_CLI;
#endif
  }
  if (s.scratch.empty()) {
    char tmpl[] = "/tmp/nurbsub-bench-XXXXXX";
    if (!mkdtemp(tmpl)) {
      std::perror("mkdtemp");
      return 1;
    }
    s.scratch = tmpl;
  }
  Runner r(s);
  if (!child.empty()) return run_child(r, StageKey::parse(child));

  g_load_at_start = loadavg();
  const double t0 = now_s();
  const Plan p = make_plan(s);
  std::fprintf(stderr, "nurbsub-bench%s: scratch directory %s\n", s.quick ? " --quick" : "", s.scratch.c_str());
  if (s.quick || wanted(s, "selfcheck")) selfcheck(r);
  if (wanted(s, "kernel"))
    for (Index n : p.kernel_grids)
      for (int d : p.degrees) {
        run(r, [&](Runner& x) { job_kernel(x, d, n); });
        run(r, [&](Runner& x) { job_floor(x, d, n); });
        if (s.threads > 1 && (n >= 1024 || s.quick)) run(r, [&](Runner& x) { job_kernel_threads(x, d, n); });
      }
  if (wanted(s, "kernel") && p.kernel_grids.size() >= 2)
    for (int d : p.degrees) run(r, [&](Runner& x) { job_kernel_sizes(x, d, p.kernel_grids); });
  if (wanted(s, "occt"))
    for (Index n : p.kernel_grids)
      for (int d : p.degrees) run(r, [&](Runner& x) { job_occt(x, d, n); });
  if (wanted(s, "torus"))
    for (Index n : p.torus_grids) {
      run(r, [&](Runner& x) { job_torus(x, n); });
      run(r, [&](Runner& x) { job_opensubdiv(x, n); });
    }
  if (wanted(s, "mesh"))
    for (Index n : p.mesh_grids) {
      run(r, [&](Runner& x) { job_mesh_ours(x, n); });
      run(r, [&](Runner& x) { job_openmesh(x, n); });
      run(r, [&](Runner& x) { job_cgal(x, n); });
    }
  if (wanted(s, "quadmesh"))
    run(r, [&](Runner& x) { job_quadmesh(x, s.quick ? 2 : 9, s.quick ? 16 : 1254, s.threads); });
  if (wanted(s, "creased")) run(r, [&](Runner& x) { job_creased(x, s.quick ? 2 : 9); });
  if (wanted(s, "cli")) run(r, [&](Runner& x) { job_cli(x, p.cli_grid); });
  if (wanted(s, "cli")) run(r, [&](Runner& x) { job_meshlab(x, p.cli_grid); });
  if (wanted(s, "io")) run(r, [&](Runner& x) { job_io(x, p.io_grid); });
  const double wall = now_s() - t0;

  report(std::cout, r.records(), p, s, wall);
  if (!json.empty()) write_json(json, r.records());
  std::error_code ec;
  std::filesystem::remove_all(s.scratch, ec);
  if (r.failures()) {
    std::cout << "\n" << r.failures() << " FAILURES:\n";
    for (auto& m : r.failure_messages()) std::cout << "  " << m << "\n";
    return 1;
  }
  return 0;
}
