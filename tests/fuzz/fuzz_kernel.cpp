// libFuzzer target: the kernel fed with arbitrary knot vectors, degrees, ratios and options.
// Bad knots must be refused with InputError; good ones must give finite affine weights.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "nurbsub/kernel/curve.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/stencil.hpp"

namespace {
struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  template <class T>
  T take() {
    T v{};
    std::size_t k = std::min(sizeof(T), n);
    std::memcpy(&v, p, k);
    p += k;
    n -= k;
    return v;
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nurbsub;
  Bytes b{data, size};
  const std::uint8_t flags = b.take<std::uint8_t>();
  Direction dir;
  dir.degree = int(b.take<std::uint8_t>() % 20);  // also 0: refused
  dir.periodic = flags & 1;
  const int count = int(b.take<std::uint8_t>() % 64);
  for (int i = 0; i < count; ++i) {
    // Either a small integer-ish interval (often zero, to make multiple knots) or raw bits.
    const std::uint8_t kind = b.take<std::uint8_t>();
    dir.intervals.push_back(kind < 200 ? double(kind % 5) * 0.25 : b.take<double>());
  }
  LevelOptions opt;
  opt.multiplicity = Multiplicity((flags >> 1) % 3);
  opt.variant = Variant((flags >> 3) % 4);
  opt.ratio = (flags & 0x20) ? b.take<double>() : 0.5;
  try {
    LevelPlan plan = plan_level(dir, opt);
    for (const Stage& s : plan.stages)
      for (Index r = 0; r < s.output_size(); ++r) {
        double sum = 0;
        for (double w : s.weights(r)) {
          if (!std::isfinite(w)) __builtin_trap();
          sum += w;
        }
        // Rows of unused slots may be empty combinations; used rows are affine.
        if (sum != 0 && std::abs(sum - 1) > 1e-9) __builtin_trap();
      }
    Stencil st = compile_stencil(plan);
    std::vector<double> in(std::size_t(plan.input_points()), 1.0), out(std::size_t(st.output_size));
    apply_stencil(st, in.data(), 1, out.data(), 1, 1);
    for (double x : out)
      if (std::abs(x - 1) > 1e-9) __builtin_trap();  // affine: constants are reproduced
    // A second level from the output must be accepted too.
    if (plan.output_points() < 4096) plan_level(plan.output, opt);
  } catch (const InputError&) {
  }
  return 0;
}
