// Our kernel (grid in memory to grid in memory), its floor (memcpy, first touch), the threaded
// kernel, the uniform torus, and the self-check of the fast path against the reference.
#include <sys/mman.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <thread>

#include "bench.hpp"
#include "nurbsub/kernel/errors.hpp"

namespace bench {

using namespace nurbsub;

namespace {

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Both directions planned, as the library plans a level.
TensorLevel plan(const Surface& s) { return plan_tensor_level(s.u, s.v); }

std::int64_t bytes(const Grid& g) { return std::int64_t(g.coords.size() * sizeof(double)); }

Record base(const char* c, const char* impl, const char* variant, int degree, Index n,
            int threads = 1) {
  Record r;
  r.case_name = c;
  r.impl = impl;
  r.variant = variant;
  r.degree = degree;
  r.grid = n;
  r.threads = threads;
  return r;
}

// The input's and output's sizes of a level, for the report's ratios.
void set_sizes(Record& rec, const Grid& in, const TensorLevel& p) {
  rec.in_bytes = bytes(in);
  rec.out_points = p.su.output_size * p.sv.output_size;
  rec.out_bytes = rec.out_points * 3 * std::int64_t(sizeof(double));
}

int trials_for(Index n) { return n <= 256 ? 15 : n <= 1024 ? 9 : 7; }

// Our one level on a grid: plan both directions, then the fused tensor pass.
void run_ours(Runner& r, const char* case_name, const Surface& s, int degree, Index n) {
  Grid out;
  TensorLevel p0 = plan(s);
  Record rec = base(case_name, "nurbsub", "", degree, n);
  set_sizes(rec, s.points, p0);
  rec.note = "plan both directions + fused tensor pass into an existing output grid";
  const int trials = trials_for(n);
  r.time(rec, trials, [&] {
    TensorLevel p = plan(s);
    apply_tensor(p.su, p.sv, s.points, out);
  });
  Record fresh = rec;
  fresh.variant = "new-output";
  fresh.note = "as above, the output grid allocated by the call (first touch of new memory)";
  Grid keep;
  r.time(fresh, trials, [&] {
    TensorLevel p = plan(s);
    keep = Grid();  // the previous output is released, as a caller replacing it would
    keep = apply_tensor(p.su, p.sv, s.points);
  });
  keep = Grid();
  if (std::string(case_name) == "kernel") {
    Record pl = rec;
    pl.variant = "plan only";
    pl.note = "plan_level + compile_stencil, both directions (included in the times above)";
    TensorLevel keep_plan;
    r.time(pl, trials, [&] { keep_plan = plan(s); });
    Record api = rec;
    api.variant = "subdivide()";
    api.note = "the public Surface API: validation, copies, plan, tensor pass";
    Surface res;
    r.time(api, std::max(3, trials / 2), [&] {
      res = Surface();
      res = subdivide(s);
    });
    if (r.checking() && relative_difference(res.points.coords, out.coords) != 0)
      r.fail("subdivide() and apply_tensor differ");
    res = Surface();
    Record before = rec;
    before.variant = "two-pass (before)";
    before.note = "the previous implementation: whole-grid v pass, then whole-row u pass";
    Grid ref;
    r.time(before, std::max(3, trials / 2), [&] {
      TensorLevel p = plan(s);
      ref = Grid();
      ref = reference_apply_tensor(p.su, p.sv, s.points);
    });
    if (r.checking()) {
      const double d = relative_difference(ref.coords, out.coords);
      r.check("nurbsub", "", "vs two-pass reference: " + format_difference(d));
      if (d > 1e-15) r.fail("fast tensor path differs from the reference");
    }
  }
}

}  // namespace

void job_kernel(Runner& r, int degree, Index n) {
  r.mark_baseline();
  Surface s = clamped_nonuniform(degree, n, std::uint64_t(1000 * degree + n));
  run_ours(r, "kernel", s, degree, n);
}

void job_torus(Runner& r, Index n) {
  r.mark_baseline();
  Surface s = uniform_torus(n);
  run_ours(r, "torus", s, 3, n);
}

void job_kernel_threads(Runner& r, int degree, Index n) {
  r.mark_baseline();
  Surface s = clamped_nonuniform(degree, n, std::uint64_t(1000 * degree + n));
  const int t = r.settings().threads;
  Grid out;
  TensorLevel p0 = plan(s);
  Record rec = base("kernel", "nurbsub", "", degree, n, t);
  set_sizes(rec, s.points, p0);
  rec.note = "plan (both directions at once) + fused tensor pass, output rows shared among threads";
  auto run_with = [&](int threads) {
    const TensorLevel p = plan_tensor_level(s.u, s.v, {}, threads);
    apply_tensor(p.su, p.sv, s.points, out, threads);
  };
  if (r.child()) {
    r.time(rec, 1, [&] { run_with(t); });
  } else {
    // 1 and T threads alternate, trial by trial, so that both see the same machine (it is
    // shared): the speedup is the ratio of these two medians.
    int trials = 41;
    if (r.settings().trials > 0) trials = r.settings().trials;
    if (r.settings().quick) trials = 2;
    // This virtual machine hands freed memory back to its host in the background, and the
    // stages before this one free gigabytes: that work competes with the two threads for the
    // memory system for a second or so (a full run once measured 1.15x here, the same case
    // alone 1.86x to 1.91x). Let it finish first.
    if (!r.settings().quick) std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    std::vector<double> one, many;
    run_with(1);
    run_with(t);
    double cpu = 0, wall = 0;
    for (int k = 0; k < trials; ++k) {
      double t0 = now_s();
      run_with(1);
      one.push_back(now_s() - t0);
      const double c0 = cpu_s();
      t0 = now_s();
      run_with(t);
      many.push_back(now_s() - t0);
      cpu += cpu_s() - c0;
      wall += many.back();
    }
    // How many cores the threaded trials really had: near 1 means the other core was busy
    // with someone else's work (the machine is shared), and no speedup was possible.
    char b[160];
    std::snprintf(b, sizeof b, "cores used by the %d-thread trials: %.2f (CPU time / wall time)", t,
                  wall > 0 ? cpu / wall : 0.0);
    rec.note = b;
    rec.cores = wall > 0 ? cpu / wall : 0.0;
    Record paired = rec;
    paired.threads = 1;
    paired.variant = "paired with " + std::to_string(t) + " threads";
    paired.note = "1 thread, trials alternating with the threaded ones";
    paired.no_peak = true;  // the same as the 1-thread stage's
    r.add_timed(rec, many);
    r.add_timed(paired, one);
  }
  if (r.checking()) {
    Grid one;
    apply_tensor(p0.su, p0.sv, s.points, one, 1);
    const double d = relative_difference(one.coords, out.coords);
    r.check("nurbsub", "", "vs 1 thread: " + format_difference(d));
    if (d != 0) r.fail("threaded kernel differs from 1 thread");
  }
}

void job_kernel_sizes(Runner& r, int degree, const std::vector<Index>& grids) {
  r.mark_baseline();
  // Trials go round the sizes, one of each in turn, so that all see the same machine (it is
  // shared, and a busy spell would otherwise fall on whichever size ran then): time per point
  // across sizes is compared from these. Each timed run follows untimed ones of the same size
  // (at least 20 ms of them), so that a small grid is measured warm, as in its own consecutive
  // trials, not just after a large one has pushed it out of the caches.
  struct Size {
    Index n;
    Surface s;
    TensorLevel p0;
    Grid out;
    std::vector<double> times;
  };
  std::vector<Size> sizes;
  for (Index n : grids) {
    Size z{n, clamped_nonuniform(degree, n, std::uint64_t(1000 * degree + n)), {}, {}, {}};
    z.p0 = plan(z.s);
    sizes.push_back(std::move(z));
  }
  auto run_once = [](Size& z) {
    TensorLevel p = plan(z.s);
    apply_tensor(p.su, p.sv, z.s.points, z.out);
  };
  int trials = r.settings().quick ? 2 : 9;
  if (r.settings().trials > 0) trials = r.settings().trials;
  for (Size& z : sizes) run_once(z);  // warm-up, and outputs allocated
  for (int k = 0; k < trials; ++k)
    for (Size& z : sizes) {
      // (A grid that fits in the caches needs several runs to be warm again: measured at 256^2,
      // 1 run left it at twice its consecutive-trial time, 3 ms of runs 8% above at d=7, 10 to
      // 30 ms matched it.)
      const double warm0 = now_s();
      do run_once(z);
      while (now_s() - warm0 < 20e-3);
      const double t0 = now_s();
      run_once(z);
      z.times.push_back(now_s() - t0);
    }
  for (Size& z : sizes) {
    Record rec = base("kernel", "nurbsub", "sizes interleaved", degree, z.n);
    set_sizes(rec, z.s.points, z.p0);
    rec.note = "as `nurbsub`, trials going round the grid sizes";
    rec.no_peak = true;  // the same stage as `nurbsub`'s
    r.add_timed(rec, z.times);
  }
}

// The floor: copying as many bytes as our output, and filling freshly allocated memory.
void job_floor(Runner& r, int degree, Index n) {
  r.mark_baseline();
  const Index no = 2 * n - degree;  // output points per side (clamped, one knot per interval)
  const std::size_t count = std::size_t(no * no * 3);
  Record rec = base("kernel", "memcpy", "", degree, n);
  rec.out_points = no * no;
  rec.out_bytes = std::int64_t(count * sizeof(double));
  rec.in_bytes = rec.out_bytes;
  rec.note = "memcpy of the output's bytes into memory touched before";
  std::vector<double> src(count, 1.0), dst(count, 0.0);
  const int trials = trials_for(n);
  r.time(rec, trials, [&] { std::memcpy(dst.data(), src.data(), count * sizeof(double)); });
  if (r.checking() && dst[count / 2] != 1.0) r.fail("memcpy");
  src = {};
  dst = {};
  Record fill = rec;
  fill.variant = "first-touch";
  fill.in_bytes = 0;
  fill.note = "malloc + memset of the output's bytes (new pages) + free";
  r.time(fill, trials, [&] {
    void* p = std::malloc(count * sizeof(double));
    if (!p) throw std::bad_alloc();
    std::memset(p, 1, count * sizeof(double));
    volatile char sink = static_cast<char*>(p)[count];
    (void)sink;
    std::free(p);
  });
  Record huge = fill;
  huge.variant = "first-touch THP";
  huge.note = "the same with madvise(MADV_HUGEPAGE) before the memset, as apply_tensor does";
  r.time(huge, trials, [&] {
    void* p = std::malloc(count * sizeof(double));
    if (!p) throw std::bad_alloc();
    const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + 4095) / 4096 * 4096;
    const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + count * sizeof(double)) / 4096 * 4096;
    if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
    std::memset(p, 1, count * sizeof(double));
    volatile char sink = static_cast<char*>(p)[count];
    (void)sink;
    std::free(p);
  });
}

// --------------------------------------------------------------------------------------------
// Self-check: the fast path against the two-pass reference on many small random cases.

namespace {
Direction random_dir(std::mt19937_64& rng, int degree, bool periodic, Index n) {
  Direction d = Direction::uniform(degree, n, periodic, rng() % 2 == 0);
  std::uniform_real_distribution<double> h(0.2, 3.0);
  for (double& x : d.intervals) {
    if (x != 0) x = h(rng);
    if (rng() % 7 == 0) x = 0;  // multiple knots (rejected below when too many)
  }
  return d;
}
}  // namespace

int selfcheck(Runner& r) {
  std::mt19937_64 rng(12345);
  int cases = 0, failures = 0;
  double worst = 0;
  for (int iter = 0; iter < 3000 && cases < 1200; ++iter) {
    const int du = 1 + int(rng() % 8), dv = 1 + int(rng() % 8);
    const bool pu = rng() % 3 == 0, pv = rng() % 3 == 0;
    const Index nu = (pu ? 2 : du + 1) + Index(rng() % 12), nv = (pv ? 2 : dv + 1) + Index(rng() % 12);
    const int dim = 1 + int(rng() % 5);
    LevelOptions lo;
    lo.multiplicity = std::array{Multiplicity::preserve, Multiplicity::grow,
                                 Multiplicity::filter}[rng() % 3];
    lo.ratio = rng() % 2 ? 0.5 : 0.3;
    lo.variant = std::array{Variant::three_point, Variant::two_point, Variant::in_place,
                            Variant::two_stage}[rng() % 4];
    Direction u = random_dir(rng, du, pu, nu), v = random_dir(rng, dv, pv, nv);
    Stencil su, sv;
    try {
      validate(u, "u", checks_multiplicity(lo.multiplicity));
      validate(v, "v", checks_multiplicity(lo.multiplicity));
      su = compile_stencil(plan_level(u, lo));
      sv = compile_stencil(plan_level(v, lo));
    } catch (const InputError&) {
      continue;
    }
    // The stencil composed by compile_stencil equals combined_terms, weight for weight.
    for (const auto& [dir, st] : {std::pair{&u, &su}, std::pair{&v, &sv}}) {
      const auto rows = combined_terms(plan_level(*dir, lo));
      bool same = Index(rows.size()) == st->output_size;
      for (Index i = 0; same && i < st->output_size; ++i)
        for (Index k = 0; k < st->width; ++k) {
          const std::size_t t = std::size_t(i * st->width + k);
          const auto& row = rows[std::size_t(i)];
          if (k < Index(row.size()) ? (row[std::size_t(k)].first != st->source[t] ||
                                       row[std::size_t(k)].second != st->weight[t])
                                    : st->weight[t] != 0.0)
            same = false;
        }
      if (!same) {
        ++failures;
        r.fail("selfcheck: compile_stencil differs from combined_terms");
      }
    }
    Grid in(nu, nv, dim);
    std::uniform_real_distribution<double> x(-10, 10);
    for (double& c : in.coords) c = x(rng);
    const Grid ref = reference_apply_tensor(su, sv, in);
    Grid out(3, 2, 1);  // a grid of another size, to be replaced
    for (int t = 1; t <= 3; ++t) {
      apply_tensor(su, sv, in, out, t);
      const double d = relative_difference(ref.coords, out.coords);
      worst = std::max(worst, d);
      if (d > 1e-15 || out.nu != ref.nu || out.nv != ref.nv) {
        ++failures;
        r.fail("selfcheck: degrees " + std::to_string(du) + "," + std::to_string(dv) + " periodic " +
               std::to_string(pu) + std::to_string(pv) + " dim " + std::to_string(dim) +
               " threads " + std::to_string(t) + ": " + format_difference(d));
      }
    }
    // Curves through apply_stencil with a point stride larger than the point.
    std::vector<double> line(std::size_t(nv * (dim + 2)));
    for (double& c : line) c = x(rng);
    std::vector<double> a(std::size_t(sv.output_size * (dim + 1))), b(a.size());
    apply_stencil(sv, line.data(), dim + 2, a.data(), dim + 1, dim);
    Stencil plain = sv;  // the same stencil without its banded form
    plain.band_first.clear();
    plain.band_weight.clear();
    apply_stencil(plain, line.data(), dim + 2, b.data(), dim + 1, dim);
    for (Index i = 0; i < sv.output_size; ++i)
      for (int c = 0; c < dim; ++c)
        if (a[std::size_t(i * (dim + 1) + c)] != b[std::size_t(i * (dim + 1) + c)]) {
          ++failures;
          r.fail("selfcheck: banded and general apply_stencil differ");
          i = sv.output_size;
          break;
        }
    ++cases;
  }
  // One grid whose output is large enough for the streaming stores, shared by 2 threads.
  {
    Surface s = clamped_nonuniform(3, 620, 99);
    s.v = Direction::uniform(3, 620, true);
    const Stencil su = compile_stencil(plan_level(s.u)), sv = compile_stencil(plan_level(s.v));
    const Grid ref = reference_apply_tensor(su, sv, s.points);
    const Grid out = apply_tensor(su, sv, s.points, 2);
    const double d = relative_difference(ref.coords, out.coords);
    worst = std::max(worst, d);
    if (d != 0) {
      ++failures;
      r.fail("selfcheck: streamed 620^2 tensor pass differs from the reference: " + format_difference(d));
    }
    ++cases;
  }
  std::fprintf(stderr, "selfcheck: %d random cases (stencils vs combined_terms; tensor pass vs reference, 1-3 threads; banded vs general apply_stencil), worst %s, %d failures\n",
               cases, format_difference(worst).c_str(), failures);
  return failures;
}

}  // namespace bench
