// validate_mesh(): the one translation unit that includes CGAL. Valid meshes are decided and
// measured by the plain scan (plain_checks.cpp); the others go through the element-by-element
// path, where the BGL adaptors for OpenMesh let CGAL's helpers (is_valid_polygon_mesh,
// is_quad_mesh, is_closed) and PMP run on nurbsub::Mesh directly. The self-intersection test runs
// on a triangulated Surface_mesh copy.
//
// Licences (CGAL 5.5 SPDX headers): the BGL adaptors and helpers, Euler operations and the kernel
// are LGPL-3.0-or-later; Polygon_mesh_processing, Surface_mesh and Box_intersection_d are
// GPL-3.0-or-later (or commercial). The GPL ones are included only when NURBSUB_WITH_PMP is 1.
//
// Not thread-safe on one mesh: PMP's dynamic property maps attach (and remove) a temporary
// OpenMesh property through a const_cast, and a failed validity check briefly redirects
// std::cerr to capture CGAL's verbose reason.
#include "nurbsub/validate/validate_mesh.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "plain_checks.hpp"

#ifndef NURBSUB_WITH_PMP
#define NURBSUB_WITH_PMP 0
#endif

// CGAL comes from a system include directory, so GCC already silences its warnings; the pragmas
// keep it that way if CGAL is ever found somewhere else.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <CGAL/boost/graph/graph_traits_PolyMesh_ArrayKernelT.h>
#include <CGAL/boost/graph/properties_PolyMesh_ArrayKernelT.h>
#include <CGAL/boost/graph/helpers.h>
#if NURBSUB_WITH_PMP  // GPL from here
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#endif
#pragma GCC diagnostic pop

namespace nurbsub {
namespace {

namespace vd = validate_detail;
using FH = Mesh::FaceHandle;
using VH = Mesh::VertexHandle;

std::string count_of(std::size_t n, const char* singular, const char* plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

class ReportBuilder {
 public:
  void pass(const char* check) { r_.passed.emplace_back(check); }
  void pass(const char* check, std::string detail) {
    r_.passed.emplace_back(check);
    r_.details[check] = std::move(detail);
  }
  void fail(const char* check, std::string msg, std::vector<int> ids = {}, std::string kind = {}) {
    r_.failures.push_back({check, std::move(msg), std::move(ids), std::move(kind)});
  }
  void note(const char* check, std::string msg, std::vector<int> ids = {}, std::string kind = {}) {
    r_.notes.push_back({check, std::move(msg), std::move(ids), std::move(kind)});
  }
  ValidationReport take() { return std::move(r_); }

 private:
  ValidationReport r_;
};

// Restores std::cerr's buffer on scope exit (CGAL's verbose validity output goes to std::cerr).
class CerrCapture {
 public:
  CerrCapture() : old_(std::cerr.rdbuf(buf_.rdbuf())) {}
  ~CerrCapture() { std::cerr.rdbuf(old_); }
  CerrCapture(const CerrCapture&) = delete;
  CerrCapture& operator=(const CerrCapture&) = delete;
  std::string text() const { return buf_.str(); }

 private:
  std::ostringstream buf_;
  std::streambuf* old_;
};

std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last, reason;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    // CGAL ends with a "... is NOT VALID." line; the line before it names the defect.
    if (line.find("NOT VALID") == std::string::npos) reason = line;
    last = line;
  }
  return reason.empty() ? last : reason;
}

// ---- valid polygon mesh -------------------------------------------------------------------
// CGAL::is_valid_polygon_mesh; on failure it is rerun verbosely to capture CGAL's reason.
bool cgal_valid(const Mesh& mesh, std::string& why) {
  if (CGAL::is_valid_polygon_mesh(mesh)) return true;
  CerrCapture capture;
  CGAL::is_valid_polygon_mesh(mesh, /*verb=*/true);
  why = "CGAL::is_valid_polygon_mesh: " + last_line(capture.text());
  return false;
}

// Returns whether the halfedge structure can be walked by the other checks. Isolated vertices
// fail this check (CGAL rejects them) but leave the structure usable.
bool check_valid_polygon_mesh(const Mesh& mesh, ReportBuilder& rb) {
  if (const int deleted = vd::count_deleted(mesh); deleted > 0) {
    rb.fail(kCheckValidPolygonMesh, count_of(static_cast<std::size_t>(deleted), "deleted element", "deleted elements") +
                                        " not garbage-collected (call Mesh::garbage_collection() first)");
    return false;
  }
  // The plain structural scan first: it is bounded and range-checked, so a corrupt structure is
  // named by edge id without handing CGAL handles that point outside the arrays.
  std::vector<int> bad = vd::structural_defect_edges(mesh);
  if (!bad.empty()) {
    std::string msg = count_of(bad.size(), "edge", "edges") +
                      " with a broken halfedge structure (next/prev/opposite, face cycle, or the same"
                      " face on both sides)";
    rb.fail(kCheckValidPolygonMesh, std::move(msg), std::move(bad), "edge");
    return false;
  }
  std::vector<int> isolated = vd::isolated_vertices(mesh);
  try {
    std::string why;
    bool valid = false;
    if (isolated.empty()) {
      valid = cgal_valid(mesh, why);
    } else {
      // CGAL stops at the first isolated vertex; validate the rest on a copy without them.
      Mesh copy = mesh;
      copy.request_vertex_status();
      copy.request_edge_status();
      copy.request_halfedge_status();
      copy.request_face_status();
      copy.delete_isolated_vertices();
      copy.garbage_collection();
      valid = cgal_valid(copy, why);
      std::string msg = count_of(isolated.size(), "isolated vertex", "isolated vertices") +
                        " (no incident edge; CGAL::is_valid_polygon_mesh rejects them)";
      rb.fail(kCheckValidPolygonMesh, std::move(msg), std::move(isolated), "vertex");
      if (valid) return true;
    }
    if (valid) {
      rb.pass(kCheckValidPolygonMesh);
      return true;
    }
    rb.fail(kCheckValidPolygonMesh, why);
  } catch (const std::exception& e) {
    rb.fail(kCheckValidPolygonMesh, std::string("CGAL raised: ") + e.what());
  }
  return false;
}

// ---- all quads ----------------------------------------------------------------------------
std::vector<int> cgal_non_quads(const Mesh& mesh) {
  std::vector<int> ids;
  if (CGAL::is_quad_mesh(mesh)) return ids;
  for (FH f : mesh.faces())
    if (!CGAL::is_quad(halfedge(f, mesh), mesh)) ids.push_back(f.idx());
  return ids;
}

void check_all_quads(std::vector<int> ids, ReportBuilder& rb) {
  if (ids.empty()) {
    rb.pass(kCheckAllQuads);
    return;
  }
  std::string msg = count_of(ids.size(), "face is", "faces are") + " not a quad";
  rb.fail(kCheckAllQuads, std::move(msg), std::move(ids), "face");
}

// ---- manifold -----------------------------------------------------------------------------
std::vector<int> cgal_non_manifold_vertices(const Mesh& mesh) {
  std::vector<int> ids;
#if NURBSUB_WITH_PMP
  using halfedge_descriptor = boost::graph_traits<Mesh>::halfedge_descriptor;
  std::vector<halfedge_descriptor> hs;
  CGAL::Polygon_mesh_processing::non_manifold_vertices(mesh, std::back_inserter(hs));
  for (halfedge_descriptor h : hs) ids.push_back(target(h, mesh).idx());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
#else
  ids = vd::non_manifold_vertices_plain(mesh);
#endif
  return ids;
}

void check_manifold(std::vector<int> ids, ReportBuilder& rb) {
  if (ids.empty()) {
    rb.pass(kCheckManifold);
    return;
  }
  std::string msg = count_of(ids.size(), "non-manifold vertex", "non-manifold vertices") +
                    " (pinched, or more than one fan of faces)";
  rb.fail(kCheckManifold, std::move(msg), std::move(ids), "vertex");
}

// ---- closed / euler / boundary loops ------------------------------------------------------
// border: the boundary edges, sorted (none: closed).
void check_closed(std::vector<int> border, const ValidationOptions& opt, ReportBuilder& rb) {
  const bool closed = border.empty();
  const std::string state =
      closed ? std::string("mesh is closed")
             : "mesh has a boundary (" + count_of(border.size(), "boundary edge", "boundary edges") + ")";
  if (!opt.expect_closed) {
    rb.note(kCheckClosed, "not compared (no expectation): " + state, std::move(border), "edge");
  } else if (*opt.expect_closed == closed) {
    rb.pass(kCheckClosed, closed ? "closed, as expected" : "open, as expected");
  } else if (*opt.expect_closed) {
    rb.fail(kCheckClosed, "expected a closed mesh, but " + state, std::move(border), "edge");
  } else {
    rb.fail(kCheckClosed, "expected a boundary, but the mesh is closed");
  }
}

// v, e, f: the counts of vertices, edges and faces (deleted ones left out).
void check_euler(int v, int e, int f, const ValidationOptions& opt, ReportBuilder& rb) {
  const int chi = v - e + f;
  const std::string state = "V - E + F = " + std::to_string(v) + " - " + std::to_string(e) + " + " +
                            std::to_string(f) + " = " + std::to_string(chi);
  if (!opt.expect_euler)
    rb.note(kCheckEuler, "not compared (no expectation): " + state);
  else if (*opt.expect_euler == chi)
    rb.pass(kCheckEuler, std::to_string(chi) + ", as expected");
  else
    rb.fail(kCheckEuler, "expected " + std::to_string(*opt.expect_euler) + ", got " + state);
}

void check_boundary_loops(std::vector<int> reps, const ValidationOptions& opt, ReportBuilder& rb) {
  const int n = static_cast<int>(reps.size());
  const std::string state = count_of(reps.size(), "boundary loop", "boundary loops") +
                            (reps.empty() ? "" : " (one edge per loop listed)");
  if (!opt.expect_boundary_loops)
    rb.note(kCheckBoundaryLoops, "not compared (no expectation): " + state, std::move(reps), "edge");
  else if (*opt.expect_boundary_loops == n)
    rb.pass(kCheckBoundaryLoops, std::to_string(n) + ", as expected");
  else
    rb.fail(kCheckBoundaryLoops, "expected " + std::to_string(*opt.expect_boundary_loops) + ", got " + state,
            std::move(reps), "edge");
}

// ---- zero-area faces / finite coordinates -------------------------------------------------
void check_zero_area(vd::ZeroAreaResult z, const ValidationOptions& opt, ReportBuilder& rb) {
  if (z.faces.empty()) {
    rb.pass(kCheckZeroArea);
    return;
  }
  std::ostringstream msg;
  msg << count_of(z.faces.size(), "face has", "faces have") << " zero area (|vector area| == 0 or < "
      << z.tolerance << " = " << kZeroAreaRelTol << " * bbox diagonal^2)";
  if (opt.allow_zero_area) {
    rb.pass(kCheckZeroArea);
    rb.note(kCheckZeroArea, msg.str() + ", allowed by the policy", std::move(z.faces), "face");
  } else {
    rb.fail(kCheckZeroArea, msg.str(), std::move(z.faces), "face");
  }
}

bool check_finite(std::vector<int> ids, ReportBuilder& rb) {
  if (ids.empty()) {
    rb.pass(kCheckFiniteCoordinates);
    return true;
  }
  std::string msg = count_of(ids.size(), "vertex has", "vertices have") + " a NaN or infinite coordinate";
  rb.fail(kCheckFiniteCoordinates, std::move(msg), std::move(ids), "vertex");
  return false;
}

// ---- self-intersections -------------------------------------------------------------------
#if NURBSUB_WITH_PMP
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
using SMF = SM::Face_index;
using SMV = SM::Vertex_index;

struct TriangulatedCopy {
  SM sm;
  SM::Property_map<SMF, int> origin;  // original face id of every triangle
  std::vector<int> untested;          // original faces left out (collapse to < 3 distinct points)
};

// Split a copied face into triangles. Quads: the diagonal PMP::triangulate_faces picks (maximise
// the dot product of the two triangle normals), but without its failure on a zero normal, so
// degenerate quads are split too (PMP then reports their degenerate triangles). Larger faces: fan.
void triangulate(SM& sm, SM::Property_map<SMF, int> origin) {
  std::vector<SMF> faces(sm.faces().begin(), sm.faces().end());
  std::vector<SMF> todo;
  for (SMF f0 : faces) {
    todo.assign(1, f0);
    while (!todo.empty()) {
      const SMF f = todo.back();
      todo.pop_back();
      const std::size_t n = sm.degree(f);
      if (n <= 3) continue;
      const int o = origin[f];
      auto h0 = sm.halfedge(f);
      auto h1 = sm.next(h0), h2 = sm.next(h1), h3 = sm.next(h2);
      auto res = h0;
      if (n == 4) {
        const K::Point_3& p0 = sm.point(sm.target(h0));
        const K::Point_3& p1 = sm.point(sm.target(h1));
        const K::Point_3& p2 = sm.point(sm.target(h2));
        const K::Point_3& p3 = sm.point(sm.target(h3));
        const double p1p3 = CGAL::cross_product(p2 - p1, p3 - p2) * CGAL::cross_product(p0 - p3, p1 - p0);
        const double p0p2 = CGAL::cross_product(p1 - p0, p1 - p2) * CGAL::cross_product(p3 - p2, p3 - p0);
        res = (p0p2 > p1p3) ? CGAL::Euler::split_face(h0, h2, sm) : CGAL::Euler::split_face(h1, h3, sm);
      } else {
        res = CGAL::Euler::split_face(h0, h2, sm);  // cut off the triangle at target(h1)
      }
      const SMF a = sm.face(res), b = sm.face(sm.opposite(res));
      origin[a] = o;
      origin[b] = o;
      todo.push_back(a);
      todo.push_back(b);
    }
  }
}

// weld: identify vertices with equal coordinates (compared with ==, so -0 and +0 are equal), and
// leave out faces that collapse to fewer than 3 distinct points. Used when zero-area faces are
// allowed on purpose, so that faces meeting through a collapsed face count as adjacent rather
// than as intersecting.
TriangulatedCopy make_triangulated_copy(const Mesh& mesh, bool weld) {
  TriangulatedCopy c;
  c.origin = c.sm.add_property_map<SMF, int>("f:nurbsub_origin", -1).first;
  std::vector<SMV> vmap(mesh.n_vertices());
  std::map<std::array<double, 3>, SMV> by_position;
  for (VH v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    if (weld) {
      auto [it, inserted] = by_position.try_emplace({p[0], p[1], p[2]});
      if (inserted) it->second = c.sm.add_vertex(K::Point_3(p[0], p[1], p[2]));
      vmap[v.idx()] = it->second;
    } else {
      vmap[v.idx()] = c.sm.add_vertex(K::Point_3(p[0], p[1], p[2]));
    }
  }
  std::vector<SMV> poly;
  for (FH f : mesh.faces()) {
    poly.clear();
    for (VH v : mesh.fv_range(f)) {
      const SMV w = vmap[v.idx()];
      if (weld && !poly.empty() && poly.back() == w) continue;
      poly.push_back(w);
    }
    while (weld && poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
    std::vector<SMV> distinct = poly;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (distinct.size() < 3) {
      c.untested.push_back(f.idx());
      continue;
    }
    SMF nf = c.sm.add_face(poly);
    if (nf == SM::null_face()) {
      // Not addable to the halfedge structure (after welding: a pinched polygon, or a face that
      // doubles one already added). Add it on fresh vertices: it is then tested against all.
      for (SMV& w : poly) w = c.sm.add_vertex(K::Point_3(c.sm.point(w)));
      nf = c.sm.add_face(poly);
    }
    if (nf == SM::null_face()) {
      c.untested.push_back(f.idx());
      continue;
    }
    c.origin[nf] = f.idx();
  }
  triangulate(c.sm, c.origin);
  return c;
}

void check_self_intersections(const Mesh& mesh, const ValidationOptions& opt, ReportBuilder& rb) {
  TriangulatedCopy c = make_triangulated_copy(mesh, opt.allow_zero_area);
  std::vector<std::pair<SMF, SMF>> hits;
  CGAL::Polygon_mesh_processing::self_intersections<CGAL::Sequential_tag>(c.sm, std::back_inserter(hits));
  std::set<std::pair<int, int>> pairs;
  std::set<int> degenerate;
  for (const auto& [t1, t2] : hits) {
    const int a = c.origin[t1], b = c.origin[t2];
    if (t1 == t2) {  // PMP reports a degenerate triangle as (t, t) and tests it against nothing
      degenerate.insert(a);
      continue;
    }
    pairs.insert({std::min(a, b), std::max(a, b)});
  }
  if (pairs.empty()) {
    rb.pass(kCheckSelfIntersections);
  } else {
    std::vector<int> ids;
    bool folds = false;
    for (const auto& [a, b] : pairs) {
      ids.push_back(a);
      ids.push_back(b);
      folds = folds || a == b;
    }
    std::string msg = count_of(pairs.size(), "pair", "pairs") + " of faces intersect";
    if (folds) msg += " (a pair (f,f): the two triangles of face f overlap, f folds onto itself)";
    rb.fail(kCheckSelfIntersections, std::move(msg), std::move(ids), "face pair");
  }
  if (!degenerate.empty())
    rb.note(kCheckSelfIntersections,
            count_of(degenerate.size(), "face triangulates", "faces triangulate") +
                " into a degenerate triangle, not tested against other faces",
            std::vector<int>(degenerate.begin(), degenerate.end()), "face");
  if (!c.untested.empty()) {
    std::string msg = count_of(c.untested.size(), "face collapses", "faces collapse") +
                      " to a point or segment once coincident vertices are identified (or could not be"
                      " copied), not tested";
    rb.note(kCheckSelfIntersections, std::move(msg), std::move(c.untested), "face");
  }
}
#endif

}  // namespace

bool self_intersection_check_available() { return NURBSUB_WITH_PMP != 0; }

namespace {

void check_self_intersections_if_asked(const Mesh& mesh, const ValidationOptions& opt, bool valid,
                                       bool finite, ReportBuilder& rb) {
  if (!opt.check_self_intersections) return;
#if NURBSUB_WITH_PMP
  if (!valid) {
    rb.note(kCheckSelfIntersections, "not run: the mesh is not a valid polygon mesh");
  } else if (!finite) {
    rb.note(kCheckSelfIntersections, "not run: the mesh has non-finite coordinates");
  } else {
    try {
      check_self_intersections(mesh, opt, rb);
    } catch (const std::exception& e) {
      rb.fail(kCheckSelfIntersections, std::string("CGAL raised: ") + e.what());
    }
  }
#else
  (void)mesh;
  (void)valid;
  (void)finite;
  rb.note(kCheckSelfIntersections,
          "not available: nurbsub was built without NURBSUB_WITH_PMP (CGAL Polygon_mesh_processing)");
#endif
}

}  // namespace

namespace validate_detail {

ValidationReport validate_mesh_reference(const Mesh& mesh, const ValidationOptions& opt) {
  ReportBuilder rb;
  const bool valid = check_valid_polygon_mesh(mesh, rb);
  const bool finite = check_finite(vd::non_finite_vertices(mesh), rb);
  const std::string not_run = "not run: the mesh is not a valid polygon mesh";
  if (valid) {
    check_all_quads(cgal_non_quads(mesh), rb);
    try {
      check_manifold(cgal_non_manifold_vertices(mesh), rb);
    } catch (const std::exception& e) {
      rb.fail(kCheckManifold, std::string("CGAL raised: ") + e.what());
    }
  } else {
    rb.note(kCheckAllQuads, not_run);
    rb.note(kCheckManifold, not_run);
  }
  // Border flags and counts only: meaningful on any structure.
  check_closed(CGAL::is_closed(mesh) ? std::vector<int>{} : vd::boundary_edges(mesh), opt, rb);
  check_euler(vd::count_vertices(mesh), vd::count_edges(mesh), vd::count_faces(mesh), opt, rb);
  if (valid) {
    check_boundary_loops(vd::boundary_loop_representatives(mesh), opt, rb);
    check_zero_area(vd::zero_area_faces(mesh, kZeroAreaRelTol), opt, rb);
  } else {
    rb.note(kCheckBoundaryLoops, not_run);
    rb.note(kCheckZeroArea, not_run);
  }
  check_self_intersections_if_asked(mesh, opt, valid, finite, rb);
  return rb.take();
}

}  // namespace validate_detail

// The plain scan decides and measures everything in four linear passes; a mesh it does not find
// valid goes through the element-by-element path, which names the defects (with CGAL's reason).
// Both give the same report (validate_tests compares them, and the scan's parts with CGAL's).
std::optional<ValidationReport> validate_mesh_read_only(const Mesh& mesh, const ValidationOptions& opt) {
  vd::PolygonMeshScan scan = vd::scan_polygon_mesh(mesh, kZeroAreaRelTol, opt.threads);
  if (!scan.valid) return std::nullopt;
  ReportBuilder rb;
  rb.pass(kCheckValidPolygonMesh);
  const bool finite = check_finite(std::move(scan.non_finite), rb);
  check_all_quads(std::move(scan.non_quads), rb);
  check_manifold(std::move(scan.non_manifold), rb);
  check_closed(vd::boundary_edges_of(scan.border_halfedges), opt, rb);
  // The scan found no deleted element: the counts are the arrays' sizes.
  check_euler(int(mesh.n_vertices()), int(mesh.n_edges()), int(mesh.n_faces()), opt, rb);
  check_boundary_loops(vd::boundary_loop_representatives_of(mesh, scan.border_halfedges), opt, rb);
  check_zero_area(std::move(scan.zero_area), opt, rb);
  check_self_intersections_if_asked(mesh, opt, true, finite, rb);
  return rb.take();
}

ValidationReport validate_mesh(const Mesh& mesh, const ValidationOptions& opt) {
  if (std::optional<ValidationReport> r = validate_mesh_read_only(mesh, opt)) return std::move(*r);
  return vd::validate_mesh_reference(mesh, opt);
}

}  // namespace nurbsub
