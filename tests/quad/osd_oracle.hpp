#pragma once
// OpenSubdiv's Far as the oracle of the degree-3 rules for boundaries, creases and corners:
// OpenSubdiv's regression shapes (regression/shapes/catmark_*.h, Apache-2.0, from Debian's
// source tarball: .ci/install-deps) read here by a parser of their own (independent of the
// project's OBJ reader), a manifold check of their own, the same case given to OpenSubdiv
// (TopologyDescriptor, Sdc::Options, uniform refinement, PrimvarRefinerReal<double>) and to
// subdivide_quad_mesh, and a point-set comparison by nearest point on a hash grid.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "quad_support.hpp"

#include "nurbsub/mesh/sharp_features.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#pragma GCC diagnostic pop

namespace nurbsub::test::osd {

// One subdivision case: a polygon mesh with its sharp features and rules, as both sides get it.
struct Case {
  std::vector<P3> points;
  std::vector<std::vector<int>> faces;
  std::vector<std::array<int, 2>> crease_edges;  // vertex pairs
  std::vector<float> crease_sharpness;           // one per pair
  std::vector<int> corner_vertices;
  std::vector<float> corner_sharpness;  // one per corner vertex
  BoundaryRule boundary = BoundaryRule::edge_only;
  CreaseMethod crease_method = CreaseMethod::uniform;
  TriangleRule triangles = TriangleRule::catmark;
};

// ---- The regression shapes -----------------------------------------------------------------

// The text of the C++ string the header defines (`static const std::string NAME = "..." "..."`,
// or `= std::string("..." ...) + std::string(...)`): every string literal after the first `=`
// up to the `;` that ends the declaration, escapes decoded, concatenated. The first literal may
// follow the `=` on the same line. Empty if the header holds no such declaration.
inline std::string string_of_header(const std::string& h) {
  std::size_t i = h.find("std::string");
  if (i == std::string::npos) return {};
  i = h.find('=', i);
  if (i == std::string::npos) return {};
  std::string out;
  for (++i; i < h.size() && h[i] != ';'; ++i) {
    if (h[i] == '/' && i + 1 < h.size() && h[i + 1] == '/') {  // a comment between literals
      while (i < h.size() && h[i] != '\n') ++i;
      continue;
    }
    if (h[i] != '"') continue;
    for (++i; i < h.size() && h[i] != '"'; ++i) {
      if (h[i] != '\\' || i + 1 >= h.size()) {
        out += h[i];
        continue;
      }
      const char e = h[++i];
      out += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e == '0' ? '\0' : e;
    }
  }
  return out;
}

struct Shape {
  std::string name;
  Case c;
  std::vector<std::string> out_of_scope;  // why the shape is not compared (tags)
  std::vector<std::string> problems;      // what the parser could not read
};

inline std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

// The OBJ subset of the shapes: `v x y z`, `f a[/t[/n]] ...` (1-based, negative relative),
// `t name i/f/s ints floats strings`; everything else ignored. Tags read: crease (vertex pairs;
// one sharpness for all or one per pair), corner (vertices; one sharpness or one each),
// interpolateboundary (1 edge-and-corner, 2 edge-only, 0 none: out of scope; absent: edge-only),
// creasemethod (normal | chaikin), smoothtriangles (catmark | smooth); hole, vertexedit,
// edgeedit and faceedit put the shape out of scope; face-varying tags do not touch positions.
inline Shape parse_shape(const std::string& name, const std::string& obj) {
  Shape s;
  s.name = name;
  std::istringstream in(obj);
  std::set<std::string> reasons;
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    if (w[0] == "v") {
      if (w.size() < 4) {
        s.problems.push_back("short vertex line: " + line);
        continue;
      }
      s.c.points.push_back({std::stod(w[1]), std::stod(w[2]), std::stod(w[3])});
    } else if (w[0] == "f") {
      std::vector<int> f;
      for (std::size_t k = 1; k < w.size(); ++k) {
        const int v = std::stoi(w[k].substr(0, w[k].find('/')));
        f.push_back(v < 0 ? int(s.c.points.size()) + v : v - 1);
      }
      s.c.faces.push_back(f);
    } else if (w[0] == "t" && w.size() >= 3) {
      const std::string& tag = w[1];
      int ni = 0, nf = 0, ns = 0;
      if (std::sscanf(w[2].c_str(), "%d/%d/%d", &ni, &nf, &ns) != 3 ||
          w.size() < std::size_t(3 + ni + nf + ns)) {
        s.problems.push_back("unreadable tag: " + line);
        continue;
      }
      std::vector<int> ints;
      std::vector<float> floats;
      std::vector<std::string> strings;
      std::size_t k = 3;
      for (int j = 0; j < ni; ++j) ints.push_back(std::stoi(w[k++]));
      for (int j = 0; j < nf; ++j) floats.push_back(std::stof(w[k++]));
      for (int j = 0; j < ns; ++j) strings.push_back(w[k++]);
      auto value = [&](std::size_t j) { return std::max(0.0f, floats.size() > 1 ? floats.at(j) : floats.at(0)); };
      if (tag == "crease") {
        if (floats.empty() || ni % 2 || (floats.size() > 1 && floats.size() != std::size_t(ni / 2))) {
          s.problems.push_back("crease tag: " + line);
          continue;
        }
        for (int j = 0; j + 1 < ni; j += 2) {
          s.c.crease_edges.push_back({ints[std::size_t(j)], ints[std::size_t(j + 1)]});
          s.c.crease_sharpness.push_back(value(std::size_t(j / 2)));
        }
      } else if (tag == "corner") {
        if (floats.empty() || (floats.size() > 1 && floats.size() != std::size_t(ni))) {
          s.problems.push_back("corner tag: " + line);
          continue;
        }
        for (int j = 0; j < ni; ++j) {
          s.c.corner_vertices.push_back(ints[std::size_t(j)]);
          s.c.corner_sharpness.push_back(value(std::size_t(j)));
        }
      } else if (tag == "interpolateboundary" && ni == 1) {
        if (ints[0] == 0) reasons.insert("interpolateboundary 0 (VTX_BOUNDARY_NONE)");
        else if (ints[0] == 1) s.c.boundary = BoundaryRule::edge_and_corner;
        else if (ints[0] == 2) s.c.boundary = BoundaryRule::edge_only;
        else s.problems.push_back("interpolateboundary: " + line);
      } else if (tag == "creasemethod" && ns == 1) {
        if (strings[0] == "chaikin") s.c.crease_method = CreaseMethod::chaikin;
        else if (strings[0] == "normal") s.c.crease_method = CreaseMethod::uniform;
        else s.problems.push_back("creasemethod: " + line);
      } else if (tag == "smoothtriangles" && ns == 1) {
        if (strings[0] == "smooth") s.c.triangles = TriangleRule::smooth;
        else if (strings[0] == "catmark") s.c.triangles = TriangleRule::catmark;
        else s.problems.push_back("smoothtriangles: " + line);
      } else if (tag == "hole") {
        reasons.insert("holes");
      } else if (tag == "vertexedit" || tag == "edgeedit" || tag == "faceedit") {
        reasons.insert("hierarchical edits (" + tag + ")");
      } else if (tag.rfind("facevarying", 0) != 0) {
        s.problems.push_back("unknown tag: " + line);
      }
    }
  }
  for (const auto& f : s.c.faces)
    for (int v : f)
      if (v < 0 || v >= int(s.c.points.size())) s.problems.push_back("face index out of range");
  s.out_of_scope.assign(reasons.begin(), reasons.end());
  return s;
}

// Why OpenMesh cannot hold the polygons as a 2-manifold: an edge of more than two faces or of
// two faces running the same way, a vertex whose faces form more than one fan, a vertex in no
// face, a face with a repeated vertex or two faces on the same vertices. Empty when manifold.
inline std::string nonmanifold_reason(std::size_t n_vertices, const std::vector<std::vector<int>>& faces) {
  std::map<std::pair<int, int>, int> directed;  // (a, b): how many faces run a -> b
  std::set<std::vector<int>> vertex_sets;
  std::vector<int> used(n_vertices, 0);
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const auto& f = faces[fi];
    std::vector<int> sorted = f;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      return "face " + std::to_string(fi) + " repeats a vertex";
    if (!vertex_sets.insert(sorted).second) return "face " + std::to_string(fi) + " repeats another face's vertices";
    for (std::size_t k = 0; k < f.size(); ++k) {
      used[std::size_t(f[k])] = 1;
      if (++directed[{f[k], f[(k + 1) % f.size()]}] > 1)
        return "edge " + std::to_string(f[k]) + "-" + std::to_string(f[(k + 1) % f.size()]) +
               " has two faces running the same way (or more than two faces)";
    }
  }
  for (std::size_t v = 0; v < n_vertices; ++v)
    if (!used[v]) return "vertex " + std::to_string(v) + " is in no face";
  // Fans: at vertex v each face corner (prev -> v -> next) links the neighbour `prev` to `next`;
  // the corners are one fan when following next -> (the corner whose prev is that vertex) visits
  // them all from a start where the chain begins (a boundary) or anywhere (interior).
  std::vector<std::vector<std::array<int, 2>>> corners(n_vertices);
  for (const auto& f : faces)
    for (std::size_t k = 0; k < f.size(); ++k)
      corners[std::size_t(f[k])].push_back({f[(k + f.size() - 1) % f.size()], f[(k + 1) % f.size()]});
  for (std::size_t v = 0; v < n_vertices; ++v) {
    const auto& cs = corners[v];
    std::map<int, std::size_t> by_prev;  // prev neighbour -> corner (unique: no edge repeats a direction)
    std::set<int> nexts;
    for (std::size_t k = 0; k < cs.size(); ++k) {
      by_prev[cs[k][0]] = k;
      nexts.insert(cs[k][1]);
    }
    std::size_t start = 0, starts = 0;
    for (std::size_t k = 0; k < cs.size(); ++k)
      if (!nexts.count(cs[k][0])) {  // nothing turns into this corner: a boundary fan begins
        start = k;
        ++starts;
      }
    std::size_t seen = 0;
    std::vector<char> visited(cs.size(), 0);
    for (std::size_t k = start; !visited[k];) {
      visited[k] = 1;
      ++seen;
      auto it = by_prev.find(cs[k][1]);
      if (it == by_prev.end()) break;
      k = it->second;
    }
    if (starts > 1 || seen != cs.size()) return "vertex " + std::to_string(v) + " has more than one fan of faces";
  }
  return {};
}

// The shapes directory fixed at configure time (NURBSUB_OSD_SHAPES_DIR, see tests/quad/CMakeLists.txt).
inline std::vector<std::filesystem::path> catmark_headers(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("catmark_", 0) == 0 && e.path().extension() == ".h") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline Shape load_shape(const std::filesystem::path& header) {
  std::ifstream in(header, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = string_of_header(ss.str());
  Shape s = parse_shape(header.stem().string(), text);
  if (text.empty()) s.problems.push_back("no string literal in " + header.string());
  return s;
}

// ---- Our side ------------------------------------------------------------------------------

inline QuadOptions options(int levels, int degree) {
  QuadOptions o;
  o.levels = levels;
  o.degree = degree;
  return o;
}

// The case as our mesh: mesh_from_polygons (vertex i = point i) and its sharp features.
// Throws InputError as mesh_from_polygons does; a crease on a missing edge is an InputError too.
inline Mesh mesh_of(const Case& c) {
  Mesh m = mesh_from_polygons(c.points, c.faces);
  SharpFeatures f;
  f.edge.assign(m.n_edges(), 0.0f);
  f.vertex.assign(m.n_vertices(), 0.0f);
  for (std::size_t k = 0; k < c.crease_edges.size(); ++k) {
    const auto h = m.find_halfedge(m.vertex_handle(c.crease_edges[k][0]), m.vertex_handle(c.crease_edges[k][1]));
    if (!h.is_valid())
      throw InputError("crease on a missing edge " + std::to_string(c.crease_edges[k][0]) + "-" +
                       std::to_string(c.crease_edges[k][1]));
    f.edge[std::size_t(m.edge_handle(h).idx())] = c.crease_sharpness[k];
  }
  for (std::size_t k = 0; k < c.corner_vertices.size(); ++k)
    f.vertex.at(std::size_t(c.corner_vertices[k])) = c.corner_sharpness[k];
  f.boundary = c.boundary;
  f.crease_method = c.crease_method;
  f.triangles = c.triangles;
  write_sharp_features(m, f);
  return m;
}

// ---- OpenSubdiv's side ---------------------------------------------------------------------

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

inline Sdc::Options sdc_options(const Case& c) {
  Sdc::Options o;
  o.SetVtxBoundaryInterpolation(c.boundary == BoundaryRule::edge_and_corner
                                    ? Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER
                                    : Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  o.SetCreasingMethod(c.crease_method == CreaseMethod::chaikin ? Sdc::Options::CREASE_CHAIKIN
                                                               : Sdc::Options::CREASE_UNIFORM);
  o.SetTriangleSubdivision(c.triangles == TriangleRule::smooth ? Sdc::Options::TRI_SUB_SMOOTH
                                                              : Sdc::Options::TRI_SUB_CATMARK);
  return o;
}

struct OsdPoint {
  double p[3] = {0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdPoint& s, double w) {
    for (int k = 0; k < 3; ++k) p[k] += w * s.p[k];
  }
};

// OpenSubdiv's refiner of the case (level 0 only).
inline std::unique_ptr<Far::TopologyRefiner> osd_refiner(const Case& c) {
  std::vector<int> counts, indices, pairs, corners = c.corner_vertices;
  for (const auto& f : c.faces) {
    counts.push_back(int(f.size()));
    indices.insert(indices.end(), f.begin(), f.end());
  }
  for (const auto& e : c.crease_edges) pairs.insert(pairs.end(), e.begin(), e.end());
  Far::TopologyDescriptor desc;
  desc.numVertices = int(c.points.size());
  desc.numFaces = int(c.faces.size());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = indices.data();
  desc.numCreases = int(c.crease_edges.size());
  desc.creaseVertexIndexPairs = pairs.data();
  desc.creaseWeights = c.crease_sharpness.data();
  desc.numCorners = int(corners.size());
  desc.cornerVertexIndices = corners.data();
  desc.cornerWeights = c.corner_sharpness.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc_options(c))));
  if (!refiner) throw std::runtime_error("OpenSubdiv refused the topology");
  return refiner;
}

// How many vertices and edges OpenSubdiv itself tags non-manifold at level 0.
inline int osd_nonmanifold_count(const Case& c) {
  const auto refiner = osd_refiner(c);
  const Far::TopologyLevel& l0 = refiner->GetLevel(0);
  int n = 0;
  for (int v = 0; v < l0.GetNumVertices(); ++v) n += l0.IsVertexNonManifold(v);
  for (int e = 0; e < l0.GetNumEdges(); ++e) n += l0.IsEdgeNonManifold(e);
  return n;
}

// The points of level `levels` of OpenSubdiv's Catmark refinement of the case.
inline std::vector<P3> osd_points(const Case& c, int levels) {
  const auto refiner = osd_refiner(c);
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
  std::vector<OsdPoint> cur(c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) cur[i].p[k] = c.points[i][k];
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  for (int l = 1; l <= levels; ++l) {
    std::vector<OsdPoint> next(std::size_t(refiner->GetLevel(l).GetNumVertices()));
    const OsdPoint* src = cur.data();
    OsdPoint* dst = next.data();
    primvar.Interpolate(l, src, dst);
    cur.swap(next);
  }
  std::vector<P3> out;
  for (const auto& q : cur) out.push_back({q.p[0], q.p[1], q.p[2]});
  return out;
}

// ---- Point sets ----------------------------------------------------------------------------

struct SetMatch {
  bool ok = false;
  std::string why;
  double max_dist = 0;  // over the matched pairs
};

// Matches each point of `a` to the nearest still unmatched point of `b` among the 27 grid cells
// around it (cells of about one average spacing), so that coincident points pair off. ok when the
// counts agree and every distance is within tol.
inline SetMatch match_point_sets(const std::vector<P3>& a, const std::vector<P3>& b, double tol) {
  SetMatch r;
  if (a.size() != b.size()) {
    r.why = "point counts differ: " + std::to_string(a.size()) + " and " + std::to_string(b.size());
    return r;
  }
  if (a.empty()) {
    r.ok = true;
    return r;
  }
  P3 lo{1e300, 1e300, 1e300};
  for (const auto& p : b)
    for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]);
  const double diag = bbox_diagonal(b);
  const double cell = std::max(diag / std::cbrt(double(b.size())), std::max(8 * tol, 1e-300));
  auto key_of = [&](const P3& p, int dx, int dy, int dz) {
    const auto c = [&](std::size_t k, int d) { return std::int64_t(std::floor((p[k] - lo[k]) / cell)) + d; };
    return (c(0, dx) * 73856093) ^ (c(1, dy) * 19349663) ^ (c(2, dz) * 83492791);
  };
  std::unordered_multimap<std::int64_t, std::size_t> grid;
  for (std::size_t j = 0; j < b.size(); ++j) grid.emplace(key_of(b[j], 0, 0, 0), j);
  std::vector<char> used(b.size(), 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    double best = 1e300;
    std::size_t bj = b.size();
    std::set<std::int64_t> keys;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) keys.insert(key_of(a[i], dx, dy, dz));
    for (std::int64_t key : keys) {
      auto [first, last] = grid.equal_range(key);
      for (auto it = first; it != last; ++it)
        if (!used[it->second] && dist(a[i], b[it->second]) < best) {
          best = dist(a[i], b[it->second]);
          bj = it->second;
        }
    }
    if (bj == b.size()) {
      r.why = "point " + std::to_string(i) + " has no unmatched point within a grid cell (" + std::to_string(cell) + ")";
      r.max_dist = 1e300;
      return r;
    }
    used[bj] = 1;
    r.max_dist = std::max(r.max_dist, best);
  }
  r.ok = r.max_dist <= tol;
  if (!r.ok) {
    std::ostringstream w;
    w << "largest distance " << r.max_dist << " > " << tol;
    r.why = w.str();
  }
  return r;
}

}  // namespace nurbsub::test::osd
