#include "nurbsub/mesh/grid_mesh.hpp"

#include <algorithm>
#include <iterator>
#include <limits>
#include <sstream>

#include "nurbsub/mesh/mesh_build.hpp"

namespace nurbsub {

namespace {

using VH = Mesh::VertexHandle;
using FH = Mesh::FaceHandle;
using HH = Mesh::HalfedgeHandle;
using EH = Mesh::EdgeHandle;

template <class... T>
std::string cat(const T&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  return s.str();
}

[[noreturn]] void vertex_error(VH v, const std::string& what) {
  throw MeshElementError(MeshElementError::Element::vertex, v.idx(), what);
}
[[noreturn]] void face_error(FH f, const std::string& what) {
  throw MeshElementError(MeshElementError::Element::face, f.idx(), what);
}

enum class Shape { rectangle, tube, torus };

struct BoundaryLoop {
  VH lowest;             // vertex of lowest index on the loop
  Index length = 0;      // edges
  Index corners = 0;     // vertices with two neighbours
  VH odd_vertex;         // a vertex with neither 2 nor 3 neighbours, if any
  unsigned odd_valence = 0;
  bool valid_outer() const { return !odd_vertex.is_valid() && corners == 4; }
  bool valid_end() const { return !odd_vertex.is_valid() && corners == 0; }
};

// Per-element counts from one pass over the halfedges.
struct Counts {
  std::vector<int> valence;   // outgoing halfedges of each vertex
  std::vector<int> gaps;      // of them, boundary halfedges (more than one: non-manifold)
  std::vector<int> face_size;
  std::vector<HH> boundary;   // every boundary halfedge, by index
};

// OpenMesh trusts the connectivity it reads from .om files; a damaged file can hold handles out
// of range or links that do not close up, and every circulator would then misbehave. One pass
// over the halfedges checks and counts, one over the vertices and one over the faces check.
Counts check_connectivity(const Mesh& m, LinkCheck links) {
  const int nv = int(m.n_vertices()), nf = int(m.n_faces()), nh = int(m.n_halfedges());
  auto corrupt = [](const std::string& what) {
    throw InputError("the mesh's connectivity is inconsistent (a damaged file?): " + what);
  };
  auto in = [](int idx, int n) { return idx >= 0 && idx < n; };
  Counts c;
  c.valence.assign(std::size_t(nv), 0);
  c.gaps.assign(std::size_t(nv), 0);
  c.face_size.assign(std::size_t(nf), 0);
  auto out_of_range = [&](int k) {
    const HH h(k);
    const FH f = m.face_handle(h);
    return !in(m.to_vertex_handle(h).idx(), nv) || !in(m.next_halfedge_handle(h).idx(), nh) ||
           !in(m.prev_halfedge_handle(h).idx(), nh) || (f.is_valid() && !in(f.idx(), nf));
  };
  auto range_error = [&](int k) {
    corrupt(cat("halfedge ", k, " links to an element that does not exist"));
  };
  const bool check = links == LinkCheck::full;
  for (int k = 0; k < nh; ++k) {
    const HH h(k);
    const VH from = m.from_vertex_handle(h);
    const FH f = m.face_handle(h);
    if (check) {
      const HH next = m.next_halfedge_handle(h);
      if (out_of_range(k) || !in(from.idx(), nv)) range_error(out_of_range(k) ? k : k ^ 1);
      if (from == m.to_vertex_handle(h))
        corrupt(cat("halfedge ", k, " starts and ends at vertex ", from.idx()));
      // (Only indices checked above are followed: next's own links are read, not followed.)
      if (m.prev_halfedge_handle(next) != h ||
          m.from_vertex_handle(next) != m.to_vertex_handle(h) || m.face_handle(next) != f) {
        // A dangling link further on is the better diagnosis.
        for (int later = k + 1; later < nh; ++later)
          if (out_of_range(later)) range_error(later);
        corrupt(cat("halfedge ", k, " and its successor do not fit together"));
      }
    }
    ++c.valence[std::size_t(from.idx())];
    if (f.is_valid()) {
      ++c.face_size[std::size_t(f.idx())];
    } else {
      ++c.gaps[std::size_t(from.idx())];
      c.boundary.push_back(h);
    }
  }
  if (!check) return c;
  // The cycle below is a chain of dependent loads: its first record is prefetched 16 vertices
  // ahead and its second 8 ahead (read from the first, in cache by then).
  auto hin = [&](HH h) { return in(h.idx(), nh); };
  constexpr int kAhead = 16;
  for (int k = 0; k < nv; ++k) {
    if (k + kAhead < nv) {
      const HH ahead = m.halfedge_handle(VH(k + kAhead));
      if (hin(ahead)) __builtin_prefetch(&m.halfedge(ahead));
    }
    if (k + kAhead / 2 < nv) {
      const HH ahead = m.halfedge_handle(VH(k + kAhead / 2));
      if (hin(ahead)) {
        const HH n = m.next_halfedge_handle(m.opposite_halfedge_handle(ahead));
        if (hin(n)) __builtin_prefetch(&m.halfedge(n));
      }
    }
    const HH first = m.halfedge_handle(VH(k));
    if (!first.is_valid()) {
      if (c.valence[std::size_t(k)] > 0)
        corrupt(cat("vertex ", k, " has edges but no halfedge"));
      continue;
    }
    if (!in(first.idx(), nh) || m.from_vertex_handle(first) != VH(k))
      corrupt(cat("vertex ", k, " has a halfedge that does not start at it"));
    // OpenMesh keeps a boundary halfedge as a boundary vertex's own.
    if (c.gaps[std::size_t(k)] > 0 && m.face_handle(first).is_valid())
      corrupt(cat("boundary vertex ", k, " does not start at its boundary halfedge"));
    // Around each vertex one cycle must reach all of its outgoing halfedges.
    int count = 0;
    HH h = first;
    do {
      h = m.next_halfedge_handle(m.opposite_halfedge_handle(h));
      ++count;
    } while (h != first && count <= c.valence[std::size_t(k)]);
    if (count != c.valence[std::size_t(k)])
      corrupt(cat("the edges around vertex ", k, " do not form one cycle"));
  }
  for (int k = 0; k < nf; ++k) {
    const HH first = m.halfedge_handle(FH(k));
    if (!in(first.idx(), nh) || m.face_handle(first) != FH(k))
      corrupt(cat("face ", k, " has a halfedge that is not in it"));
    // Its loop of next links must reach all of its halfedges.
    int count = 0;
    HH h = first;
    do {
      h = m.next_halfedge_handle(h);
      ++count;
    } while (h != first && count <= c.face_size[std::size_t(k)]);
    if (count != c.face_size[std::size_t(k)])
      corrupt(cat("the halfedges of face ", k, " do not form one loop"));
  }
  return c;
}

}  // namespace

void check_links(const Mesh& m) { (void)check_connectivity(m, LinkCheck::full); }

namespace {

Counts check_elements(const Mesh& m, LinkCheck links) {
  if (m.n_faces() == 0) throw InputError("the mesh has no faces");
  // Handles are used as indices below: deleted elements would leave gaps.
  if (std::size_t(std::distance(m.vertices().begin(), m.vertices().end())) != m.n_vertices() ||
      std::size_t(std::distance(m.faces().begin(), m.faces().end())) != m.n_faces())
    throw InputError("the mesh has deleted elements; call garbage_collection() first");
  Counts c = check_connectivity(m, links);
  for (std::size_t f = 0; f < c.face_size.size(); ++f)
    if (c.face_size[f] != 4)
      face_error(FH(int(f)), cat("face ", f, " has ", c.face_size[f],
                                 " vertices; a grid has only quads"));
  for (std::size_t v = 0; v < c.valence.size(); ++v) {
    if (c.valence[v] == 0) vertex_error(VH(int(v)), cat("vertex ", v, " belongs to no face (isolated)"));
    if (c.gaps[v] > 1)
      vertex_error(VH(int(v)), cat("vertex ", v, " is non-manifold: ", c.gaps[v],
                                   " separate fans of faces meet there"));
  }
  return c;
}

void check_connected(const Mesh& m) {
  const std::size_t n = m.n_vertices();
  std::vector<int> component(n, -1);
  int components = 0;
  VH first_stray;
  for (std::size_t s = 0; s < n; ++s) {
    if (component[s] >= 0) continue;
    if (components == 1) first_stray = m.vertex_handle(unsigned(s));
    std::vector<VH> stack{m.vertex_handle(unsigned(s))};
    component[s] = components;
    while (!stack.empty()) {
      VH v = stack.back();
      stack.pop_back();
      for (VH w : m.vv_range(v))
        if (component[std::size_t(w.idx())] < 0) {
          component[std::size_t(w.idx())] = components;
          stack.push_back(w);
        }
    }
    ++components;
  }
  if (components > 1)
    vertex_error(first_stray, cat("the mesh has ", components, " connected components: vertex ",
                                  first_stray.idx(), " is not connected to vertex 0"));
}

void check_interior_valence(const Counts& c) {
  for (std::size_t v = 0; v < c.valence.size(); ++v)
    if (c.gaps[v] == 0 && c.valence[v] != 4)
      vertex_error(VH(int(v)), cat("vertex ", v, " is extraordinary: it has ", c.valence[v],
                                   " neighbours inside the mesh, a grid vertex has 4"));
}

std::vector<BoundaryLoop> boundary_loops(const Mesh& m, const Counts& c) {
  std::vector<BoundaryLoop> loops;
  std::vector<char> done(m.n_halfedges(), 0);
  for (HH start : c.boundary) {
    if (done[std::size_t(start.idx())]) continue;
    BoundaryLoop loop;
    HH h = start;
    do {
      done[std::size_t(h.idx())] = 1;
      VH v = m.to_vertex_handle(h);
      ++loop.length;
      if (!loop.lowest.is_valid() || v.idx() < loop.lowest.idx()) loop.lowest = v;
      const unsigned k = unsigned(c.valence[std::size_t(v.idx())]);
      if (k == 2) {
        ++loop.corners;
      } else if (k != 3 && !loop.odd_vertex.is_valid()) {
        loop.odd_vertex = v;
        loop.odd_valence = k;
      }
      h = m.next_halfedge_handle(h);
    } while (h != start && loop.length <= Index(m.n_halfedges()));
    loops.push_back(loop);
  }
  std::sort(loops.begin(), loops.end(), [](const BoundaryLoop& a, const BoundaryLoop& b) {
    return a.lowest.idx() < b.lowest.idx();
  });
  return loops;
}

[[noreturn]] void boundary_valence_error(const BoundaryLoop& loop) {
  vertex_error(loop.odd_vertex, cat("boundary vertex ", loop.odd_vertex.idx(), " has ",
                                    loop.odd_valence,
                                    " neighbours; a grid's boundary vertices have 3, its four "
                                    "corners 2"));
}

[[noreturn]] void hole_error(const BoundaryLoop& hole, std::size_t loops) {
  vertex_error(hole.lowest, cat("the mesh has a hole: ", loops,
                                " boundary loops, one more than the grid's shape allows; the "
                                "extra loop passes through vertex ",
                                hole.lowest.idx(), " (", hole.length, " edges)"));
}

Shape classify(const Mesh& m, const Counts& c) {
  const std::vector<BoundaryLoop> loops = boundary_loops(m, c);
  if (loops.empty()) return Shape::torus;
  if (loops.size() == 1) {
    const BoundaryLoop& b = loops[0];
    if (b.odd_vertex.is_valid()) boundary_valence_error(b);
    if (b.corners != 4)
      vertex_error(b.lowest, cat("the boundary through vertex ", b.lowest.idx(), " has ",
                                 b.corners,
                                 " corners (vertices with 2 neighbours); an open grid has 4"));
    return Shape::rectangle;
  }
  if (loops.size() == 2) {
    if (loops[0].valid_end() && loops[1].valid_end()) return Shape::tube;
    if (loops[0].valid_outer()) hole_error(loops[1], 2);
    if (loops[1].valid_outer()) hole_error(loops[0], 2);
    for (const BoundaryLoop& b : loops)
      if (b.odd_vertex.is_valid()) boundary_valence_error(b);
    hole_error(loops[1], 2);
  }
  // Three or more loops: name one that cannot be a grid's own boundary.
  for (const BoundaryLoop& b : loops)
    if (b.odd_vertex.is_valid()) hole_error(b, loops.size());
  for (const BoundaryLoop& b : loops)
    if (!b.valid_outer() && !b.valid_end()) hole_error(b, loops.size());
  hole_error(loops.back(), loops.size());
}

// Where the grid walk starts: nodes (0, 0) and (1, 0), and on which side of their edge the
// face of cell (0, 0) lies (true: on the halfedge origin -> u_next).
struct Start {
  VH origin, u_next;
  bool sense = true;
};

Start canonical_start(const Mesh& m, Shape shape) {
  Start s;
  if (shape == Shape::rectangle) {
    for (VH v : m.vertices())
      if (m.is_boundary(v) && m.valence(v) == 2) {
        s.origin = v;
        break;
      }
    for (HH h : m.voh_range(s.origin))
      if (!m.is_boundary(h)) s.u_next = m.to_vertex_handle(h);
  } else if (shape == Shape::tube) {
    for (VH v : m.vertices())
      if (m.is_boundary(v)) {
        s.origin = v;
        break;
      }
    for (HH h : m.voh_range(s.origin))
      if (!m.is_boundary(h) && m.is_boundary(m.edge_handle(h))) s.u_next = m.to_vertex_handle(h);
  } else {
    s.origin = m.vertex_handle(0);
    VH lowest;
    for (VH w : m.vv_range(s.origin))
      if (!lowest.is_valid() || w.idx() < lowest.idx()) lowest = w;
    // lowest is node (0, 1): in the face on lowest -> origin, origin is followed by node (1, 0).
    HH h = m.find_halfedge(lowest, s.origin);
    s.u_next = m.to_vertex_handle(m.next_halfedge_handle(h));
  }
  s.sense = true;
  return s;
}

Start hinted_start(const Mesh& m, Shape shape, const GridOrientation& hint) {
  const int n = int(m.n_vertices());
  for (int v : {hint.origin, hint.u_next})
    if (v < 0 || v >= n)
      throw InputError(cat("the stored grid orientation names vertex ", v, " but the mesh has ",
                           n, " vertices"));
  Start s;
  s.origin = m.vertex_handle(unsigned(hint.origin));
  s.u_next = m.vertex_handle(unsigned(hint.u_next));
  HH h = m.find_halfedge(s.origin, s.u_next);
  if (!h.is_valid())
    throw InputError(cat("the stored grid orientation names vertices ", hint.origin, " and ",
                         hint.u_next, " as grid nodes (0,0) and (1,0), but they are not neighbours"));
  if (shape == Shape::rectangle && !(m.is_boundary(s.origin) && m.valence(s.origin) == 2))
    throw InputError(cat("the stored grid orientation names vertex ", hint.origin,
                         " as grid node (0,0), but it is not a corner of the grid"));
  if (shape == Shape::tube && !m.is_boundary(s.origin))
    throw InputError(cat("the stored grid orientation names vertex ", hint.origin,
                         " as grid node (0,0), but it is not on a boundary of the tube"));
  s.sense = !m.is_boundary(h);
  return s;
}

// The halfedge b -> c that continues the grid line a -> b (given as halfedge h), or none where
// the line ends at the boundary.
HH straight_on(const Mesh& m, HH h) {
  const VH a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
  if (!m.is_boundary(b)) {
    // Four faces around b and none of its halfedges on a boundary: across the face of h and
    // the next face around b lies the opposite edge.
    return m.next_halfedge_handle(m.opposite_halfedge_handle(m.next_halfedge_handle(h)));
  }
  if (!m.is_boundary(m.edge_handle(h)) || m.valence(b) == 2) return HH();
  for (HH out : m.voh_range(b))
    if (m.to_vertex_handle(out) != a && m.is_boundary(m.edge_handle(out))) return out;
  return HH();
}

}  // namespace

Mesh build_grid_mesh(const Grid& g, bool periodic_u, bool periodic_v, GridTopology* topology,
                     const std::function<void(Mesh&)>& add_properties) {
  if (g.dim > 3)
    throw InputError(cat("a mesh holds 3D points, the grid has ", g.dim, " coordinates"));
  auto copy_points = [&](GridView out) {
    if (g.dim == 3) {
      std::copy(g.coords.begin(), g.coords.end(), out.data);
      return;
    }
    for (Index p = 0; p < g.nu * g.nv; ++p)
      for (int c = 0; c < 3; ++c) out.data[3 * p + c] = c < g.dim ? g.coords[std::size_t(p * g.dim + c)] : 0.0;
  };
  return build_grid_mesh(g.nu, g.nv, periodic_u, periodic_v, copy_points, topology,
                         add_properties);
}

Mesh build_grid_mesh(Index nu_, Index nv_, bool periodic_u, bool periodic_v,
                     const std::function<void(GridView)>& write_points, GridTopology* topology,
                     const std::function<void(Mesh&)>& add_properties) {
  for (int axis = 0; axis < 2; ++axis) {
    const Index n = axis == 0 ? nu_ : nv_;
    const bool periodic = axis == 0 ? periodic_u : periodic_v;
    if (n < (periodic ? 3 : 2))
      throw InputError(cat("a grid mesh needs at least ", periodic ? 3 : 2, " points along ",
                           axis == 0 ? "u" : "v", " (", periodic ? "periodic" : "open", "), got ",
                           n));
    if (n > (Index(1) << 28))
      throw InputError(cat("a grid mesh of ", n, " points along ", axis == 0 ? "u" : "v",
                           " is too large for OpenMesh's 32-bit handles"));
  }
  GridTopology t;
  t.nu = nu_;
  t.nv = nv_;
  t.periodic_u = periodic_u;
  t.periodic_v = periodic_v;
  const Index nu = nu_, nv = nv_, cu = t.cells_u(), cv = t.cells_v();
  const Index n_edges = cu * nv + cv * nu, n_faces = cu * cv;
  if (nu * nv + 2 * n_edges + n_faces > Index(std::numeric_limits<int>::max()))
    throw InputError(cat("a grid mesh of ", nu, " x ", nv,
                         " points is too large for OpenMesh's 32-bit handles"));

  // One resize, then every link written in place: add_face's searches and per-element property
  // resizing cost far more than the mesh itself.
  Mesh m;
  if (add_properties) add_properties(m);
  size_fresh_mesh(m, std::size_t(nu * nv), std::size_t(n_edges), std::size_t(n_faces));
  // OpenMesh's points are 3 contiguous doubles each (checked at compile time below).
  static_assert(sizeof(Mesh::Point) == 3 * sizeof(double));
  write_points(GridView{nu, nv, 3, m.property(m.points_pph()).data_vector().data()->data()});
  auto vh = [&](Index i, Index j) { return VH(int(i * nv + j)); };
  // Halfedge 0 of an edge runs from node (i, j) to (i + 1, j) or (i, j + 1), halfedge 1 back.
  auto uh = [&](Index i, Index j, int side) { return HH(int(2 * t.u_edge(i, j).idx() + side)); };
  auto vhh = [&](Index i, Index j, int side) { return HH(int(2 * t.v_edge(i, j).idx() + side)); };
  // One pass over the faces sets every link of their halfedges (the boundary's come after).
  for (Index i = 0; i < cu; ++i) {
    const Index i1 = i + 1 == nu ? 0 : i + 1;
    for (Index j = 0; j < cv; ++j) {
      const Index j1 = j + 1 == nv ? 0 : j + 1;
      const FH f(int(i * cv + j));
      const HH h[4] = {uh(i, j, 0), vhh(i1, j, 0), uh(i, j1, 1), vhh(i, j, 1)};
      const VH to[4] = {vh(i1, j), vh(i1, j1), vh(i, j1), vh(i, j)};
      for (int k = 0; k < 4; ++k) {
        m.set_vertex_handle(h[k], to[k]);
        m.set_face_handle(h[k], f);
        m.set_next_halfedge_handle(h[k], h[(k + 1) & 3]);  // sets the prev link too
      }
      // As add_face does: the face's halfedge ends at its first corner, where fv_range starts.
      m.set_halfedge_handle(f, h[3]);
      m.set_halfedge_handle(vh(i, j), h[0]);
    }
  }
  // Boundary loops run against the faces' winding; a boundary vertex keeps its outgoing
  // boundary halfedge (OpenMesh's is_boundary(vertex) relies on it).
  struct Link {
    HH h;
    VH to;
  };
  std::vector<Link> loop;
  auto close_loop = [&] {
    for (const Link& l : loop) m.set_vertex_handle(l.h, l.to);
    for (std::size_t k = 0; k < loop.size(); ++k) {
      m.set_next_halfedge_handle(loop[k].h, loop[(k + 1) % loop.size()].h);
      m.set_halfedge_handle(m.from_vertex_handle(loop[k].h), loop[k].h);
    }
    loop.clear();
  };
  // Along v = 0 towards lower i, along i = 0 towards higher j, along v = nv - 1 towards higher
  // i, along i = nu - 1 towards lower j.
  auto bottom = [&](Index i) { loop.push_back({uh(i, 0, 1), vh(i, 0)}); };
  auto left = [&](Index j) { loop.push_back({vhh(0, j, 0), vh(0, j + 1 == nv ? 0 : j + 1)}); };
  auto top = [&](Index i) { loop.push_back({uh(i, nv - 1, 0), vh(i + 1 == nu ? 0 : i + 1, nv - 1)}); };
  auto right = [&](Index j) { loop.push_back({vhh(nu - 1, j, 1), vh(nu - 1, j)}); };
  if (!periodic_u && !periodic_v) {
    for (Index i = cu - 1; i >= 0; --i) bottom(i);
    for (Index j = 0; j < cv; ++j) left(j);
    for (Index i = 0; i < cu; ++i) top(i);
    for (Index j = cv - 1; j >= 0; --j) right(j);
    close_loop();
  } else if (!periodic_v) {
    for (Index i = nu - 1; i >= 0; --i) bottom(i);
    close_loop();
    for (Index i = 0; i < nu; ++i) top(i);
    close_loop();
  } else if (!periodic_u) {
    for (Index j = 0; j < nv; ++j) left(j);
    close_loop();
    for (Index j = nv - 1; j >= 0; --j) right(j);
    close_loop();
  }
  if (topology) *topology = std::move(t);
  return m;
}

Mesh::FaceHandle face_with(const Mesh& mesh, Mesh::VertexHandle a, Mesh::VertexHandle b,
                           Mesh::VertexHandle c) {
  HH h = mesh.find_halfedge(a, b);
  if (!h.is_valid()) return FH();
  for (HH side : {h, mesh.opposite_halfedge_handle(h)}) {
    FH f = mesh.face_handle(side);
    if (!f.is_valid()) continue;
    for (VH v : mesh.fv_range(f))
      if (v == c) return f;
  }
  return FH();
}

namespace {

// The grid walk. It runs along v first, so that for meshes stored row-major with j fastest
// (as this library and most grid exporters write them) it reads memory in order: line 0 from
// node (0, 0) through node (0, 1), then one strip of faces at a time towards growing i on the
// side of cell (0, 0), following halfedges only (no searches). Every vertex and face is checked
// to be reached exactly once. Nodes and edges come out row-major (j fastest) directly.
GridTopology walk_grid(const Mesh& m, const Counts& counts, std::optional<GridOrientation> hint) {
  check_interior_valence(counts);
  const Shape shape = classify(m, counts);
  const Start start = hint ? hinted_start(m, shape, *hint) : canonical_start(m, shape);
  const std::size_t n = m.n_vertices();

  // The face of cell (0, 0): (0,0), (1,0), (1,1), (0,1) in the faces' winding when they
  // follow u x v, else (1,0), (0,0), (0,1), (1,1).
  const HH u0 = m.find_halfedge(start.origin, start.u_next);
  const HH cell0 = start.sense ? u0 : m.opposite_halfedge_handle(u0);
  if (!m.face_handle(cell0).is_valid())
    vertex_error(start.origin, cat("the edge from vertex ", start.origin.idx(), " to vertex ",
                                   start.u_next.idx(), " has no face: not a grid"));
  // Line 0 (i = 0) starts with the halfedge node (0, 0) -> node (0, 1) of that quad.
  const HH first = start.sense ? m.opposite_halfedge_handle(m.prev_halfedge_handle(cell0))
                               : m.next_halfedge_handle(cell0);
  const VH v_next = m.to_vertex_handle(first);
  // Along the line (0, j) -> (0, j + 1) the face of cell (0, j) lies on the other side than it
  // does along (i, 0) -> (i + 1, 0).
  const bool line_sense = !start.sense;

  // Line 0, with its halfedges node (0, j) -> node (0, j + 1).
  std::vector<VH> nodes;
  nodes.reserve(n);
  nodes.push_back(start.origin);
  nodes.push_back(v_next);
  std::vector<HH> line{first};
  bool periodic_v = false;
  for (;;) {
    const HH next = straight_on(m, line.back());
    if (!next.is_valid()) break;
    const VH w = m.to_vertex_handle(next);
    if (w == start.origin) {
      const HH again = straight_on(m, next);
      if (!again.is_valid() || m.to_vertex_handle(again) != v_next)
        vertex_error(start.origin, cat("the grid line through vertex ", start.origin.idx(),
                                       " does not close up smoothly"));
      line.push_back(next);
      periodic_v = true;
      break;
    }
    if (nodes.size() >= n)
      vertex_error(w, cat("the grid line through vertex ", w.idx(), " does not close up"));
    nodes.push_back(w);
    line.push_back(next);
  }
  const Index nv = Index(nodes.size());
  const Index cells_v = periodic_v ? nv : nv - 1;

  // Further lines i = 1, 2, ...; edge arrays are indexed like the nodes (i * nv + j).
  // Grid position of each vertex, -1 until reached (OpenMesh's handles are ints, so are these).
  std::vector<int> slot(n, -1);
  for (Index j = 0; j < nv; ++j) slot[std::size_t(nodes[std::size_t(j)].idx())] = int(j);
  std::vector<char> face_seen(m.n_faces(), 0);
  std::size_t faces_seen = 0;
  std::vector<EH> u_edges, v_edges;
  u_edges.reserve(n);
  v_edges.reserve(n);
  std::vector<VH> up(static_cast<std::size_t>(nv));
  std::vector<HH> up_line(static_cast<std::size_t>(cells_v));
  std::vector<EH> across(static_cast<std::size_t>(nv));
  bool periodic_u = false;
  for (Index i = 0;; ++i) {
    for (Index j = 0; j < nv; ++j)
      v_edges.push_back(j < cells_v ? m.edge_handle(line[std::size_t(j)]) : EH());
    std::fill(up.begin(), up.end(), VH());
    auto place = [&](Index j, VH v) {
      VH& s = up[std::size_t(j)];
      if (s.is_valid() && s != v)
        vertex_error(v, cat("vertex ", v.idx(), " and vertex ", s.idx(),
                            " both claim grid node (", i + 1, ",", j,
                            "): the mesh is not a single structured grid"));
      s = v;
    };
    Index found = 0;
    VH missing;
    for (Index j = 0; j < cells_v; ++j) {
      const HH h = line[std::size_t(j)];  // node (i, j) -> node (i, j + 1)
      const HH side = line_sense ? h : m.opposite_halfedge_handle(h);
      const FH f = m.face_handle(side);
      if (!f.is_valid()) {
        if (!missing.is_valid()) missing = m.from_vertex_handle(h);
        continue;
      }
      ++found;
      if (face_seen[std::size_t(f.idx())])
        face_error(f, cat("face ", f.idx(),
                          " is reached twice while walking the grid: the mesh is not a single "
                          "structured grid (a twisted seam?)"));
      face_seen[std::size_t(f.idx())] = 1;
      ++faces_seen;
      const HH n1 = m.next_halfedge_handle(side), n2 = m.next_halfedge_handle(n1),
               n3 = m.next_halfedge_handle(n2);
      const VH c1 = m.to_vertex_handle(n1), c2 = m.to_vertex_handle(n2);
      // side = a->b (a = (i, j), b = (i, j+1)): c1 = (i+1, j+1), c2 = (i+1, j), n2 the far edge
      // backwards; side = b->a: c1 = (i+1, j), c2 = (i+1, j+1), n2 the far edge forwards.
      place(j, line_sense ? c2 : c1);
      place((j + 1) % nv, line_sense ? c1 : c2);
      up_line[std::size_t(j)] = line_sense ? m.opposite_halfedge_handle(n2) : n2;
      across[std::size_t(j)] = m.edge_handle(line_sense ? n3 : n1);
      across[std::size_t((j + 1) % nv)] = m.edge_handle(line_sense ? n1 : n3);
    }
    if (found == 0) {
      u_edges.resize(v_edges.size());  // the last line has no u edges
      break;
    }
    if (found < cells_v)
      vertex_error(missing, cat("the grid's line through vertex ", missing.idx(),
                                " has faces on one side only in part: the mesh is not a single "
                                "structured grid"));
    u_edges.insert(u_edges.end(), across.begin(), across.end());
    if (up[0] == nodes[0]) {
      for (Index j = 0; j < nv; ++j)
        if (up[std::size_t(j)] != nodes[std::size_t(j)])
          vertex_error(up[std::size_t(j)],
                       cat("the grid closes up along u with a shift at vertex ",
                           up[std::size_t(j)].idx(), ": a twisted seam is not a tensor-product grid"));
      periodic_u = true;
      break;
    }
    for (Index j = 0; j < nv; ++j) {
      VH v = up[std::size_t(j)];
      int& s = slot[std::size_t(v.idx())];
      if (s >= 0)
        vertex_error(v, cat("vertex ", v.idx(), " is reached twice while walking the grid, as node (",
                            s / nv, ",", s % nv, ") and as node (", i + 1, ",", j,
                            "): the mesh is not a single structured grid (a twisted seam?)"));
      s = int(nodes.size());
      nodes.push_back(v);
    }
    line.assign(up_line.begin(), up_line.end());
  }

  if (nodes.size() != n)
    for (VH v : m.vertices())
      if (slot[std::size_t(v.idx())] < 0)
        vertex_error(v, cat("vertex ", v.idx(),
                            " is not on the grid: the mesh is not a single structured grid"));
  if (faces_seen != m.n_faces())
    for (FH f : m.faces())
      if (!face_seen[std::size_t(f.idx())])
        face_error(f, cat("face ", f.idx(),
                          " is not on the grid: the mesh is not a single structured grid"));
  const int periodic = int(periodic_u) + int(periodic_v);
  if ((shape == Shape::rectangle && periodic != 0) || (shape == Shape::tube && periodic != 1) ||
      (shape == Shape::torus && periodic != 2))
    throw InputError("the mesh's grid lines do not match its boundary: not a single structured grid");
  GridTopology g;
  g.nu = Index(nodes.size()) / nv;
  g.nv = nv;
  g.periodic_u = periodic_u;
  g.periodic_v = periodic_v;
  g.faces_follow_uv = start.sense;
  g.nodes = std::move(nodes);
  g.u_edges = std::move(u_edges);
  g.v_edges = std::move(v_edges);
  return g;
}

}  // namespace

GridTopology recover_grid(const Mesh& m, std::optional<GridOrientation> hint, LinkCheck links) {
  const Counts counts = check_elements(m, links);
  try {
    return walk_grid(m, counts, hint);
  } catch (const InputError&) {
    // A mesh of several pieces fails somewhere in the walk; the pieces are the cause to name.
    // (A walk that succeeds reaches every vertex, so the mesh is connected.)
    check_connected(m);
    throw;
  }
}

}  // namespace nurbsub
