// The subdivision matrix read off the quad path by position (docs/spec/quad-meshes.md §3).
#include "nurbsub/analysis/subdivision_matrix.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/quad_level.hpp"

namespace nurbsub {
namespace {

constexpr double kPi = std::numbers::pi;
// Largest neighbourhood analysed (dense: 6000^2 doubles are 288 MB).
constexpr int kMaxMatrixRows = 6000;

EdgeKnots uniform_knots(Index edges, double interval) {
  EdgeKnots k;
  k.interval.assign(std::size_t(edges), interval);
  k.left.assign(std::size_t(edges), 0.5 * interval);
  k.right.assign(std::size_t(edges), interval - 0.5 * interval);
  return k;
}

int default_rings(int degree, int valence, const EvRule& rule) {
  if (degree % 2 == 0) return degree / 2 - 1;
  int r = (degree - 1) / 2;
  // The valence-3 final stage reads the vertices diagonal to the EV before the step, which are
  // at position (2, 2) of the refined neighbourhood.
  if (valence == 3 && rule.has_final_stage(degree)) r = std::max(r, 2);
  return r;
}

void check_regular(const PolyTopology& t, const std::vector<Index>& v, std::size_t skip_centre,
                   const char* what) {
  std::vector<Index> sorted(v);
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw InputError(std::string("the ") + what +
                     " neighbourhood meets itself: the mesh is too small for these rings");
  for (std::size_t a = skip_centre; a < v.size(); ++a)
    if (t.valence[std::size_t(v[a])] != 4)
      throw InputError(std::string("the ") + what + " neighbourhood is not regular (vertex " +
                       std::to_string(v[a]) + " has valence " +
                       std::to_string(t.valence[std::size_t(v[a])]) + ")");
}

// The cell halfedge b(i, j) of the quadrant at b(0, 0) = b: i steps straight along, j across.
Index cell(const PolyTopology& t, Index b, int i, int j) {
  for (int a = 0; a < i; ++a) b = t.next(t.twin[t.next(b)]);
  for (int a = 0; a < j; ++a) b = t.twin[t.next(t.next(b))];
  return b;
}

// Rows `fine` of the level's composite matrix, restricted by working backwards to the points
// each stage needs; returns them over the columns `cols` (the input points they read).
Eigen::SparseMatrix<double, Eigen::RowMajor> composite_rows(const QuadLevel& L,
                                                            const std::vector<Index>& fine,
                                                            std::vector<Index>& cols) {
  using SM = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  const std::size_t ns = L.stages.size();
  std::vector<std::vector<Index>> need(ns + 1);
  need[ns] = fine;
  for (std::size_t s = ns; s-- > 0;) {
    std::vector<Index> src;
    for (Index r : need[s + 1])
      for (Index q : L.stages[s].sources(r)) src.push_back(q);
    std::sort(src.begin(), src.end());
    src.erase(std::unique(src.begin(), src.end()), src.end());
    need[s] = std::move(src);
  }
  SM acc;
  for (std::size_t s = 0; s < ns; ++s) {
    std::unordered_map<Index, Index> local;
    for (std::size_t c = 0; c < need[s].size(); ++c) local[need[s][c]] = Index(c);
    std::vector<Eigen::Triplet<double>> trip;
    for (std::size_t r = 0; r < need[s + 1].size(); ++r) {
      const Index row = need[s + 1][r];
      auto src = L.stages[s].sources(row);
      auto w = L.stages[s].weights(row);
      for (std::size_t k = 0; k < src.size(); ++k) trip.emplace_back(Index(r), local.at(src[k]), w[k]);
    }
    SM sm(Index(need[s + 1].size()), Index(need[s].size()));
    sm.setFromTriplets(trip.begin(), trip.end());
    acc = s == 0 ? sm : SM(sm * acc);
  }
  cols = need[0];
  return acc;
}

void fill(SubdivisionMatrix& out, const QuadLevel& L, const std::vector<Index>& coarse,
          const std::vector<Index>& fine) {
  std::vector<Index> cols;
  const auto M = composite_rows(L, fine, cols);
  std::unordered_map<Index, Index> pos;
  for (std::size_t a = 0; a < coarse.size(); ++a) pos[coarse[a]] = Index(a);
  out.S = Eigen::MatrixXd::Zero(Index(fine.size()), Index(coarse.size()));
  out.outside_weight = 0;
  out.row_sum_error = 0;
  for (Index a = 0; a < Index(fine.size()); ++a) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(M, a); it; ++it) {
      const auto at = pos.find(cols[std::size_t(it.col())]);
      if (at == pos.end())
        out.outside_weight = std::max(out.outside_weight, std::abs(it.value()));
      else
        out.S(a, at->second) += it.value();
    }
    out.row_sum_error = std::max(out.row_sum_error, std::abs(out.S.row(a).sum() - 1));
  }
}

}  // namespace

SectorMesh sector_mesh(int n, int spread_levels) {
  if (n < 3) throw InputError("valence " + std::to_string(n) + ": an EV needs valence 3 or more");
  if (spread_levels < 0 || spread_levels > 8)
    throw InputError("spread levels must be in 0 .. 8");
  // Spinning top, two rings of 2n vertices: vertex r * 2n + i, then the poles.
  const int k = 2 * n, rings = 2;
  std::vector<std::array<double, 3>> pts;
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < k; ++i) {
      const double a = 2 * kPi * i / k;
      pts.push_back({std::cos(a), std::sin(a), double(r) - 0.5});
    }
  auto id = [&](int r, int i) { return r * k + (i % k + k) % k; };
  std::vector<std::vector<int>> faces;
  for (int i = 0; i < k; ++i) faces.push_back({id(0, i), id(0, i + 1), id(1, i + 1), id(1, i)});
  const int bottom = int(pts.size());
  pts.push_back({0, 0, -1.3});
  const int top = int(pts.size());
  pts.push_back({0, 0, 1.3});
  for (int i = 0; i < n; ++i) {
    faces.push_back({bottom, id(0, 2 * i + 2), id(0, 2 * i + 1), id(0, 2 * i)});
    faces.push_back({top, id(1, 2 * i), id(1, 2 * i + 1), id(1, 2 * i + 2)});
  }
  SectorMesh m;
  m.topology = topology_from_mesh(mesh_from_polygons(pts, faces));
  m.points = pts;
  m.ev = bottom;
  m.valence = n;
  for (int l = 0; l < spread_levels; ++l) {
    const QuadLevel L = plan_quad_level(m.topology, uniform_knots(m.topology.edge_count, 1.0), 1,
                                        *unmodified_rule());
    m.points = apply_stages<std::array<double, 3>>(L.stages, m.points);
    m.topology = L.output;
  }
  m.knots = uniform_knots(m.topology.edge_count, 1.0);
  return m;
}

std::vector<Index> ev_neighbourhood(const PolyTopology& t, Index first, int R) {
  const Index x = t.from[first];
  std::vector<Index> out{x};
  Index xk = first;
  do {
    for (int i = 1; i <= R; ++i)
      for (int j = 0; j <= R; ++j) out.push_back(t.from[cell(t, xk, i, j)]);
    xk = t.rotate(xk);
  } while (xk != first && Index(out.size()) <= t.vertex_count);
  check_regular(t, out, 1, "extraordinary vertex's");
  return out;
}

std::vector<Index> face_neighbourhood(const PolyTopology& t, Index first, int r) {
  std::vector<Index> out;
  Index h = first;
  do {
    const Index o1 = t.rotate(t.rotate(h));
    for (int i = 0; i <= r; ++i)
      for (int j = 0; j <= r; ++j) out.push_back(t.from[cell(t, o1, i, j)]);
    h = t.next(h);
  } while (h != first);
  check_regular(t, out, 0, "extraordinary face's");
  return out;
}

SectorMesh boundary_sector_mesh(int k, int M) {
  if (k < 1 || k > 64) throw InputError("faces " + std::to_string(k) + " at a boundary vertex: 1 .. 64");
  if (M < 1 || M > 64) throw InputError("rings must be in 1 .. 64");
  // Vertex 0 is the boundary vertex; edge e (0 .. k) holds vertices at distance 1 .. M; sector s
  // holds its inner grid vertices (i, j), i, j = 1 .. M.
  auto on_edge = [&](int e, int r) { return 1 + e * M + (r - 1); };
  const int inner0 = 1 + (k + 1) * M;
  auto vid = [&](int s, int i, int j) {
    if (i == 0 && j == 0) return 0;
    if (j == 0) return on_edge(s, i);
    if (i == 0) return on_edge(s + 1, j);
    return inner0 + s * M * M + (i - 1) * M + (j - 1);
  };
  const double span = k == 1 ? kPi / 2 : kPi / k;
  std::vector<std::array<double, 3>> pts(std::size_t(inner0 + k * M * M));
  std::vector<std::vector<int>> faces;
  for (int s = 0; s < k; ++s) {
    const double a0 = s * span, a1 = (s + 1) * span;
    for (int i = 0; i <= M; ++i)
      for (int j = 0; j <= M; ++j)
        pts[std::size_t(vid(s, i, j))] = {i * std::cos(a0) + j * std::cos(a1), i * std::sin(a0) + j * std::sin(a1), 0};
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < M; ++j)
        faces.push_back({vid(s, i, j), vid(s, i + 1, j), vid(s, i + 1, j + 1), vid(s, i, j + 1)});
  }
  SectorMesh m;
  m.topology = topology_from_mesh(mesh_from_polygons(pts, faces));
  m.points = std::move(pts);
  m.ev = 0;
  m.valence = k;
  m.boundary = true;
  m.knots = uniform_knots(m.topology.edge_count, 1.0);
  return m;
}

namespace {

// cell() on a mesh with boundary: -1 when a step would leave the mesh.
Index cell_or_none(const PolyTopology& t, Index b, int i, int j) {
  for (int a = 0; a < i && b >= 0; ++a) {
    const Index w = t.twin[std::size_t(t.next(b))];
    b = w < 0 ? -1 : t.next(w);
  }
  for (int a = 0; a < j && b >= 0; ++a) b = t.twin[std::size_t(t.next(t.next(b)))];
  return b;
}

}  // namespace

std::vector<Index> boundary_neighbourhood(const PolyTopology& t, Index first, int R) {
  if (first < 0 || t.twin[std::size_t(first)] != -1)
    throw InputError("boundary_neighbourhood: the first halfedge must be a boundary halfedge");
  const Index x = t.from[first];
  std::vector<Index> out{x};
  Index xk = first, last = first;
  auto at = [&](Index b, int i, int j) {
    const Index c = cell_or_none(t, b, i, j);
    if (c < 0)
      throw InputError("the boundary vertex's " + std::to_string(R) +
                       "-ring neighbourhood reaches the mesh's boundary elsewhere: the mesh is too small for these rings");
    return t.from[c];
  };
  for (;;) {
    for (int i = 1; i <= R; ++i)
      for (int j = 0; j <= R; ++j) out.push_back(at(xk, i, j));
    last = xk;
    xk = t.rotate(xk);
    if (xk < 0) break;
    if (Index(out.size()) > t.vertex_count)
      throw InputError("the boundary vertex's neighbourhood meets itself: the mesh is too small for these rings");
  }
  for (int j = 1; j <= R; ++j) out.push_back(at(last, 0, j));
  std::vector<Index> sorted(out);
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw InputError("the boundary vertex's neighbourhood meets itself: the mesh is too small for these rings");
  // Regular: interior vertices of valence 4, those on the two boundary edges of valence 3.
  const std::size_t per = std::size_t(R) * std::size_t(R + 1), sectors = (out.size() - 1 - std::size_t(R)) / per;
  for (std::size_t a = 1; a < out.size(); ++a) {
    const std::size_t q = a - 1;
    const bool on_boundary = q >= sectors * per || (q < per && q % std::size_t(R + 1) == 0);
    const int want = on_boundary ? 3 : 4;
    if (t.valence[std::size_t(out[a])] != want)
      throw InputError("the boundary vertex's neighbourhood is not regular (vertex " + std::to_string(out[a]) +
                       " has valence " + std::to_string(t.valence[std::size_t(out[a])]) + ", not " +
                       std::to_string(want) + ")");
  }
  return out;
}

namespace {

// The outgoing boundary halfedge of v (the one with no twin).
Index boundary_halfedge(const PolyTopology& t, Index v) {
  for (Index h = 0; h < t.halfedge_count(); ++h)
    if (t.from[h] == v && t.twin[h] == -1) return h;
  throw InputError("vertex " + std::to_string(v) + " is not on the boundary");
}

// The boundary vertex's matrix: the quad path's level with the boundary rule (subdivide_quad_mesh,
// whose walls give the boundary its curve rule) applied to unit vectors, three columns at a time
// (the level is linear in the points), so that every fine row is read over every coarse vertex.
SubdivisionMatrix boundary_matrix(const SectorMesh& sm, const SchemeOptions& opt,
                                  const std::shared_ptr<const EvRule>& rule) {
  const int d = opt.degree, k = sm.valence;
  const BoundaryRule br = opt.boundary.value_or(BoundaryRule::edge_only);
  if (d % 2 == 0)
    throw InputError("a boundary vertex at even degree " + std::to_string(d) +
                     ": the rules for boundaries are those of odd degrees (docs/quad-meshes.md)");
  if (br == BoundaryRule::clamped)
    throw InputError("the clamped boundary rule has no subdivision matrix at a boundary vertex (its end "
                     "knots are multiple, not a stationary rule): use edge-only or edge-and-corner");
  SubdivisionMatrix out;
  out.degree = d;
  out.valence = k;
  out.rule = rule->name();
  out.boundary = br;
  out.rings = opt.rings > 0 ? opt.rings : (d - 1) / 2;
  const int R = out.rings;
  out.centre = 1;
  out.per_sector = R * (R + 1);
  for (int i = 1; i <= R; ++i)
    for (int j = 0; j <= R; ++j) out.positions.push_back({i, j});
  const PolyTopology& t = sm.topology;
  const Index h0 = boundary_halfedge(t, sm.ev);
  const std::vector<Index> coarse = boundary_neighbourhood(t, h0, R);
  // refine_topology: refined halfedge 4 h runs from from[h] along h (and has no twin when h has
  // none), and the output of the level is refine_topology's, vertex for vertex.
  const std::vector<Index> fine = boundary_neighbourhood(refine_topology(t), 4 * h0, R);
  const Index V = t.vertex_count;
  const std::vector<std::array<double, 3>> zero(std::size_t(V), {0, 0, 0});
  Mesh mesh = mesh_from_topology(t, zero);
  const QuadOptions q{.levels = 1, .degree = d, .ev_rule = rule, .ratio = 0.5, .threads = 1, .boundary = br};
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(Index(fine.size()), V);
  for (Index c0 = 0; c0 < V; c0 += 3) {
    for (Index v = 0; v < V; ++v) {
      Mesh::Point p(0, 0, 0);
      if (v >= c0 && v < c0 + 3) p[int(v - c0)] = 1;
      mesh.set_point(Mesh::VertexHandle(int(v)), p);
    }
    const Mesh res = subdivide_quad_mesh(mesh, q);
    for (std::size_t a = 0; a < fine.size(); ++a) {
      const auto& p = res.point(Mesh::VertexHandle(int(fine[a])));
      for (Index c = c0; c < std::min(V, c0 + 3); ++c) W(Index(a), c) = p[int(c - c0)];
    }
  }
  std::vector<char> inside(std::size_t(V), 0);
  for (Index v : coarse) inside[std::size_t(v)] = 1;
  out.S.resize(Index(fine.size()), Index(coarse.size()));
  for (std::size_t b = 0; b < coarse.size(); ++b) out.S.col(Index(b)) = W.col(coarse[b]);
  for (Index a = 0; a < W.rows(); ++a) {
    for (Index v = 0; v < V; ++v)
      if (!inside[std::size_t(v)]) out.outside_weight = std::max(out.outside_weight, std::abs(W(a, v)));
    out.row_sum_error = std::max(out.row_sum_error, std::abs(out.S.row(a).sum() - 1));
  }
  return out;
}

void refuse_boundary(const SubdivisionMatrix& m, const char* what) {
  if (m.boundary)
    throw InputError(std::string(what) + ": the matrix of a boundary vertex has no rotation symmetry "
                     "(use boundary_spectrum)");
}

}  // namespace

SubdivisionMatrix subdivision_matrix(const SectorMesh& sm, const SchemeOptions& opt, bool sector_rows_only) {
  const int d = opt.degree, n = sm.valence;
  if (d < 1 || d > kMaxDegree)
    throw InputError("degree " + std::to_string(d) + " is out of range (1 .. " +
                     std::to_string(kMaxDegree) + ")");
  if (d < 2) throw InputError("degree 1 has no subdivision matrix worth analysing (use 2 or more)");
  const auto rule = opt.rule ? opt.rule : default_ev_rule(d);
  if (sm.boundary) return boundary_matrix(sm, opt, rule);
  if (opt.boundary) throw InputError("a boundary rule needs a boundary sector mesh (boundary_sector_mesh)");
  SubdivisionMatrix out;
  out.degree = d;
  out.valence = n;
  out.rule = rule->name();
  out.rings = opt.rings > 0 ? opt.rings : default_rings(d, n, *rule);
  const int R = out.rings;
  // The matrix and its blocks are dense: refuse sizes whose storage would be out of proportion.
  const double rows = d % 2 ? 1.0 + double(n) * R * (R + 1) : double(n) * (R + 1) * (R + 1);
  const double read = sector_rows_only && d % 2 ? 1.0 + double(R) * (R + 1) : rows;
  if (read * rows > double(kMaxMatrixRows) * kMaxMatrixRows)
    throw ResourceError("the subdivision matrix of degree " + std::to_string(d) + " at valence " +
                        std::to_string(n) + " with " + std::to_string(R) + " rings would have " +
                        std::to_string(std::llround(rows)) + " rows; the dense analysis takes at most " +
                        std::to_string(kMaxMatrixRows) + " (or as many entries)");
  out.sector_rows_only = sector_rows_only && d % 2 == 1;
  const PolyTopology& t = sm.topology;
  if (d % 2 == 1) {
    out.centre = 1;
    out.per_sector = R * (R + 1);
    for (int i = 1; i <= R; ++i)
      for (int j = 0; j <= R; ++j) out.positions.push_back({i, j});
    const QuadLevel L = plan_quad_level(t, sm.knots, d, *rule);
    const Index h0 = t.vertex_halfedge[std::size_t(sm.ev)];
    // refine_topology: refined halfedge 4 h runs from from[h] along h, and turning around the
    // vertex commutes with it, so sector k of both levels is the same ray.
    const std::vector<Index> coarse = ev_neighbourhood(t, h0, R);
    std::vector<Index> fine = ev_neighbourhood(L.output, 4 * h0, R);
    if (out.sector_rows_only) fine.resize(std::size_t(1 + out.per_sector));
    fill(out, L, coarse, fine);
  } else {
    out.face_centred = true;
    out.centre = 0;
    out.per_sector = (R + 1) * (R + 1);
    for (int i = 0; i <= R; ++i)
      for (int j = 0; j <= R; ++j) out.positions.push_back({i, j});
    // Level 1 puts an n-gon face (face ev of its output) around the EV; the matrix is the
    // next level, from that face's neighbourhood to the neighbourhood of the face around the
    // refined face point.
    const QuadLevel L1 = plan_quad_level(t, sm.knots, d, *rule);
    const PolyTopology& m1 = L1.output;
    const double h1 = L1.output_intervals.empty() ? 1.0 : L1.output_intervals[0];
    const QuadLevel L2 = plan_quad_level(m1, uniform_knots(m1.edge_count, h1), d, *rule);
    const PolyTopology& m2 = L2.output;
    const Index f1 = sm.ev, first1 = m1.first_halfedge(f1);
    if (m1.face_size(f1) != n) throw std::logic_error("subdivision_matrix: no n-gon at the EV");
    // The corners of the new face are the refined quads at the old face's corners, numbered
    // by the old halfedges: start at the one of corner 0 and check the order.
    const Index f2 = m1.vertex_count + m1.edge_count + f1;
    Index first2 = -1;
    for (Index k = 0; k < m2.face_size(f2); ++k)
      if (m2.from[m2.first_halfedge(f2) + k] == first1) first2 = m2.first_halfedge(f2) + k;
    if (first2 < 0) throw std::logic_error("subdivision_matrix: dual face corners not found");
    Index h = first2;
    for (Index k = 0; k < n; ++k, h = m2.next(h))
      if (m2.from[h] != first1 + k)
        throw std::logic_error("subdivision_matrix: dual face turns the other way");
    fill(out, L2, face_neighbourhood(m1, first1, R), face_neighbourhood(m2, first2, R));
  }
  return out;
}

SubdivisionMatrix subdivision_matrix(const SchemeOptions& opt, bool sector_rows_only) {
  if (opt.boundary) {
    if (opt.valence < 1 || opt.valence > 64)
      throw InputError("faces " + std::to_string(opt.valence) + " at a boundary vertex are out of range (1 .. 64)");
    if (opt.rings < 0) throw InputError("rings must be positive");
    if (opt.degree < 1 || opt.degree > kMaxDegree || opt.degree % 2 == 0)
      throw InputError("a boundary vertex at degree " + std::to_string(opt.degree) +
                       ": odd degrees 3 .. " + std::to_string(kMaxDegree) + " only (the rules for boundaries "
                       "are those of odd degrees)");
    const int R = opt.rings > 0 ? opt.rings : (opt.degree - 1) / 2;
    const double rows = 1.0 + double(opt.valence) * R * (R + 1) + R;
    if (rows > kMaxMatrixRows)
      throw ResourceError("the subdivision matrix of degree " + std::to_string(opt.degree) + " at a boundary vertex of " +
                          std::to_string(opt.valence) + " faces with " + std::to_string(R) + " rings would have " +
                          std::to_string(std::llround(rows)) + " rows; the dense analysis takes at most " +
                          std::to_string(kMaxMatrixRows));
    // The grid must reach past the support of the neighbourhood's rows (about R + d/2 + 1
    // quads); the invariance check decides, as for an interior EV.
    std::string why;
    const int M0 = R + opt.degree / 2 + 2;
    for (int M = M0; M <= M0 + 2; ++M) {
      SubdivisionMatrix m = subdivision_matrix(boundary_sector_mesh(opt.valence, M), opt, sector_rows_only);
      m.spread_levels = M;
      if (m.outside_weight <= 1e-14) return m;
      why = "its rows put weight " + std::to_string(m.outside_weight) + " on points outside it (more rings are needed)";
    }
    throw InputError("the " + std::to_string(R) + "-ring neighbourhood of degree " + std::to_string(opt.degree) +
                     " at a boundary vertex of " + std::to_string(opt.valence) + " faces is not invariant: " + why);
  }
  if (opt.valence < 3 || opt.valence > 64)
    throw InputError("valence " + std::to_string(opt.valence) + " is out of range (3 .. 64)");
  if (opt.rings < 0) throw InputError("rings must be positive");
  const auto rule = opt.rule ? opt.rule : default_ev_rule(opt.degree);
  // The asked degree and valence first: the sector mesh has EVs of other valences, whose
  // refusal would name a valence the caller never gave. (Valence 4 is regular: no rule applies,
  // as in the planners.)
  if (opt.valence != 4) rule->check(opt.degree, opt.valence);
  const int R = opt.rings > 0 ? opt.rings : default_rings(opt.degree, opt.valence, *rule);
  // The other EVs of the sector mesh must stay out of the support of the neighbourhood's rows:
  // about R + d edges; the invariance check decides.
  int L = 1;
  while ((1 << L) < R + opt.degree / 2 + 2) ++L;
  std::string why;
  for (int l = L; l <= L + 2; ++l) {
    try {
      SubdivisionMatrix m = subdivision_matrix(sector_mesh(opt.valence, l), opt, sector_rows_only);
      m.spread_levels = l;
      if (m.outside_weight <= 1e-14) return m;
      why = "its rows put weight " + std::to_string(m.outside_weight) +
            " on points outside it (more rings are needed)";
    } catch (const InputError& e) {
      why = e.what();
      if (why.find("neighbourhood") == std::string::npos) throw;
    }
  }
  throw InputError("the " + std::to_string(R) + "-ring neighbourhood of degree " +
                   std::to_string(opt.degree) + " at valence " + std::to_string(opt.valence) +
                   " is not invariant: " + why);
}

Eigen::MatrixXd rotation_matrix(const SubdivisionMatrix& m) {
  refuse_boundary(m, "rotation_matrix");
  const Index s = m.size(), P = m.per_sector, c = m.centre, n = m.valence;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(s, s);
  if (c) Q(0, 0) = 1;
  for (Index k = 0; k < n; ++k)
    for (Index p = 0; p < P; ++p) Q(c + ((k + 1) % n) * P + p, c + k * P + p) = 1;
  return Q;
}

Eigen::MatrixXcd fourier_block(const SubdivisionMatrix& m, int k) {
  refuse_boundary(m, "fourier_block");
  const Index P = m.per_sector, c = m.centre, n = m.valence;
  const Index off = k == 0 ? c : 0;
  Eigen::MatrixXcd B = Eigen::MatrixXcd::Zero(off + P, off + P);
  for (Index s = 0; s < n; ++s) {
    const std::complex<double> w = std::polar(1.0, 2 * kPi * double(k) * double(s) / double(n));
    for (Index p = 0; p < P; ++p)
      for (Index q = 0; q < P; ++q) B(off + p, off + q) += m.S(c + p, c + s * P + q) * w;
  }
  if (off) {
    B(0, 0) = m.S(0, 0);
    for (Index p = 0; p < P; ++p) {
      B(1 + p, 0) = m.S(c + p, 0);
      double sum = 0;
      for (Index s = 0; s < n; ++s) sum += m.S(0, c + s * P + p);
      B(0, 1 + p) = sum;
    }
  }
  return B;
}

namespace {

bool by_modulus(std::complex<double> a, std::complex<double> b) {
  const double ma = std::abs(a), mb = std::abs(b);
  if (std::abs(ma - mb) > 1e-13 * std::max(1.0, ma)) return ma > mb;
  if (a.real() != b.real()) return a.real() > b.real();
  return a.imag() > b.imag();
}

BlockSpectrum block_spectrum(const Eigen::MatrixXcd& B, int k) {
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(B);
  if (es.info() != Eigen::Success) throw std::runtime_error("eigen-solver did not converge");
  std::vector<Index> order(std::size_t(B.rows()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = Index(i);
  const auto& v = es.eigenvalues();
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return by_modulus(v[a], v[b]); });
  BlockSpectrum bs;
  bs.frequency = k;
  bs.values.resize(B.rows());
  bs.vectors.resize(B.rows(), B.cols());
  for (std::size_t i = 0; i < order.size(); ++i) {
    bs.values[Index(i)] = v[order[i]];
    bs.vectors.col(Index(i)) = es.eigenvectors().col(order[i]);
  }
  return bs;
}

}  // namespace

EvSpectrum ev_spectrum(const SubdivisionMatrix& m) {
  refuse_boundary(m, "ev_spectrum");
  const int n = m.valence;
  EvSpectrum sp;
  for (int k = 0; 2 * k <= n; ++k) {
    sp.blocks.push_back(block_spectrum(fourier_block(m, k), k));
    const auto& v = sp.blocks.back().values;
    const bool twice = k != 0 && 2 * k != n;
    for (Index i = 0; i < v.size(); ++i) {
      sp.values.push_back(v[i]);
      if (twice) sp.values.push_back(std::conj(v[i]));
    }
  }
  std::stable_sort(sp.values.begin(), sp.values.end(), by_modulus);
  sp.lambda = sp.blocks[1].values[0].real();
  const auto& b0 = sp.blocks[0].values;
  Index one = 0;
  for (Index i = 1; i < b0.size(); ++i)
    if (std::abs(b0[i] - 1.0) < std::abs(b0[one] - 1.0)) one = i;
  sp.mu0 = std::numeric_limits<double>::quiet_NaN();
  for (Index i = 0; i < b0.size(); ++i)
    if (i != one) {
      sp.mu0 = b0[i].real();
      break;
    }
  sp.mu2 = std::numeric_limits<double>::quiet_NaN();
  if (n >= 4)
    sp.mu2 = sp.blocks[2].values[0].real();
  else if (sp.blocks[1].values.size() > 1)
    sp.mu2 = sp.blocks[1].values[1].real();
  return sp;
}

namespace {

std::vector<std::complex<double>> eigenvalues_by_modulus(const Eigen::MatrixXd& A) {
  std::vector<std::complex<double>> v;
  if (A.rows() == 0) return v;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("eigen-solver did not converge");
  for (Index i = 0; i < A.rows(); ++i) v.push_back(es.eigenvalues()[i]);
  std::stable_sort(v.begin(), v.end(), by_modulus);
  return v;
}

}  // namespace

BoundarySpectrum boundary_spectrum(const SubdivisionMatrix& m) {
  if (!m.boundary) throw InputError("boundary_spectrum: the matrix is not a boundary vertex's");
  const Index R = m.rings, n = m.size();
  BoundarySpectrum bs;
  // x, the points (i, 0) of sector 0 (edge 0), the trailing points (edge k).
  std::vector<char> curve(std::size_t(n), 0);
  curve[0] = 1;
  for (Index i = 0; i < R; ++i) curve[std::size_t(1 + i * (R + 1))] = 1;
  for (Index j = 0; j < R; ++j) curve[std::size_t(n - R + j)] = 1;
  std::vector<Index> inner;
  for (Index a = 0; a < n; ++a) (curve[std::size_t(a)] ? bs.curve_rows : inner).push_back(a);
  for (Index a : bs.curve_rows)
    for (Index b : inner) bs.curve_coupling = std::max(bs.curve_coupling, std::abs(m.S(a, b)));
  auto block = [&](const std::vector<Index>& rows) {
    Eigen::MatrixXd B(Index(rows.size()), Index(rows.size()));
    for (std::size_t a = 0; a < rows.size(); ++a)
      for (std::size_t b = 0; b < rows.size(); ++b) B(Index(a), Index(b)) = m.S(rows[a], rows[b]);
    return B;
  };
  bs.curve = eigenvalues_by_modulus(block(bs.curve_rows));
  bs.interior = eigenvalues_by_modulus(block(inner));
  // S is block lower triangular: its spectrum is the blocks'. Solved block by block, because
  // the blocks share eigenvalues (1/2 at k = 4, 1/4, ...) where S has Jordan blocks, which a
  // solve of S would split by about the square root of the rounding.
  bs.values = bs.curve;
  bs.values.insert(bs.values.end(), bs.interior.begin(), bs.interior.end());
  std::stable_sort(bs.values.begin(), bs.values.end(), by_modulus);
  bs.lambda_interior = bs.interior.empty() ? std::numeric_limits<double>::quiet_NaN() : bs.interior[0].real();
  for (const auto& z : bs.values) bs.max_imag = std::max(bs.max_imag, std::abs(z.imag()));
  return bs;
}

LimitStencil limit_stencil(const SubdivisionMatrix& m) {
  refuse_boundary(m, "limit_stencil");
  const Index P = m.per_sector, c = m.centre, n = m.valence;
  LimitStencil ls;
  {
    const Eigen::MatrixXd B0 = fourier_block(m, 0).real();
    Eigen::EigenSolver<Eigen::MatrixXd> es(B0.transpose());
    Index one = 0;
    for (Index i = 1; i < B0.rows(); ++i)
      if (std::abs(es.eigenvalues()[i] - 1.0) < std::abs(es.eigenvalues()[one] - 1.0)) one = i;
    const Eigen::VectorXd w = es.eigenvectors().col(one).real();
    // A left eigenvector of S that is the same in every sector has sector weights w_p / n.
    ls.full.resize(m.size());
    if (c) ls.full[0] = w[0];
    for (Index k = 0; k < n; ++k)
      for (Index p = 0; p < P; ++p) ls.full[c + k * P + p] = w[c + p] / double(n);
    ls.full /= ls.full.sum();
    ls.centre = c ? ls.full[0] : 0.0;
    ls.sector.assign(ls.full.data() + c, ls.full.data() + c + P);
  }
  {
    const Eigen::MatrixXcd B1 = fourier_block(m, 1);
    const BlockSpectrum bs = block_spectrum(B1.transpose(), 1);
    const Eigen::VectorXcd y = bs.vectors.col(0);
    // l (sector a, position q) = omega^(-a) y_q is a left eigenvector of S.
    ls.tangent1 = Eigen::VectorXd::Zero(m.size());
    ls.tangent2 = Eigen::VectorXd::Zero(m.size());
    for (Index a = 0; a < n; ++a) {
      const std::complex<double> w = std::polar(1.0, -2 * kPi * double(a) / double(n));
      for (Index q = 0; q < P; ++q) {
        const std::complex<double> z = w * y[q];
        ls.tangent1[c + a * P + q] = z.real();
        ls.tangent2[c + a * P + q] = z.imag();
      }
    }
  }
  return ls;
}

}  // namespace nurbsub

namespace nurbsub {

std::vector<std::array<double, 3>> limit_positions(const Mesh& input, const LimitPositionsOptions& opt) {
  const int d = opt.degree;
  if (d < 1 || d > kMaxDegree || d % 2 == 0)
    throw InputError("limit positions: odd degrees only (got " + std::to_string(d) +
                     "): even degrees put the EV at a face of the dual mesh");
  const auto rule = opt.rule ? opt.rule : default_ev_rule(d);
  PolyTopology t = topology_from_mesh(input);
  {
    const EdgeKnots k = read_edge_knots(input, t);
    for (Index e = 0; e < t.edge_count; ++e)
      if (k.interval[e] != k.interval[0] || k.left[e] != k.right[e])
        throw InputError("limit positions: uniform knots only (edge " + std::to_string(e) +
                         " differs from edge 0 or is not split at its midpoint); with non-uniform knots "
                         "the rules at an EV are not stationary (docs/quad-meshes.md)");
  }
  const Index nv = t.vertex_count;
  std::vector<int> valence(t.valence.begin(), t.valence.end());
  // One matrix (and stencil) per valence.
  std::vector<LimitStencil> stencil(std::size_t(*std::max_element(valence.begin(), valence.end()) + 1));
  std::vector<int> rings(stencil.size(), 0), have(stencil.size(), 0);
  for (int n : valence)
    if (!have[std::size_t(n)]) {
      const SubdivisionMatrix m = subdivision_matrix({.degree = d, .valence = n, .rule = rule, .rings = 0});
      stencil[std::size_t(n)] = limit_stencil(m);
      rings[std::size_t(n)] = m.rings;
      have[std::size_t(n)] = 1;
    }
  Mesh mesh = input;
  for (int level = 0; level <= 8; ++level) {
    if (level > 0) {
      mesh = subdivide_quad_mesh(mesh, {.levels = 1, .degree = d, .ev_rule = rule, .boundary = std::nullopt});
      t = topology_from_mesh(mesh);
    }
    // Every input vertex keeps its index; its neighbourhood must be regular out to the support
    // of the neighbourhood's rows (as on the sector mesh).
    bool ok = true;
    for (Index f = 0; f < t.face_count() && ok; ++f) ok = t.face_size(f) == 4;
    std::vector<std::vector<Index>> nb(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv && ok; ++v) {
      const int n = valence[std::size_t(v)], R = rings[std::size_t(n)];
      try {
        ev_neighbourhood(t, t.vertex_halfedge[std::size_t(v)], R + d / 2 + 2);
        nb[std::size_t(v)] = ev_neighbourhood(t, t.vertex_halfedge[std::size_t(v)], R);
      } catch (const InputError&) {
        ok = false;
      }
    }
    if (!ok) continue;
    std::vector<std::array<double, 3>> out(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv; ++v) {
      const LimitStencil& ls = stencil[std::size_t(valence[std::size_t(v)])];
      std::array<double, 3> p{0, 0, 0};
      const auto& idx = nb[std::size_t(v)];
      for (std::size_t a = 0; a < idx.size(); ++a) {
        const auto& q = mesh.point(Mesh::VertexHandle(int(idx[a])));
        for (int c = 0; c < 3; ++c) p[std::size_t(c)] += ls.full[Index(a)] * q[c];
      }
      out[std::size_t(v)] = p;
    }
    return out;
  }
  throw InputError("limit positions: the extraordinary points are too close to separate in 8 levels");
}

}  // namespace nurbsub
