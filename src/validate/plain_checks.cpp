// Checks that need no CGAL: plain loops over the OpenMesh halfedge structure. Every walk is
// bounded by the number of halfedges, so a corrupt structure cannot make it loop forever.
#include "plain_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <system_error>
#include <thread>

namespace nurbsub::validate_detail {
namespace {

using HH = Mesh::HalfedgeHandle;
using FH = Mesh::FaceHandle;
using VH = Mesh::VertexHandle;

void sort_unique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

bool in_range(const Mesh& m, HH h) {
  return h.is_valid() && static_cast<std::size_t>(h.idx()) < m.n_halfedges() &&
         !(m.has_halfedge_status() && m.status(h).deleted());
}
bool in_range(const Mesh& m, VH v) {
  return v.is_valid() && static_cast<std::size_t>(v.idx()) < m.n_vertices() &&
         !(m.has_vertex_status() && m.status(v).deleted());
}
// A face handle may be invalid (border); if valid it must be in range.
bool face_ok(const Mesh& m, FH f) {
  return !f.is_valid() || (static_cast<std::size_t>(f.idx()) < m.n_faces() &&
                           !(m.has_face_status() && m.status(f).deleted()));
}

int edge_id(const Mesh& m, HH h) { return m.edge_handle(h).idx(); }

}  // namespace

std::vector<int> structural_defect_edges(const Mesh& m) {
  std::vector<int> bad;
  for (HH h : m.halfedges()) {
    const HH n = m.next_halfedge_handle(h);
    const HH p = m.prev_halfedge_handle(h);
    const HH o = m.opposite_halfedge_handle(h);
    const FH f = m.face_handle(h);
    const VH t = m.to_vertex_handle(h);
    if (!in_range(m, n) || !in_range(m, p) || !in_range(m, o) || !face_ok(m, f) || !in_range(m, t)) {
      bad.push_back(edge_id(m, h));
      continue;
    }
    const bool linked = m.prev_halfedge_handle(n) == h && m.next_halfedge_handle(p) == h;
    const bool same_face = m.face_handle(n) == f;
    const bool chained = m.to_vertex_handle(o) == m.to_vertex_handle(p) &&  // from(h) == to(prev h)
                         m.to_vertex_handle(m.opposite_halfedge_handle(n)) == t;  // from(next h) == to(h)
    const bool two_sides = m.face_handle(o) != f;  // also rejects an edge with no face at all
    bool triangle = true;                          // CGAL's "at least a triangle"
    if (linked && in_range(m, m.next_halfedge_handle(n))) {
      const HH nn = m.next_halfedge_handle(n);
      triangle = nn != h && m.to_vertex_handle(n) != t && m.to_vertex_handle(nn) != t;
    }
    if (!linked || !same_face || !chained || !two_sides || !triangle) bad.push_back(edge_id(m, h));
  }
  const std::size_t max_steps = m.n_halfedges() + 1;
  std::vector<int> cycle;  // one buffer for all faces: no allocation per face
  for (FH f : m.faces()) {
    const HH h0 = m.halfedge_handle(f);
    if (!in_range(m, h0)) continue;  // nothing to name by edge; CGAL reports the face
    HH h = h0;
    std::size_t steps = 0;
    bool closes = false;
    cycle.clear();
    while (steps < max_steps) {
      cycle.push_back(edge_id(m, h));
      if (m.face_handle(h) != f) break;
      h = m.next_halfedge_handle(h);
      ++steps;
      if (!in_range(m, h)) break;
      if (h == h0) {
        closes = true;
        break;
      }
    }
    if (!closes || steps < 3) bad.insert(bad.end(), cycle.begin(), cycle.end());
  }
  for (VH v : m.vertices()) {
    const HH h = m.halfedge_handle(v);
    if (!h.is_valid()) continue;  // isolated vertex: reported by isolated_vertices()
    if (!in_range(m, h) || m.from_vertex_handle(h) != v) {
      if (in_range(m, h)) bad.push_back(edge_id(m, h));
    }
  }
  sort_unique(bad);
  return bad;
}

int count_deleted(const Mesh& m) {
  int n = 0;
  // The plain iterators (not the skipping ones) visit deleted elements too.
  if (m.has_vertex_status())
    for (auto it = m.vertices_begin(); it != m.vertices_end(); ++it) n += m.status(*it).deleted();
  if (m.has_edge_status())
    for (auto it = m.edges_begin(); it != m.edges_end(); ++it) n += m.status(*it).deleted();
  if (m.has_halfedge_status() && !m.has_edge_status())  // else counted with their edges
    for (auto it = m.halfedges_begin(); it != m.halfedges_end(); ++it) n += m.status(*it).deleted();
  if (m.has_face_status())
    for (auto it = m.faces_begin(); it != m.faces_end(); ++it) n += m.status(*it).deleted();
  return n;
}

std::vector<int> isolated_vertices(const Mesh& m) {
  std::vector<int> out;
  for (VH v : m.vertices())
    if (!m.halfedge_handle(v).is_valid()) out.push_back(v.idx());
  return out;
}

std::vector<int> non_manifold_vertices_plain(const Mesh& m) {
  // Same definition as PMP::non_manifold_vertices: walk the umbrella of every unvisited halfedge
  // (halfedges with target v, h -> prev(opposite(h))); a vertex met in a second umbrella, or an
  // umbrella with more than one border halfedge, is non-manifold.
  std::vector<char> visited(m.n_halfedges(), 0);
  std::vector<char> seen_vertex(m.n_vertices(), 0);
  std::vector<int> out;
  const std::size_t max_steps = m.n_halfedges() + 1;
  for (HH h : m.halfedges()) {
    if (visited[h.idx()]) continue;
    const VH v = m.to_vertex_handle(h);
    if (!in_range(m, v)) continue;
    if (seen_vertex[v.idx()]) out.push_back(v.idx());
    seen_vertex[v.idx()] = 1;
    int border = 0;
    HH ih = h;
    std::size_t steps = 0;
    do {
      visited[ih.idx()] = 1;
      if (m.is_boundary(ih)) ++border;
      ih = m.prev_halfedge_handle(m.opposite_halfedge_handle(ih));
      ++steps;
    } while (in_range(m, ih) && ih != h && !visited[ih.idx()] && steps < max_steps);
    if (border > 1) out.push_back(v.idx());
  }
  sort_unique(out);
  return out;
}

std::vector<int> boundary_edges(const Mesh& m) {
  std::vector<int> out;
  for (auto e : m.edges())
    if (m.is_boundary(e)) out.push_back(e.idx());
  return out;  // edges() is in index order
}

std::vector<int> boundary_loop_representatives(const Mesh& m) {
  std::vector<char> visited(m.n_halfedges(), 0);
  std::vector<int> reps;
  const std::size_t max_steps = m.n_halfedges() + 1;
  for (HH h : m.halfedges()) {
    if (visited[h.idx()] || !m.is_boundary(h)) continue;
    int rep = std::numeric_limits<int>::max();
    HH ih = h;
    std::size_t steps = 0;
    do {
      visited[ih.idx()] = 1;
      rep = std::min(rep, edge_id(m, ih));
      ih = m.next_halfedge_handle(ih);
      ++steps;
    } while (in_range(m, ih) && ih != h && !visited[ih.idx()] && steps < max_steps);
    reps.push_back(rep);
  }
  std::sort(reps.begin(), reps.end());
  return reps;
}

std::vector<int> non_finite_vertices(const Mesh& m) {
  std::vector<int> out;
  for (VH v : m.vertices()) {
    const auto& p = m.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) out.push_back(v.idx());
  }
  return out;
}

double face_vector_area(const Mesh& m, FH f) {
  // Relative to the first point: the same vector area, without the cancellation that absolute
  // positions far from the origin would cause.
  OpenMesh::Vec3d sum(0, 0, 0), p0(0, 0, 0), prev(0, 0, 0);
  bool first = true;
  for (VH v : m.fv_range(f)) {
    const OpenMesh::Vec3d p = m.point(v);
    if (first) {
      p0 = p;
      first = false;
    } else {
      sum += OpenMesh::cross(prev - p0, p - p0);
    }
    prev = p;
  }
  return 0.5 * sum.norm();
}

double squared_bbox_diagonal(const Mesh& m) {
  OpenMesh::Vec3d lo(std::numeric_limits<double>::infinity());
  OpenMesh::Vec3d hi(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (VH v : m.vertices()) {
    const auto& p = m.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    lo.minimize(p);
    hi.maximize(p);
    any = true;
  }
  return any ? (hi - lo).sqrnorm() : 0.0;
}

ZeroAreaResult zero_area_faces(const Mesh& m, double rel_tol) {
  ZeroAreaResult r;
  r.tolerance = rel_tol * squared_bbox_diagonal(m);
  for (FH f : m.faces()) {
    const double a = face_vector_area(m, f);
    if (std::isnan(a)) continue;
    if (a == 0.0 || a < r.tolerance) r.faces.push_back(f.idx());
  }
  return r;
}

namespace {

// What one thread finds over a range of vertices and then a range of faces; the ranges are
// contiguous and in order, so the lists join sorted.
struct ScanPart {
  bool ok = true;
  std::vector<int> non_finite, non_manifold, non_quads, zero_area, border;
  OpenMesh::Vec3d lo{std::numeric_limits<double>::infinity()};
  OpenMesh::Vec3d hi{-std::numeric_limits<double>::infinity()};
  bool any = false;
  long long around = 0, visited = 0;
};

// Pass 1, vertices [v0, v1): finite coordinates and the bounding box of the finite ones; a
// halfedge leaving each vertex, and the cycle h -> opposite(next(h)) through the incoming one.
// Pass 2 shows that this map keeps the target and is one to one, so the cycles of different
// vertices are disjoint, and they hold every halfedge exactly when their lengths add up to the
// number of halfedges (CGAL's vertex-cycle test). An umbrella meeting the border more than
// once is a pinched (non-manifold) vertex.
void scan_vertices(const Mesh& m, int v0, int v1, ScanPart& r) {
  const int nh = int(m.n_halfedges());
  auto hin = [nh](HH h) { return h.idx() >= 0 && h.idx() < nh; };
  const Mesh::Point* pts = m.points();
  // The walk is a chain of dependent loads: its first record is prefetched 16 vertices ahead,
  // and the second 8 ahead (read from the first, in cache by then).
  constexpr int kAhead = 16;
  for (int v = v0; v < v1; ++v) {
    if (v + kAhead < v1) {
      const HH ahead = m.halfedge_handle(VH(v + kAhead));
      if (hin(ahead)) __builtin_prefetch(&m.halfedge(ahead));
    }
    if (v + kAhead / 2 < v1) {
      const HH ahead = m.halfedge_handle(VH(v + kAhead / 2));
      if (hin(ahead)) {
        const HH n = m.next_halfedge_handle(m.opposite_halfedge_handle(ahead));
        if (hin(n)) __builtin_prefetch(&m.halfedge(n));
      }
    }
    const Mesh::Point& p = pts[v];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      r.non_finite.push_back(v);
    } else {
      r.lo.minimize(p);
      r.hi.maximize(p);
      r.any = true;
    }
    const HH out = m.halfedge_handle(VH(v));
    const HH in = m.opposite_halfedge_handle(out);
    if (!hin(out) || m.to_vertex_handle(in) != VH(v)) {  // isolated, or a link out of range
      r.ok = false;
      return;
    }
    HH h = in;
    int border = 0;
    do {
      if (!m.face_handle(h).is_valid()) ++border;
      const HH n = m.next_halfedge_handle(h);
      if (!hin(n) || ++r.around > nh) {
        r.ok = false;
        return;
      }
      h = m.opposite_halfedge_handle(n);
    } while (h != in);
    if (border > 1) r.non_manifold.push_back(v);
  }
}

// Pass 2, faces [f0, f1): each face's cycle, with the local conditions of is_valid_polygon_mesh
// on its halfedges and on the border halfedges opposite them. Every halfedge is then visited
// once at most (a halfedge of a cycle has that cycle's face; a border halfedge has one
// opposite), and all of them exactly when the count reaches the number of halfedges (CGAL's
// face-cycle test). Also the sides of each face and its vector area as face_vector_area
// computes it (corners from target(halfedge(f)) on, as fv_range visits them).
void scan_faces(const Mesh& m, int f0, int f1, double tolerance, ScanPart& r) {
  const int nv = int(m.n_vertices()), nh = int(m.n_halfedges());
  auto hin = [nh](HH h) { return h.idx() >= 0 && h.idx() < nh; };
  const Mesh::Point* pts = m.points();
  auto local_ok = [&](HH h, FH f) {
    const HH n = m.next_halfedge_handle(h);
    const VH t = m.to_vertex_handle(h);
    if (!hin(n) || t.idx() < 0 || t.idx() >= nv) return false;
    const HH nn = m.next_halfedge_handle(n), o = m.opposite_halfedge_handle(h);
    return hin(nn) && m.prev_halfedge_handle(n) == h &&            // next and prev inverse
           m.to_vertex_handle(m.opposite_halfedge_handle(n)) == t &&  // target(h) == source(next h)
           m.face_handle(n) == f && m.face_handle(o) != f &&          // one face per cycle, two sides
           m.to_vertex_handle(o) != t && n != h && nn != h &&         // no loop, at least a triangle
           m.to_vertex_handle(n) != t && m.to_vertex_handle(nn) != t;
  };
  // 4 tolerance^2 with a margin far above the roundings of the square root, when it is a
  // normal number (else the shortcut is off).
  const double t2 = 4 * tolerance * tolerance * (1 + 1e-9);
  const double quick_above = tolerance == 0 ? 0.0
                             : t2 >= 1e3 * std::numeric_limits<double>::min() && std::isfinite(t2)
                                 ? t2
                                 : std::numeric_limits<double>::infinity();
  constexpr int kAhead = 16;  // faces: the cycle's first record is prefetched this far ahead
  for (int fi = f0; fi < f1; ++fi) {
    if (fi + kAhead < f1) {
      const HH ahead = m.halfedge_handle(FH(fi + kAhead));
      if (hin(ahead)) __builtin_prefetch(&m.halfedge(ahead));
    }
    const FH f(fi);
    const HH h0 = m.halfedge_handle(f);
    if (!hin(h0) || m.face_handle(h0) != f) {
      r.ok = false;
      return;
    }
    HH h = h0;
    int sides = 0;
    OpenMesh::Vec3d sum(0, 0, 0), p0(0, 0, 0), prev(0, 0, 0);
    do {
      if (!local_ok(h, f) || ++r.visited > nh) {
        r.ok = false;
        return;
      }
      const HH o = m.opposite_halfedge_handle(h);
      if (!m.face_handle(o).is_valid()) {
        if (!local_ok(o, FH()) || ++r.visited > nh) {
          r.ok = false;
          return;
        }
        r.border.push_back(o.idx());
      }
      const OpenMesh::Vec3d q = pts[m.to_vertex_handle(h).idx()];
      if (sides == 0) p0 = q;
      else sum += OpenMesh::cross(prev - p0, q - p0);
      prev = q;
      ++sides;
      h = m.next_halfedge_handle(h);
    } while (h != h0);
    if (sides != 4) r.non_quads.push_back(fi);
    // The norm (a square root) only where the squared norm does not settle it: above
    // quick_above, 0.5 * |sum| >= tolerance whatever the rounding.
    const double sq = sum.sqrnorm();
    if (sq > quick_above) continue;
    const double a = 0.5 * std::sqrt(sq);
    if (!std::isnan(a) && (a == 0.0 || a < tolerance)) r.zero_area.push_back(fi);
  }
}

// Runs part(k, parts[k]) for k = 0 .. parts.size() - 1, the last on this thread, and any part
// whose thread cannot be started (a process at its thread limit) on this thread too.
template <class F>
void run_parts(std::vector<ScanPart>& parts, F part) {
  std::vector<std::thread> threads;
  std::vector<std::size_t> here;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    try {
      threads.emplace_back([&, k] { part(k, parts[k]); });
    } catch (const std::system_error&) {
      here.push_back(k);
    }
  }
  for (std::size_t k : here) part(k, parts[k]);
  part(parts.size() - 1, parts.back());
  for (std::thread& t : threads) t.join();
}

void append(std::vector<int>& to, const std::vector<int>& from) { to.insert(to.end(), from.begin(), from.end()); }

}  // namespace

PolygonMeshScan scan_polygon_mesh(const Mesh& m, double rel_tol, int threads) {
  PolygonMeshScan r;
  const int nv = int(m.n_vertices()), nf = int(m.n_faces()), nh = int(m.n_halfedges());
  if (count_deleted(m) > 0) return r;
  // Large meshes are scanned by two threads (each pass reads the whole halfedge array; the
  // passes only read the mesh).
  const unsigned hw = std::thread::hardware_concurrency();
  const std::size_t n_parts = nh >= (1 << 20) && hw >= 2 && threads != 1 ? 2 : 1;
  auto bound = [&](int n, std::size_t k) { return int(std::int64_t(n) * std::int64_t(k) / std::int64_t(n_parts)); };

  std::vector<ScanPart> parts(n_parts);
  run_parts(parts, [&](std::size_t k, ScanPart& p) { scan_vertices(m, bound(nv, k), bound(nv, k + 1), p); });
  long long around = 0;
  OpenMesh::Vec3d lo(std::numeric_limits<double>::infinity());
  OpenMesh::Vec3d hi(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (const ScanPart& p : parts) {
    if (!p.ok) return r;
    around += p.around;
    append(r.non_finite, p.non_finite);
    append(r.non_manifold, p.non_manifold);
    if (p.any) {
      lo.minimize(p.lo);
      hi.maximize(p.hi);
      any = true;
    }
  }
  if (around != nh) return r;
  r.zero_area.tolerance = rel_tol * (any ? (hi - lo).sqrnorm() : 0.0);

  for (ScanPart& p : parts) p.visited = 0;
  run_parts(parts, [&](std::size_t k, ScanPart& p) {
    scan_faces(m, bound(nf, k), bound(nf, k + 1), r.zero_area.tolerance, p);
  });
  long long visited = 0;
  for (const ScanPart& p : parts) {
    if (!p.ok) return r;
    visited += p.visited;
    append(r.non_quads, p.non_quads);
    append(r.zero_area.faces, p.zero_area);
    append(r.border_halfedges, p.border);
  }
  if (visited != nh) return r;
  std::sort(r.border_halfedges.begin(), r.border_halfedges.end());
  r.valid = true;
  return r;
}

std::vector<int> boundary_edges_of(const std::vector<int>& border) {
  std::vector<int> out;
  out.reserve(border.size());
  for (int h : border) out.push_back(h >> 1);  // OpenMesh: edge e holds halfedges 2e and 2e+1
  sort_unique(out);
  return out;
}

std::vector<int> boundary_loop_representatives_of(const Mesh& m, const std::vector<int>& border) {
  std::vector<char> visited(border.size(), 0);
  std::vector<int> reps;
  auto slot = [&](HH h) {
    auto it = std::lower_bound(border.begin(), border.end(), h.idx());
    return it != border.end() && *it == h.idx() ? std::size_t(it - border.begin()) : border.size();
  };
  for (std::size_t k = 0; k < border.size(); ++k) {
    if (visited[k]) continue;
    int rep = std::numeric_limits<int>::max();
    std::size_t s = k;
    // In a valid mesh next() of a border halfedge is a border halfedge, so the walk stays in
    // the list and closes; the bound is for safety.
    for (std::size_t steps = 0; s < border.size() && !visited[s] && steps <= border.size(); ++steps) {
      visited[s] = 1;
      const HH h(border[s]);
      rep = std::min(rep, edge_id(m, h));
      s = slot(m.next_halfedge_handle(h));
    }
    reps.push_back(rep);
  }
  std::sort(reps.begin(), reps.end());
  return reps;
}

int count_vertices(const Mesh& m) {
  int n = 0;
  for ([[maybe_unused]] VH v : m.vertices()) ++n;
  return n;
}
int count_edges(const Mesh& m) {
  int n = 0;
  for ([[maybe_unused]] auto e : m.edges()) ++n;
  return n;
}
int count_faces(const Mesh& m) {
  int n = 0;
  for ([[maybe_unused]] FH f : m.faces()) ++n;
  return n;
}

}  // namespace nurbsub::validate_detail
