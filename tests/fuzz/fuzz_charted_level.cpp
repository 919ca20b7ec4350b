// libFuzzer target: the charted level (quad meshes with boundary or zero intervals,
// src/quad/charted_level.cpp) on small meshes decoded from the bytes: a grid or tube, optionally
// capped by a pole (extraordinary vertices) or by one polygon (a face that is not a quad), with
// per-row and per-column intervals (zeros among them), a degree and an EV rule. Anything refused
// must be an InputError; what is accepted must have rows that sum to 1, finite points, the same
// bits for 1 and 3 threads, and an output that subdivides again (or is refused cleanly).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/mesh_build.hpp"
#include "nurbsub/quad/quad_level.hpp"

namespace {

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  unsigned next() { return at < size ? data[at++] : 0u; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nurbsub;
  Bytes in{data, size};
  const unsigned shape = in.next();
  const int nu = 2 + int(in.next() % 11), nv = 2 + int(in.next() % 11);
  const bool tube = (shape & 1) != 0 && nu >= 3;
  const int cap = tube ? int((shape >> 1) % 3) : 0;  // 0 open, 1 pole, 2 one polygon
  const int degrees[] = {1, 3, 5, 3, 7, 2};
  const int degree = degrees[(shape >> 3) % 6];
  const bool knot_data = (shape & 0x40) != 0;
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 6.283185307179586 * i / nu;
      const double jig = double(in.next()) / 1024.0;
      pts.push_back(tube ? std::array<double, 3>{std::cos(a) + jig, std::sin(a), 0.5 * j}
                         : std::array<double, 3>{0.5 * i + jig, 0.5 * j, 0.0});
    }
  std::vector<std::vector<int>> faces;
  const int cu = tube ? nu : nu - 1;
  for (int i = 0; i < cu; ++i)
    for (int j = 0; j + 1 < nv; ++j) {
      const int i1 = (i + 1) % nu;
      faces.push_back({i * nv + j, i1 * nv + j, i1 * nv + j + 1, i * nv + j + 1});
    }
  if (cap == 1 && nu % 2 == 0) {  // a pole of valence nu / 2 over the last ring
    const int pole = int(pts.size());
    pts.push_back({0, 0, 0.5 * nv});
    for (int i = 0; i < nu; i += 2)
      faces.push_back({pole, i * nv + nv - 1, ((i + 1) % nu) * nv + nv - 1, ((i + 2) % nu) * nv + nv - 1});
  } else if (cap == 2) {  // one polygon over the last ring
    std::vector<int> f;
    for (int i = 0; i < nu; ++i) f.push_back(i * nv + nv - 1);
    faces.push_back(f);
  }
  // Per-column (u) and per-row (v) intervals: 0, 1, 2 or 0.5 from two bits each.
  const double choice[] = {0.0, 1.0, 2.0, 0.5};
  std::vector<double> eu(static_cast<std::size_t>(nu)), ev(static_cast<std::size_t>(nv));
  for (auto& h : eu) h = choice[in.next() % 4];
  for (auto& h : ev) h = choice[in.next() % 4];
  try {
    Mesh m = mesh_from_polygons(pts, faces);
    if (knot_data && cap != 1) {
      std::vector<double> iv(m.n_edges());
      for (auto e : m.edges()) {
        const auto h = m.halfedge_handle(e, 0);
        const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
        const int ia = a / nv, ja = a % nv, ib = b / nv, jb = b % nv;
        if (a >= nu * nv || b >= nu * nv) continue;
        if (ja == jb) {
          const int i = (ib == (ia + 1) % nu) ? ia : ib;
          iv[std::size_t(e.idx())] = eu[std::size_t(i)];
        } else {
          iv[std::size_t(e.idx())] = ev[std::size_t(std::min(ja, jb))];
        }
      }
      set_edge_intervals(m, iv);
    }
    QuadOptions o;
    o.degree = degree;
    if (in.next() & 1) o.ev_rule = unmodified_rule();
    const QuadLevel level = plan_quad_level(m, o);
    for (const Stage& st : level.stages)
      for (Index r = 0; r < st.output_size(); ++r) {
        double sum = 0;
        for (double w : st.weights(r)) sum += w;
        if (!(std::fabs(sum - 1) < 1e-9)) __builtin_trap();
      }
    const Mesh one = subdivide_quad_mesh(m, o);
    o.threads = 3;
    const Mesh three = subdivide_quad_mesh(m, o);
    if (one.n_vertices() != three.n_vertices() || one.n_faces() != three.n_faces()) __builtin_trap();
    for (auto v : one.vertices()) {
      const auto& p = one.point(v);
      const auto& q = three.point(v);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) __builtin_trap();
      if (std::memcmp(&p, &q, sizeof p) != 0) __builtin_trap();
    }
    o.threads = 1;
    if (one.n_faces() < 2000) (void)subdivide_quad_mesh(one, {.levels = 1, .degree = degree, .ev_rule = o.ev_rule});
  } catch (const InputError&) {
  }
  return 0;
}
