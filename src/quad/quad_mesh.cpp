// Reading a mesh's connectivity and knot data into flat arrays, with every refusal naming the
// element; setters and getters of the knot properties.
#include "nurbsub/quad/quad_mesh.hpp"

#include <OpenMesh/Core/Utils/PropertyManager.hh>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/memory.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"

namespace nurbsub {
namespace {

using VH = Mesh::VertexHandle;
using EH = Mesh::EdgeHandle;
using HH = Mesh::HalfedgeHandle;

std::string edge_name(const Mesh& mesh, EH e) {
  std::ostringstream m;
  const HH h = mesh.halfedge_handle(e, 0);
  m << "edge " << e.idx() << " (vertices " << mesh.from_vertex_handle(h).idx() << " - "
    << mesh.to_vertex_handle(h).idx() << ")";
  return m.str();
}

std::string edge_name(const PolyTopology& t, Index e) {
  std::ostringstream m;
  const Index h = t.edge_halfedge[e];
  m << "edge " << e << " (vertices " << t.from[h] << " - " << t.to(h) << ")";
  return m.str();
}

std::string num(double x) {
  std::ostringstream m;
  m.precision(17);
  m << x;
  return m.str();
}

// The OpenMesh halfedge that topology_from_mesh makes canonical: the one with a face, halfedge 0
// of the edge when both have one.
HH om_canonical(const Mesh& mesh, EH e) {
  HH h = mesh.halfedge_handle(e, 0);
  return mesh.is_boundary(h) ? mesh.halfedge_handle(e, 1) : h;
}

}  // namespace

PolyTopology topology_from_mesh(const Mesh& mesh) {
  if (mesh.n_faces() == 0) throw InputError("the mesh has no faces");
  // Indices are used as they stand: elements deleted but not yet collected would leave holes.
  if ((mesh.has_vertex_status() && std::size_t(std::distance(mesh.vertices_sbegin(), mesh.vertices_end())) != mesh.n_vertices()) ||
      (mesh.has_edge_status() && std::size_t(std::distance(mesh.edges_sbegin(), mesh.edges_end())) != mesh.n_edges()) ||
      (mesh.has_face_status() && std::size_t(std::distance(mesh.faces_sbegin(), mesh.faces_end())) != mesh.n_faces()))
    throw InputError("the mesh has deleted elements: call garbage_collection() first");
  // Straight from OpenMesh's link arrays (no circulators): halfedge 2 e and 2 e + 1 are the
  // two halves of edge e.
  PolyTopology t;
  t.vertex_count = Index(mesh.n_vertices());
  t.edge_count = Index(mesh.n_edges());
  const std::size_t nh = mesh.n_halfedges();
  std::vector<TopoIndex> om2q;
  reserve_huge(om2q, nh);
  om2q.assign(nh, -1);
  bool quads = true;
  reserve_huge(t.from, nh);
  reserve_huge(t.edge, nh);
  reserve_huge(t.twin, nh);  // first each halfedge's OpenMesh halfedge, then its twin (below)
  t.face_start.reserve(mesh.n_faces() + 1);
  t.face_start.push_back(0);
  // Valence: every edge counts once at each end; read off the halfedges, each counting at its
  // first vertex: those of the faces here, the boundary ones (below, as the face halfedges with
  // no twin) where their face twin ends. One outgoing halfedge with a face per vertex: the
  // first met, the lowest numbered.
  reserve_huge(t.valence, std::size_t(t.vertex_count));
  t.valence.assign(std::size_t(t.vertex_count), 0);
  reserve_huge(t.vertex_halfedge, std::size_t(t.vertex_count));
  t.vertex_halfedge.assign(std::size_t(t.vertex_count), -1);
  // A face's halfedges are a chain of loads far apart in a large mesh: the links of the faces
  // a few on are prefetched (16 on its first halfedge, 8 on the next ones, read from there).
  const int n_faces = int(mesh.n_faces());
  auto valid = [nh](HH x) { return x.idx() >= 0 && std::size_t(x.idx()) < nh; };
  for (auto f : mesh.faces()) {
    // Only handles in range are followed or prefetched: the faces ahead are not checked yet (a
    // face before them may still end the loop), and OpenMesh's accessors index unchecked.
    if (f.idx() + 16 < n_faces) {
      const HH ahead = mesh.halfedge_handle(Mesh::FaceHandle(f.idx() + 16));
      if (valid(ahead)) __builtin_prefetch(&mesh.halfedge(ahead));
      const HH l = mesh.halfedge_handle(Mesh::FaceHandle(f.idx() + 8));
      const HH a = valid(l) ? mesh.next_halfedge_handle(l) : l;
      const HH b = valid(a) ? mesh.next_halfedge_handle(a) : a;
      const HH c = valid(b) ? mesh.next_halfedge_handle(b) : b;
      if (valid(c)) {
        __builtin_prefetch(&mesh.halfedge(a));
        __builtin_prefetch(&mesh.halfedge(b));
        __builtin_prefetch(&mesh.halfedge(c));
      }
    }
    // From the face's first corner as fv_range lists it (the face halfedge ends there), so
    // that a mesh made by mesh_from_topology reads back with the same numbering.
    // A halfedge's first vertex is where the one before it in the face ends.
    const HH last = mesh.halfedge_handle(f);
    const HH h0 = mesh.next_halfedge_handle(last);
    HH h = h0;
    int from = mesh.to_vertex_handle(last).idx();
    Index n = 0;
    do {
      om2q[std::size_t(h.idx())] = TopoIndex(t.from.size());
      if (t.valence[std::size_t(from)]++ == 0) t.vertex_halfedge[std::size_t(from)] = TopoIndex(t.from.size());
      t.from.push_back(from);
      t.edge.push_back(h.idx() >> 1);
      t.twin.push_back(h.idx());
      from = mesh.to_vertex_handle(h).idx();
      h = mesh.next_halfedge_handle(h);
      if (++n > Index(nh))
        throw MeshElementError(MeshElementError::Element::face, int(f.idx()),
                               "face " + std::to_string(f.idx()) + " does not close (corrupt links)");
    } while (h != h0);
    if (n < 3) throw MeshElementError(MeshElementError::Element::face, int(f.idx()),
                                      "face " + std::to_string(f.idx()) + " has fewer than 3 sides");
    if (n != 4) quads = false;
    t.face_start.push_back(TopoIndex(t.from.size()));
  }
  const Index nq = Index(t.from.size());
  for (Index q = 0; q < nq; ++q) {
    const TopoIndex om = t.twin[q], tw = om2q[std::size_t(om ^ 1)];
    t.twin[q] = tw;
    if (tw < 0) ++t.valence[std::size_t(mesh.to_vertex_handle(HH(int(om))).idx())];
  }
  reserve_huge(t.edge_halfedge, std::size_t(t.edge_count));
  t.edge_halfedge.resize(std::size_t(t.edge_count));
  for (Index e = 0; e < t.edge_count; ++e)
    t.edge_halfedge[e] = TopoIndex(om2q[2 * e] >= 0 ? om2q[2 * e] : om2q[2 * e + 1]);
  if (quads) {
    t.face_start.clear();
  } else {
    t.face_of.resize(std::size_t(nq));
    for (Index f = 0; f + 1 < Index(t.face_start.size()); ++f)
      for (Index q = t.face_start[f]; q < t.face_start[f + 1]; ++q) t.face_of[q] = TopoIndex(f);
  }
  // The walks below are chains of loads far apart too: the first steps of the walks 8 to 24
  // vertices on are prefetched, each from the one prefetched 8 vertices before.
  auto step_ahead = [&t](Index v, int steps) {
    Index q = t.vertex_halfedge[v];
    for (int s = 0; s < steps && q >= 0; ++s) q = t.twin[t.prev(q)];
    if (q >= 0) __builtin_prefetch(&t.twin[t.prev(q)]);
  };
  for (Index v = 0; v < t.vertex_count; ++v) {
    if (v + 24 < t.vertex_count) {
      step_ahead(v + 24, 0);
      step_ahead(v + 16, 1);
      step_ahead(v + 8, 2);
    }
    if (t.valence[v] == 0)
      throw MeshElementError(MeshElementError::Element::vertex, int(v),
                             "vertex " + std::to_string(v) + " is isolated (in no face)");
    // Manifold: turning around the vertex from one of its halfedges meets all its edges (a
    // vertex on the boundary is left to OpenMesh's own check).
    const Index q0 = t.vertex_halfedge[v];
    Index q = q0, count = 0;
    bool open = false;
    do {
      ++count;
      q = t.twin[t.prev(q)];
      if (q < 0) {
        open = true;
        break;
      }
    } while (q != q0 && count <= t.valence[v]);
    const bool manifold = open ? mesh.is_manifold(VH(int(v))) : count == t.valence[v];
    if (!manifold)
      throw MeshElementError(MeshElementError::Element::vertex, int(v), "vertex " + std::to_string(v) +
                             " is not manifold (its faces form more than one fan)");
  }
  return t;
}

EdgeKnots split_intervals(const PolyTopology& t, const Strips& s, std::vector<double> interval,
                          double ratio, const std::vector<double>& strip_ratio) {
  EdgeKnots k;
  k.left.resize(interval.size());
  k.right.resize(interval.size());
  k.along.resize(interval.size());
  for (Index e = 0; e < t.edge_count; ++e) {
    const Index st = s.of_edge[e];
    k.along[e] = char(!s.flipped[e]);
    double r = ratio;
    if (!strip_ratio.empty() && !std::isnan(strip_ratio[st])) r = strip_ratio[st];
    if (!(r > 0.0 && r < 1.0))
      throw InputError("ratio " + num(r) + " for the strip through " + edge_name(t, e) +
                       " is not inside (0, 1)");
    if (!s.orientable[st] && r != 0.5)
      throw InputError("the strip through " + edge_name(t, s.first_edge[st]) +
                       " is not orientable (a Moebius band): only the midpoint (ratio 0.5) is "
                       "defined there, got " + num(r));
    // The same products for every edge of a strip, so equal intervals split into equal parts.
    const double a = r * interval[e], b = interval[e] - a;
    k.left[e] = s.flipped[e] ? b : a;
    k.right[e] = s.flipped[e] ? a : b;
  }
  k.interval = std::move(interval);
  return k;
}

EdgeKnots refined_knots(const PolyTopology& t, const EdgeKnots& parent,
                        const std::vector<Index>& edge_point, const PolyTopology& out,
                        std::vector<double> intervals, double ratio) {
  Strips s = find_strips(out);
  if (!parent.along.empty() && !edge_point.empty()) {
    const Index nV = t.vertex_count;
    std::vector<Index> edge_of_point(std::size_t(out.vertex_count), -1);
    for (Index e = 0; e < t.edge_count; ++e)
      if (edge_point[std::size_t(e)] >= 0) edge_of_point[std::size_t(edge_point[std::size_t(e)])] = e;
    std::vector<char> decided(std::size_t(s.count), 0), reverse(std::size_t(s.count), 0);
    for (Index e2 = 0; e2 < out.edge_count; ++e2) {
      const Index st = s.of_edge[e2];
      if (decided[std::size_t(st)]) continue;
      const Index h2 = out.edge_halfedge[e2], p = out.from[h2], q = out.to(h2);
      // A piece of input edge e from its vertex p to its point q, or from its point p to q.
      Index e = -1;
      bool same = false;  // whether the piece runs as e's canonical halfedge does
      if (p < nV && edge_of_point[std::size_t(q)] >= 0) {
        e = edge_of_point[std::size_t(q)];
        same = t.from[t.edge_halfedge[e]] == p;
      } else if (q < nV && edge_of_point[std::size_t(p)] >= 0) {
        e = edge_of_point[std::size_t(p)];
        same = t.to(t.edge_halfedge[e]) == q;
      }
      if (e < 0) continue;
      const bool along = same == (parent.along[std::size_t(e)] != 0);
      decided[std::size_t(st)] = 1;
      reverse[std::size_t(st)] = char(along == (s.flipped[e2] != 0));  // find_strips' runs against
    }
    for (Index e2 = 0; e2 < out.edge_count; ++e2)
      if (reverse[std::size_t(s.of_edge[e2])]) s.flipped[e2] = char(!s.flipped[e2]);
  }
  return split_intervals(out, s, std::move(intervals), ratio);
}

void check_default_clamping(const PolyTopology& t, const std::vector<double>& iv, int degree) {
  // A vertex of more than 3 edges on the boundary is the level's to name first.
  for (Index h = 0; h < t.halfedge_count(); ++h)
    if (t.twin[h] < 0 && t.valence[t.from[h]] > 3) return;
  const int m = (degree - 1) / 2;
  const std::string why = "at degree " + std::to_string(degree) + " the quad-mesh path clamps the " +
                          (m == 1 ? std::string("strip") : std::to_string(m) + " strips") +
                          " along each boundary (the grid path's clamped ends, the default for a "
                          "mesh without knot data; docs/quad-meshes.md)";
  for (Index f = 0; f < t.face_count(); ++f) {
    const Index h0 = t.first_halfedge(f), n = t.face_size(f);
    if (n == 4) continue;
    for (Index k = 0; k < n; ++k)
      if (iv[std::size_t(t.edge[h0 + k])] == 0)
        throw MeshElementError(MeshElementError::Element::face, int(f),
                               "face " + std::to_string(f) + " has " + std::to_string(n) +
                                   " sides and lies next to the boundary, but " + why +
                                   ", and a face that is not a quad must lie farther inside");
  }
  for (Index h = 0; h < t.halfedge_count(); ++h) {
    if (t.twin[h] >= 0 || t.face_size(t.face(h)) != 4) continue;
    // Straight across from boundary halfedge h: through opposite sides of quads.
    Index x = h, quads = 1;
    for (;;) {
      const Index opposite = t.next(t.next(x));
      const Index y = t.twin[opposite];
      if (y < 0) break;
      if (t.face_size(t.face(y)) != 4 || quads >= degree) {
        quads = degree;  // (far enough, or not straight on: the level decides)
        break;
      }
      x = y;
      ++quads;
    }
    if (quads < degree)
      throw MeshElementError(MeshElementError::Element::vertex, int(t.from[h]),
                             "the mesh is only " + std::to_string(quads) + (quads == 1 ? " quad" : " quads") +
                                 " across from " + edge_name(t, t.edge[h]) +
                                 " on the boundary to the boundary again, but " + why +
                                 ", which needs at least " + std::to_string(degree) +
                                 " quads across");
  }
}

void set_strip_directions(Mesh& mesh, const PolyTopology& t, const EdgeKnots& knots, double r) {
  auto p = OpenMesh::getOrMakeProperty<HH, double>(mesh, kQuadRatioProperty);
  p.set_persistent(true);
  for (Index e = 0; e < t.edge_count; ++e) {
    // The mesh's halfedge that runs as the topology's canonical one.
    const Index c = t.edge_halfedge[e];
    HH hc = mesh.halfedge_handle(EH(int(e)), 0);
    if (mesh.from_vertex_handle(hc).idx() != t.from[c]) hc = mesh.opposite_halfedge_handle(hc);
    const HH same = knots.along[std::size_t(e)] ? hc : mesh.opposite_halfedge_handle(hc);
    p[same] = r;  // (r itself where it is read first: no 1 - (1 - r))
    p[mesh.opposite_halfedge_handle(same)] = 1.0 - r;
  }
}

namespace {

// The stored intervals of read_edge_knots: finite, non-negative, equal on the opposite sides of
// every quad, and all equal around a face that is not a quad.
void check_stored_intervals(const Mesh& mesh, const PolyTopology& t, const std::vector<double>& interval) {
  for (auto e : mesh.edges()) {
    const double h = interval[e.idx()];
    if (!std::isfinite(h))
      throw InputError(edge_name(mesh, e) + ": interval " + num(h) + " is not finite");
    if (h < 0) throw InputError(edge_name(mesh, e) + ": interval " + num(h) + " is negative");
  }
  for (Index f = 0; f < t.face_count(); ++f) {
    const Index h0 = t.first_halfedge(f), n = t.face_size(f);
    if (n == 4) {
      for (Index k = 0; k < 2; ++k) {
        const Index ea = t.edge[h0 + k], eb = t.edge[h0 + k + 2];
        if (interval[ea] != interval[eb])
          throw MeshElementError(MeshElementError::Element::face, int(f),
                                 "face " + std::to_string(f) + ": opposite edges " +
                                 edge_name(t, ea) + " and " + edge_name(t, eb) +
                                 " have different intervals " + num(interval[ea]) + " and " +
                                 num(interval[eb]) + " (intervals must be constant along each strip)");
      }
    } else {
      for (Index k = 1; k < n; ++k)
        if (interval[t.edge[h0 + k]] != interval[t.edge[h0]])
          throw MeshElementError(MeshElementError::Element::face, int(f),
                                 "face " + std::to_string(f) + " has " + std::to_string(n) +
                                 " sides and edges with different intervals (" +
                                 edge_name(t, t.edge[h0]) + ": " + num(interval[t.edge[h0]]) + ", " +
                                 edge_name(t, t.edge[h0 + k]) + ": " +
                                 num(interval[t.edge[h0 + k]]) +
                                 "): a face that is not a quad needs uniform knots");
    }
  }
}

}  // namespace

EdgeKnots read_edge_knots(const Mesh& mesh, const PolyTopology& t, double default_ratio) {
  std::vector<double> interval = edge_intervals(mesh);
  // Without stored intervals every edge has 1: nothing to check.
  const bool stored = OpenMesh::hasProperty<EH, double>(const_cast<Mesh&>(mesh), kQuadIntervalProperty);
  if (stored) check_stored_intervals(mesh, t, interval);
  const bool has_ratios = OpenMesh::hasProperty<HH, double>(const_cast<Mesh&>(mesh), kQuadRatioProperty);
  if (!has_ratios && default_ratio == 0.5) {
    // Midpoints everywhere: no strips needed (0.5 h is exact, so both parts are equal).
    EdgeKnots k;
    reserve_huge(k.left, interval.size());
    reserve_huge(k.right, interval.size());
    if (!stored) {  // every interval 1
      k.left.assign(interval.size(), 0.5);
      k.right.assign(interval.size(), 0.5);
    } else {
      for (const double h : interval) {
        k.left.push_back(0.5 * h);
        k.right.push_back(h - 0.5 * h);
      }
    }
    k.interval = std::move(interval);
    return k;
  }
  Strips s = find_strips(t);
  std::vector<double> strip_ratio(std::size_t(s.count), std::nan(""));
  std::vector<double> against(std::size_t(s.count), std::nan(""));  // the other halfedge's
  std::vector<Index> ratio_edge(std::size_t(s.count), -1);
  const std::vector<double> hr = halfedge_ratios(mesh);
  for (auto e : mesh.edges()) {
    if (!has_ratios) break;
    // Read the halfedge that runs along the strip's orientation first, so that a ratio set
    // by set_strip_ratio comes back bit for bit (no 1 - (1 - r)).
    const HH hc = om_canonical(mesh, e), ho = mesh.opposite_halfedge_handle(hc);
    const bool flipped = s.flipped[e.idx()] != 0;
    const HH ha = flipped ? ho : hc, hb = flipped ? hc : ho;
    const double r0 = hr[ha.idx()], r1 = hr[hb.idx()];
    double along;
    if (!std::isnan(r0)) {
      along = r0;
      if (!std::isnan(r1) && std::abs(r0 + r1 - 1.0) > 1e-12)
        throw InputError(edge_name(mesh, e) + ": the ratios " + num(r0) + " and " + num(r1) +
                         " of its two halfedges do not add up to 1");
    } else if (!std::isnan(r1)) {
      along = 1.0 - r1;
    } else {
      continue;
    }
    if (!(along > 0.0 && along < 1.0))
      throw InputError(edge_name(mesh, e) + ": ratio " + num(along) + " is not inside (0, 1)");
    const Index st = s.of_edge[e.idx()];
    if (std::isnan(strip_ratio[st])) {
      strip_ratio[st] = along;
      against[st] = r1;
      ratio_edge[st] = e.idx();
    } else if (std::abs(strip_ratio[st] - along) > 1e-12) {
      throw InputError(edge_name(mesh, e) + ": its ratio differs from that of " +
                       edge_name(t, ratio_edge[st]) +
                       " in the same strip (one new knot per strip)");
    }
  }
  // A strip's direction, for the levels after this one (which split at `default_ratio`): the
  // side whose stored ratio r was written as given, its twin holding 1 - r (set_strip_ratio,
  // set_strip_directions); where 1 - (1 - r) == r leaves both sides possible, the side whose
  // ratio is `default_ratio`; else find_strips'.
  std::vector<char> reverse(std::size_t(s.count), 0);
  bool any = false;
  for (Index st = 0; st < s.count; ++st) {
    const double along = strip_ratio[st], back = against[st];
    if (std::isnan(along) || std::isnan(back)) continue;
    const bool along_given = back == 1.0 - along, back_given = along == 1.0 - back;
    const bool flip = along_given != back_given ? back_given
                                                : along != default_ratio && back == default_ratio;
    if (flip) {
      reverse[st] = 1;
      strip_ratio[st] = back;
      any = true;
    }
  }
  if (any)
    for (Index e = 0; e < t.edge_count; ++e)
      if (reverse[std::size_t(s.of_edge[e])]) s.flipped[e] = char(!s.flipped[e]);
  for (Index f = 0; f < t.face_count(); ++f) {
    if (t.face_size(f) == 4) continue;
    const Index h0 = t.first_halfedge(f);
    for (Index k = 0; k < t.face_size(f); ++k) {
      const Index st = s.of_edge[t.edge[h0 + k]];
      const double r = std::isnan(strip_ratio[st]) ? default_ratio : strip_ratio[st];
      if (r != 0.5)
        throw MeshElementError(MeshElementError::Element::face, int(f),
                               "face " + std::to_string(f) + " is not a quad: its " +
                               edge_name(t, t.edge[h0 + k]) + " needs the midpoint ratio, got " + num(r));
    }
  }
  return split_intervals(t, s, std::move(interval), default_ratio, strip_ratio);
}

BoundaryRule boundary_rule_of(const Mesh& mesh, std::optional<BoundaryRule> requested, int degree) {
  if (requested) return *requested;
  if (const std::optional<BoundaryRule> stored = read_sharp_features(mesh).boundary) return *stored;
  auto& m = const_cast<Mesh&>(mesh);
  const bool knot_data = has_knot_data(mesh) || stored_degree(mesh) ||
                         OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(m, kQuadIntervalProperty);
  return knot_data || degree % 2 == 0 ? BoundaryRule::clamped : BoundaryRule::edge_only;
}

std::optional<int> stored_degree(const Mesh& mesh) {
  auto& m = const_cast<Mesh&>(mesh);
  if (!OpenMesh::hasProperty<void, int>(m, kQuadDegreeProperty)) return std::nullopt;
  auto p = OpenMesh::getProperty<void, int>(m, kQuadDegreeProperty);
  return p();
}

void set_edge_intervals(Mesh& mesh, const std::vector<double>& per_edge) {
  if (per_edge.size() != mesh.n_edges())
    throw InputError("got " + std::to_string(per_edge.size()) + " intervals for " +
                     std::to_string(mesh.n_edges()) + " edges");
  auto p = OpenMesh::getOrMakeProperty<EH, double>(mesh, kQuadIntervalProperty);
  p.set_persistent(true);
  for (auto e : mesh.edges()) p[e] = per_edge[e.idx()];
}

void set_edge_intervals(Mesh& mesh, double h) {
  auto p = OpenMesh::getOrMakeProperty<EH, double>(mesh, kQuadIntervalProperty);
  p.set_persistent(true);
  auto& values = mesh.property(p.getRawProperty()).data_vector();
  std::fill(values.begin(), values.end(), h);
}

void set_strip_interval(Mesh& mesh, EH edge, double h) {
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips s = find_strips(t);
  std::vector<double> iv = edge_intervals(mesh);
  const Index st = s.of_edge[edge.idx()];
  for (Index e = 0; e < t.edge_count; ++e)
    if (s.of_edge[e] == st) iv[e] = h;
  set_edge_intervals(mesh, iv);
}

void set_strip_ratio(Mesh& mesh, HH halfedge, double r) {
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips s = find_strips(t);
  const EH e0 = mesh.edge_handle(halfedge);
  const Index st = s.of_edge[e0.idx()];
  // Orientation bit of the given halfedge: its edge's bit, flipped if it is not canonical.
  const char b0 = char(s.flipped[e0.idx()] ^ (om_canonical(mesh, e0) == halfedge ? 0 : 1));
  const bool existed = OpenMesh::hasProperty<HH, double>(mesh, kQuadRatioProperty);
  auto p = OpenMesh::getOrMakeProperty<HH, double>(mesh, kQuadRatioProperty);
  p.set_persistent(true);
  if (!existed)  // unset halfedges read as "no ratio", not as 0
    for (auto h : mesh.halfedges()) p[h] = std::nan("");
  for (auto e : mesh.edges()) {
    if (s.of_edge[e.idx()] != st) continue;
    const HH hc = om_canonical(mesh, e);
    // r itself on the halfedge that runs the same way as the given one (no 1 - (1 - r)).
    const HH same = s.flipped[e.idx()] == b0 ? hc : mesh.opposite_halfedge_handle(hc);
    p[same] = r;
    p[mesh.opposite_halfedge_handle(same)] = 1.0 - r;
  }
}

void set_degree(Mesh& mesh, int degree) {
  // Through the raw handle: PropertyManager's set_persistent does not compile for mesh
  // properties (it asks the value, not the property, to be persistent).
  OpenMesh::MPropHandleT<int> h;
  if (!mesh.get_property_handle(h, kQuadDegreeProperty)) mesh.add_property(h, kQuadDegreeProperty);
  mesh.mproperty(h).set_persistent(true);
  mesh.property(h) = degree;
}

void set_weights(Mesh& mesh, const std::vector<double>& per_vertex) {
  if (per_vertex.size() != mesh.n_vertices())
    throw InputError("got " + std::to_string(per_vertex.size()) + " weights for " +
                     std::to_string(mesh.n_vertices()) + " vertices");
  auto p = OpenMesh::getOrMakeProperty<VH, double>(mesh, kQuadWeightProperty);
  p.set_persistent(true);
  for (auto v : mesh.vertices()) p[v] = per_vertex[v.idx()];
}

std::vector<double> edge_intervals(const Mesh& mesh) {
  auto& m = const_cast<Mesh&>(mesh);
  std::vector<double> out;
  reserve_huge(out, mesh.n_edges());
  out.assign(mesh.n_edges(), 1.0);
  if (OpenMesh::hasProperty<EH, double>(m, kQuadIntervalProperty)) {
    auto p = OpenMesh::getProperty<EH, double>(m, kQuadIntervalProperty);
    for (auto e : mesh.edges()) out[e.idx()] = p[e];
  }
  return out;
}

std::vector<double> halfedge_ratios(const Mesh& mesh) {
  auto& m = const_cast<Mesh&>(mesh);
  std::vector<double> out;
  if (OpenMesh::hasProperty<HH, double>(m, kQuadRatioProperty)) {
    out.assign(mesh.n_halfedges(), std::nan(""));
    auto p = OpenMesh::getProperty<HH, double>(m, kQuadRatioProperty);
    for (auto h : mesh.halfedges()) out[h.idx()] = p[h];
  }
  return out;
}

std::vector<double> vertex_weights(const Mesh& mesh) {
  auto& m = const_cast<Mesh&>(mesh);
  std::vector<double> out;
  if (OpenMesh::hasProperty<VH, double>(m, kQuadWeightProperty)) {
    auto p = OpenMesh::getProperty<VH, double>(m, kQuadWeightProperty);
    for (auto v : mesh.vertices()) out.push_back(p[v]);
  }
  return out;
}

void remove_quad_knot_data(Mesh& mesh) {
  OpenMesh::EPropHandleT<double> ep;
  if (mesh.get_property_handle(ep, kQuadIntervalProperty)) mesh.remove_property(ep);
  OpenMesh::HPropHandleT<double> hp;
  if (mesh.get_property_handle(hp, kQuadRatioProperty)) mesh.remove_property(hp);
  OpenMesh::MPropHandleT<int> mp;
  if (mesh.get_property_handle(mp, kQuadDegreeProperty)) mesh.remove_property(mp);
  OpenMesh::VPropHandleT<double> vp;
  if (mesh.get_property_handle(vp, kQuadWeightProperty)) mesh.remove_property(vp);
}

namespace {

// Directed uses of every undirected edge (smaller index first): (face, runs from the smaller index).
using EdgeUses = std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>>;

// mesh_from_polygons' checks of the points and of each face on its own (and of faces given
// twice); the edges' uses for the checks across faces.
EdgeUses checked_faces(const std::vector<std::array<double, 3>>& points,
                       const std::vector<std::vector<int>>& faces) {
  const int nv = int(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(points[k][std::size_t(c)]))
        throw MeshElementError(MeshElementError::Element::vertex, int(k),
                               "vertex " + std::to_string(k) + ": coordinate " + std::to_string(c) +
                                   " (" + num(points[k][std::size_t(c)]) + ") is not finite");
  EdgeUses uses;
  // Each face's sorted vertices, to find a face given twice (either way round).
  std::map<std::vector<int>, std::size_t> by_vertices;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& c = faces[f];
    const std::string fn = "face " + std::to_string(f);
    if (c.size() < 3) throw InputError(fn + " has fewer than 3 corners");
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] < 0 || c[i] >= nv)
        throw InputError(fn + ": vertex index " + std::to_string(c[i]) + " is out of range");
      for (std::size_t j = 0; j < i; ++j)
        if (c[i] == c[j])
          throw InputError(fn + " repeats vertex " + std::to_string(c[i]));
    }
    std::vector<int> sorted = c;
    std::sort(sorted.begin(), sorted.end());
    if (auto [it, fresh] = by_vertices.emplace(std::move(sorted), f); !fresh)
      throw MeshElementError(MeshElementError::Element::face, int(f),
                             fn + " duplicates face " + std::to_string(it->second) +
                                 " (the same vertices)");
    for (std::size_t i = 0; i < c.size(); ++i) {
      const int a = c[i], b = c[(i + 1) % c.size()];
      uses[{std::min(a, b), std::max(a, b)}].push_back({int(f), a < b});
    }
  }
  return uses;
}

}  // namespace

Mesh mesh_from_polygons(const std::vector<std::array<double, 3>>& points,
                        const std::vector<std::vector<int>>& faces) {
  const int nv = int(points.size());
  auto vname = [](int a, int b) {
    return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
  };
  // Directed uses of every undirected edge: (face, runs from the smaller index).
  const EdgeUses uses = checked_faces(points, faces);
  // Orientability: faces as nodes, an edge used twice asks for opposite senses; a parity
  // 2-colouring fails exactly when the surface is not orientable.
  const int nf = int(faces.size());
  std::vector<int> flip(std::size_t(nf), -1);
  std::vector<std::vector<std::pair<int, int>>> adj{std::size_t(nf)};  // (other face, same sense)
  std::pair<int, int> same_sense_edge{-1, -1};
  for (const auto& [key, u] : uses) {
    if (u.size() > 2)
      throw InputError(vname(key.first, key.second) + " is shared by " +
                       std::to_string(u.size()) + " faces (non-manifold edge)");
    if (u.size() == 2) {
      const int same = u[0].second == u[1].second ? 1 : 0;
      adj[std::size_t(u[0].first)].push_back({u[1].first, same});
      adj[std::size_t(u[1].first)].push_back({u[0].first, same});
      if (same && same_sense_edge.first < 0) same_sense_edge = key;
    }
  }
  bool orientable = true;
  for (int s0 = 0; s0 < nf && orientable; ++s0) {
    if (flip[std::size_t(s0)] >= 0) continue;
    flip[std::size_t(s0)] = 0;
    std::vector<int> stack{s0};
    while (!stack.empty() && orientable) {
      const int f = stack.back();
      stack.pop_back();
      for (auto [g, same] : adj[std::size_t(f)]) {
        const int want = flip[std::size_t(f)] ^ same;
        if (flip[std::size_t(g)] < 0) {
          flip[std::size_t(g)] = want;
          stack.push_back(g);
        } else if (flip[std::size_t(g)] != want) {
          orientable = false;
        }
      }
    }
  }
  if (!orientable)
    throw InputError("the surface is not orientable: its faces cannot be oriented consistently "
                     "(first conflict at " +
                     vname(same_sense_edge.first, same_sense_edge.second) + ")");
  if (same_sense_edge.first >= 0)
    throw InputError("the two faces at " + vname(same_sense_edge.first, same_sense_edge.second) +
                     " run the same way along it (inconsistent orientation; the surface is "
                     "orientable, flip one of them)");
  // Manifold vertices: the corners at a vertex, joined when they share an edge, form one fan.
  std::vector<std::vector<std::array<int, 2>>> corners{std::size_t(nv)};  // (prev, next) vertex
  for (const auto& c : faces)
    for (std::size_t i = 0; i < c.size(); ++i)
      corners[std::size_t(c[i])].push_back(
          {c[(i + c.size() - 1) % c.size()], c[(i + 1) % c.size()]});
  for (int v = 0; v < nv; ++v) {
    const auto& cs = corners[std::size_t(v)];
    if (cs.empty()) continue;
    std::vector<int> comp(cs.size());
    std::iota(comp.begin(), comp.end(), 0);
    std::function<int(int)> root = [&](int x) { return comp[std::size_t(x)] == x ? x : comp[std::size_t(x)] = root(comp[std::size_t(x)]); };
    for (std::size_t i = 0; i < cs.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (cs[i][1] == cs[j][0] || cs[i][0] == cs[j][1] || cs[i][0] == cs[j][0] ||
            cs[i][1] == cs[j][1])
          comp[std::size_t(root(int(i)))] = root(int(j));
    for (std::size_t i = 1; i < cs.size(); ++i)
      if (root(int(i)) != root(0))
        throw MeshElementError(MeshElementError::Element::vertex, int(v), "vertex " + std::to_string(v) +
                               " is not manifold (its faces form more than one fan)");
  }
  Mesh mesh;
  for (const auto& p : points) mesh.add_vertex(Mesh::Point(p[0], p[1], p[2]));
  std::vector<VH> hs;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    hs.clear();
    for (int i : faces[f]) hs.push_back(VH(i));
    if (!mesh.add_face(hs).is_valid())
      throw MeshElementError(MeshElementError::Element::face, int(f),
                             "face " + std::to_string(f) + " could not be added to the mesh");
  }
  return mesh;
}

}  // namespace nurbsub
