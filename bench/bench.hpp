#pragma once
// nurbsub-bench: shared pieces (records, timing, the runner that either times a stage or, in a
// child process, measures its peak memory).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "nurbsub/surface/surface.hpp"

namespace bench {

using nurbsub::Index;

// One measured stage. The JSON record is {case, impl, degree, grid, median_s, peak_bytes} plus
// the extra keys below (tools may ignore them).
struct Record {
  std::string case_name;  // kernel, torus, mesh, cli
  std::string impl;       // nurbsub, occt, opensubdiv-refine, opensubdiv-interpolate,
                          // openmesh-cc, cgal-cc, meshlab-cc, memcpy
  std::string variant;    // which form of the stage ("" for the main one)
  int degree = 0;
  Index grid = 0;  // control points (or vertices) per side of the input
  int threads = 1;
  int trials = 0;
  double median_s = 0, min_s = 0;
  std::int64_t peak_bytes = -1;  // -1: not measured
  std::int64_t in_bytes = 0, out_bytes = 0;  // coordinates in and out (8 bytes each)
  std::int64_t out_points = 0;
  std::int64_t io_bytes = 0;  // bytes of file read or written (I/O stages)
  double cores = 0;           // threaded stages: CPU time / wall time obtained
  bool no_peak = false;       // no child process for this stage's peak memory
  std::string check;          // result of the output comparison, if this stage made one
  std::string note;
};

struct Settings {
  bool quick = false;
  int trials = 0;  // 0: the default of each case
  bool peak = true;
  int threads = 2;  // the threaded kernel runs
  std::vector<std::string> only;  // run only these cases (empty: all)
  std::string self;               // path of this executable (for child processes)
  std::string cli;                // path of the nurbsub CLI ("" if not built)
  std::string scratch;            // directory for files
  double occt_budget_s = 60;      // estimated OCCT time allowed per size (full run)
  double peer_budget_s = 45;      // estimated time allowed per slow peer stage
};

inline double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v);

// Memory from /proc/self/status (bytes).
std::int64_t rss_bytes();
std::int64_t hwm_bytes();

// Identifies a stage for a child process: "case/impl/variant/degree/grid/threads".
struct StageKey {
  std::string case_name, impl, variant;
  int degree = 0;
  Index grid = 0;
  int threads = 1;
  std::string str() const;
  static StageKey parse(const std::string& s);
  bool operator==(const StageKey&) const = default;
};

// Runs the stages of one job. In the parent it times them (trials, median) and collects
// records; in a child started for one stage's peak memory it runs each stage once and, at the
// requested stage, prints the peak and exits.
class Runner {
 public:
  explicit Runner(const Settings& s) : settings_(s) {}

  const Settings& settings() const { return settings_; }
  bool child() const { return child_; }
  // Checks (output comparisons) are skipped in children.
  bool checking() const { return !child_; }
  void set_child(const StageKey& k);

  // Times `op` over `trials` trials (after `warmup` untimed runs), calling `reset` before each
  // run (untimed). Returns the record (also stored). In a child, a stage other than the target
  // runs once only if `needed_later` (a later stage uses its result), else not at all.
  Record& time(Record r, int trials, const std::function<void()>& op,
               const std::function<void()>& reset = {}, int warmup = 1, bool needed_later = false);

  // Stores a record from times measured by the caller.
  Record& add_timed(Record r, const std::vector<double>& times);

  // Attaches a check result to the last record with this impl/variant in this job.
  void check(const std::string& impl, const std::string& variant, const std::string& result);
  void fail(const std::string& what);

  std::vector<Record>& records() { return records_; }
  int failures() const { return failures_; }
  std::vector<std::string>& failure_messages() { return failure_messages_; }

  // Baseline memory of a child, taken before the job builds its input.
  void mark_baseline();

  // Measures the peak memory of every record by re-running its stage in a child process.
  void measure_peaks(std::size_t first_record);

 private:
  Settings settings_;
  bool child_ = false;
  StageKey target_;
  std::int64_t baseline_ = 0;
  std::vector<Record> records_;
  int failures_ = 0;
  std::vector<std::string> failure_messages_;
};

// Test data.
nurbsub::Surface clamped_nonuniform(int degree, Index n, std::uint64_t seed);
nurbsub::Surface uniform_torus(Index n);

// max |a - b| / max |a| over two coordinate arrays ("inf" when the sizes differ).
double relative_difference(const std::vector<double>& a, const std::vector<double>& b);
std::string format_difference(double d);

// The jobs. Each builds its input, adds its records to the runner and checks its outputs.
void job_kernel(Runner& r, int degree, Index n);
void job_kernel_threads(Runner& r, int degree, Index n);
void job_floor(Runner& r, int degree, Index n);
// Our kernel at every grid size, trials going round the sizes (for time per point across sizes).
void job_kernel_sizes(Runner& r, int degree, const std::vector<Index>& grids);
void job_occt(Runner& r, int degree, Index n);
void job_torus(Runner& r, Index n);
void job_opensubdiv(Runner& r, Index n);
void job_openmesh(Runner& r, Index n);
void job_cgal(Runner& r, Index n);
void job_mesh_ours(Runner& r, Index n);
void job_cli(Runner& r, Index n);
void job_io(Runner& r, Index n);
void job_meshlab(Runner& r, Index n);
// The library's floor of the CLI in a fresh process (nurbsub-bench --io-floor IN OUT): times
// read_mesh(IN) and write_mesh(OUT, mesh) of the subdivided mesh, prints them as --timings does.
int io_floor(const std::string& in, const std::string& out);  // MeshLab's Catmull-Clark (pymeshlab), file to file

// Exhaustive comparison of the fast tensor path against the two-pass reference on small
// random grids (every degree 1..8, open/periodic, dims 1..5, threads 1..3). Returns failures.
int selfcheck(Runner& r);

// The previous implementation of apply_tensor (two whole-array passes), kept as a reference.
nurbsub::Grid reference_apply_tensor(const nurbsub::Stencil& su, const nurbsub::Stencil& sv,
                                     const nurbsub::Grid& in);

}  // namespace bench
