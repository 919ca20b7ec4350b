// nurbsub against independent subdivision implementations on a closed, regular quad torus.
//
// With uniform intervals in both (periodic) directions, one level of the non-uniform algorithm
// is a known stationary scheme:
//   degree 3 x 3: one level of Catmull-Clark (peers: CGAL's PQQ with CatmullClark_mask_3, and
//                 OpenSubdiv's Far, Catmark scheme, uniform refinement to level 1);
//   degree 2 x 2: one level of Doo-Sabin (peer: CGAL's DQQ with DooSabin_mask_3, whose quad
//                 corner mask is 9/16, 3/16, 3/16, 1/16; also the same mask written out here,
//                 which knows which input face and corner every point comes from).
// The refined grid (2 nu) x (2 nv) and the peer's refined mesh (4 nu nv vertices in both cases)
// are matched by nearest point, with a uniqueness check (exactly one peer vertex within
// 1e-9 * size of every grid point, and the map a bijection), and the match is then checked
// against the topology: every quad of the refined grid must be a face of the peer's mesh, with
// the same orientation, and the refined input vertices (Catmull-Clark) or face corners
// (Doo-Sabin) must sit at grid indices 2i + const (mod 2 nu), 2j + const (mod 2 nv).
// Coordinates must then agree to 1e-12 of the control grid's bounding-box diagonal.
//
// Negative controls: non-uniform intervals must NOT reproduce Catmull-Clark / Doo-Sabin, and the
// matcher itself must reject a duplicated vertex and flag a perturbed one.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "nurbsub/surface/surface.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#if NURBSUB_PEERS_HAVE_OSD
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#endif
#pragma GCC diagnostic pop

namespace nurbsub::test {
namespace {

constexpr double kMatchTol = 1e-9;   // relative to size: radius of the nearest-point match
constexpr double kCoordTol = 1e-12;  // relative to size: point-for-point agreement
constexpr double kPi = 3.14159265358979323846;

using P3 = std::array<double, 3>;

double dist(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

P3 grid_point(const Grid& g, Index i, Index j) {
  const double* p = g.point(i, j);
  return {p[0], p[1], p[2]};
}

// A polygon mesh in plain arrays: what every peer is converted to.
struct PolyMesh {
  std::vector<P3> points;
  std::vector<std::vector<int>> faces;
};

// Uniform in [0, 1), the same on every platform (not std::uniform_real_distribution).
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

// A torus (R = 3, r = 1) sampled nu x nv, every coordinate perturbed by up to +-0.25.
Grid torus(Index nu, Index nv, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Grid g(nu, nv, 3);
  for (Index i = 0; i < nu; ++i)
    for (Index j = 0; j < nv; ++j) {
      const double a = 2 * kPi * double(i) / double(nu), b = 2 * kPi * double(j) / double(nv);
      double* p = g.point(i, j);
      p[0] = (3 + std::cos(b)) * std::cos(a);
      p[1] = (3 + std::cos(b)) * std::sin(a);
      p[2] = std::sin(b);
      for (int k = 0; k < 3; ++k) p[k] += 0.5 * (unit(rng) - 0.5);
    }
  return g;
}

double bbox_diagonal(const Grid& g) {
  P3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j)
      for (int k = 0; k < 3; ++k) {
        lo[std::size_t(k)] = std::min(lo[std::size_t(k)], g.point(i, j)[k]);
        hi[std::size_t(k)] = std::max(hi[std::size_t(k)], g.point(i, j)[k]);
      }
  return dist(lo, hi);
}

int vid(const Grid& g, Index i, Index j) {
  return int(((i % g.nu + g.nu) % g.nu) * g.nv + ((j % g.nv + g.nv) % g.nv));
}

// The control grid as a closed quad mesh: vertex (i, j) is i * nv + j, face (i, j) is
// (i, j) (i+1, j) (i+1, j+1) (i, j+1), cyclically in both directions.
PolyMesh grid_mesh(const Grid& g) {
  PolyMesh m;
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j) m.points.push_back(grid_point(g, i, j));
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j)
      m.faces.push_back({vid(g, i, j), vid(g, i + 1, j), vid(g, i + 1, j + 1), vid(g, i, j + 1)});
  return m;
}

// nurbsub: both directions periodic, the given intervals (uniform when empty), one level.
Surface make_surface(const Grid& g, int degree, std::vector<double> iu = {},
                     std::vector<double> iv = {}) {
  Surface s;
  s.u = iu.empty() ? Direction::uniform(degree, g.nu, true)
                   : Direction::periodic_from_intervals(degree, std::move(iu));
  s.v = iv.empty() ? Direction::uniform(degree, g.nv, true)
                   : Direction::periodic_from_intervals(degree, std::move(iv));
  s.points = g;
  return s;
}

Grid nurbsub_level(const Surface& s) {
  Surface r = subdivide(s);
  EXPECT_TRUE(r.u.periodic && r.v.periodic);
  EXPECT_EQ(r.points.nu, 2 * s.points.nu);
  EXPECT_EQ(r.points.nv, 2 * s.points.nv);
  EXPECT_EQ(r.points.dim, 3);
  return r.points;
}

// ---------------------------------------------------------------------------------------------
// Peers.

using Kernel = CGAL::Simple_cartesian<double>;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;

CgalMesh to_cgal(const PolyMesh& in) {
  CgalMesh m;
  std::vector<CgalMesh::Vertex_index> v;
  for (const P3& p : in.points) v.push_back(m.add_vertex(Kernel::Point_3(p[0], p[1], p[2])));
  for (const auto& f : in.faces) {
    std::vector<CgalMesh::Vertex_index> fv;
    for (int k : f) fv.push_back(v[std::size_t(k)]);
    if (m.add_face(fv) == CgalMesh::null_face()) ADD_FAILURE() << "CGAL rejected a face";
  }
  return m;
}

PolyMesh from_cgal(const CgalMesh& m) {
  EXPECT_FALSE(m.has_garbage());
  PolyMesh out;
  out.points.resize(m.number_of_vertices());
  for (CgalMesh::Vertex_index v : m.vertices()) {
    const Kernel::Point_3& p = m.point(v);
    out.points.at(std::size_t(v.idx())) = {p.x(), p.y(), p.z()};
  }
  for (CgalMesh::Face_index f : m.faces()) {
    std::vector<int> fv;
    for (CgalMesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
      fv.push_back(int(v.idx()));
    out.faces.push_back(std::move(fv));
  }
  return out;
}

// CGAL's PQQ keeps the descriptors of the input vertices (their refined positions are written
// back to them), so vertex k of the output is the refined input vertex k.
PolyMesh cgal_catmull_clark(const Grid& g) {
  CgalMesh m = to_cgal(grid_mesh(g));
  CGAL::Subdivision_method_3::CatmullClark_subdivision(
      m, CGAL::parameters::number_of_iterations(1));
  return from_cgal(m);
}

PolyMesh cgal_doo_sabin(const Grid& g) {
  CgalMesh m = to_cgal(grid_mesh(g));
  CGAL::Subdivision_method_3::DooSabin_subdivision(m, CGAL::parameters::number_of_iterations(1));
  m.collect_garbage();  // DQQ removes the input vertices, faces and edges
  return from_cgal(m);
}

#if NURBSUB_PEERS_HAVE_OSD
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

struct OsdPoint {
  double p[3] = {0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdPoint& s, double w) {
    for (int k = 0; k < 3; ++k) p[k] += w * s.p[k];
  }
};

struct OsdResult {
  PolyMesh mesh;
  std::vector<int> child_of_vertex;  // level-1 vertex refined from each input vertex
};

OsdResult osd_catmull_clark(const Grid& g) {
  const PolyMesh in = grid_mesh(g);
  std::vector<int> counts, indices;
  for (const auto& f : in.faces) {
    counts.push_back(int(f.size()));
    indices.insert(indices.end(), f.begin(), f.end());
  }
  Far::TopologyDescriptor desc;
  desc.numVertices = int(in.points.size());
  desc.numFaces = int(in.faces.size());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = indices.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);  // no boundary anyway
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  OsdResult r;
  if (!refiner) {
    ADD_FAILURE() << "OpenSubdiv rejected the torus";
    return r;
  }
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
  std::vector<OsdPoint> src(in.points.size());
  for (std::size_t k = 0; k < src.size(); ++k)
    for (std::size_t c = 0; c < 3; ++c) src[k].p[c] = in.points[k][c];
  const Far::TopologyLevel& l1 = refiner->GetLevel(1);
  std::vector<OsdPoint> dst(std::size_t(l1.GetNumVertices()));
  Far::PrimvarRefinerReal<double>(*refiner).Interpolate(1, src, dst);
  for (const OsdPoint& q : dst) r.mesh.points.push_back({q.p[0], q.p[1], q.p[2]});
  for (int f = 0; f < l1.GetNumFaces(); ++f) {
    Far::ConstIndexArray fv = l1.GetFaceVertices(f);
    std::vector<int> face;
    for (int k = 0; k < fv.size(); ++k) face.push_back(fv[k]);
    r.mesh.faces.push_back(std::move(face));
  }
  const Far::TopologyLevel& l0 = refiner->GetLevel(0);
  for (int v = 0; v < l0.GetNumVertices(); ++v)
    r.child_of_vertex.push_back(l0.GetVertexChildVertex(v));
  return r;
}
#endif

// Doo-Sabin written out from the uniform quadratic B-spline mask: the point of input face (i, j)
// at its corner (i + ci, j + cj) is 9/16 that corner + 3/16 each of its two neighbours in the
// face + 1/16 the opposite corner. Vertex id ((i * nv + j) * 2 + ci) * 2 + cj.
PolyMesh mask_doo_sabin(const Grid& g) {
  PolyMesh m;
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j)
      for (Index ci = 0; ci < 2; ++ci)
        for (Index cj = 0; cj < 2; ++cj) {
          const P3 c = grid_point(g, (i + ci) % g.nu, (j + cj) % g.nv);
          const P3 nu_ = grid_point(g, (i + 1 - ci) % g.nu, (j + cj) % g.nv);
          const P3 nv_ = grid_point(g, (i + ci) % g.nu, (j + 1 - cj) % g.nv);
          const P3 o = grid_point(g, (i + 1 - ci) % g.nu, (j + 1 - cj) % g.nv);
          P3 p;
          for (std::size_t k = 0; k < 3; ++k)
            p[k] = (9 * c[k] + 3 * nu_[k] + 3 * nv_[k] + o[k]) / 16;
          m.points.push_back(p);
        }
  return m;  // no faces: used for the index correspondence only
}

// ---------------------------------------------------------------------------------------------
// Matching.

struct Match {
  bool bijection = false;
  std::string why;             // first reason the match is not a bijection
  std::vector<int> peer_of;    // grid point a * nv + b -> peer vertex (-1: none or ambiguous)
  double max_dev = 0;          // over matched points, relative to size
  double max_nearest = 0;      // over all grid points: distance to the nearest peer vertex / size
};

Match match(const Grid& g, const std::vector<P3>& peer, double size) {
  Match m;
  const std::size_t n = std::size_t(g.nu * g.nv);
  m.peer_of.assign(n, -1);
  std::ostringstream why;
  if (peer.size() != n)
    why << "vertex counts differ: grid " << n << ", peer " << peer.size() << "; ";
  std::vector<int> used(peer.size(), -1);
  bool ok = peer.size() == n;
  for (Index a = 0; a < g.nu; ++a)
    for (Index b = 0; b < g.nv; ++b) {
      const P3 p = grid_point(g, a, b);
      int hits = 0, hit = -1;
      double nearest = 1e300;
      for (std::size_t k = 0; k < peer.size(); ++k) {
        const double d = dist(p, peer[k]);
        nearest = std::min(nearest, d);
        if (d <= kMatchTol * size) {
          ++hits;
          hit = int(k);
        }
      }
      m.max_nearest = std::max(m.max_nearest, nearest / size);
      if (hits != 1) {
        if (ok) why << "grid point (" << a << ", " << b << ") has " << hits << " peer vertices within "
                    << kMatchTol << " * size (nearest at " << nearest / size << " * size); ";
        ok = false;
        continue;
      }
      if (used[std::size_t(hit)] >= 0) {
        if (ok) why << "peer vertex " << hit << " matched twice; ";
        ok = false;
        continue;
      }
      used[std::size_t(hit)] = int(a * g.nv + b);
      m.peer_of[std::size_t(a * g.nv + b)] = hit;
      m.max_dev = std::max(m.max_dev, dist(p, peer[std::size_t(hit)]) / size);
    }
  m.bijection = ok;
  m.why = why.str();
  return m;
}

// Every quad of the (periodic) grid, mapped through the match, must be a face of the peer mesh
// with the same cyclic order (the same orientation), and the peer must have no other faces.
void expect_same_faces(const Grid& g, const Match& m, const PolyMesh& peer, const char* what) {
  ASSERT_TRUE(m.bijection);
  std::map<std::vector<int>, std::vector<int>> by_set;  // sorted ids -> face as given
  for (const auto& f : peer.faces) {
    std::vector<int> key = f;
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(by_set.emplace(key, f).second) << what << ": two peer faces on the same vertices";
  }
  EXPECT_EQ(peer.faces.size(), std::size_t(g.nu * g.nv)) << what;
  int missing = 0, reversed = 0;
  for (Index a = 0; a < g.nu; ++a)
    for (Index b = 0; b < g.nv; ++b) {
      auto at = [&](Index i, Index j) { return m.peer_of[std::size_t(vid(g, i, j))]; };
      const std::vector<int> quad = {at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)};
      std::vector<int> key = quad;
      std::sort(key.begin(), key.end());
      auto it = by_set.find(key);
      if (it == by_set.end()) {
        ++missing;
        continue;
      }
      const std::vector<int>& f = it->second;
      ASSERT_EQ(f.size(), 4u);
      const std::size_t s = std::size_t(std::find(f.begin(), f.end(), quad[0]) - f.begin());
      if (f[(s + 1) % 4] != quad[1]) ++reversed;
    }
  EXPECT_EQ(missing, 0) << what << ": grid quads that are not peer faces";
  EXPECT_EQ(reversed, 0) << what << ": grid quads whose peer face has the opposite orientation";
}

// The peer vertex `peer_id[q]` of each source q (an input vertex, or a face corner) must sit at
// grid index (base_u[q] + ou, base_v[q] + ov), mod the grid size, for one constant (ou, ov).
std::array<Index, 2> expect_constant_offset(const Grid& g, const Match& m,
                                            const std::vector<int>& peer_id,
                                            const std::vector<std::array<Index, 2>>& base,
                                            const char* what) {
  std::vector<int> grid_of(m.peer_of.size(), -1);
  for (std::size_t q = 0; q < m.peer_of.size(); ++q)
    if (m.peer_of[q] >= 0) grid_of[std::size_t(m.peer_of[q])] = int(q);
  std::set<std::array<Index, 2>> offsets;
  for (std::size_t q = 0; q < peer_id.size(); ++q) {
    const int gq = grid_of.at(std::size_t(peer_id[q]));
    if (gq < 0) {
      ADD_FAILURE() << what << ": source " << q << " has no grid point";
      continue;
    }
    const Index a = gq / g.nv, b = gq % g.nv;
    offsets.insert({((a - base[q][0]) % g.nu + g.nu) % g.nu, ((b - base[q][1]) % g.nv + g.nv) % g.nv});
  }
  EXPECT_EQ(offsets.size(), 1u) << what << ": the grid index of a refined point is not "
                                 << "base + constant for every source";
  return offsets.empty() ? std::array<Index, 2>{-1, -1} : *offsets.begin();
}

// `offset`: see expect_constant_offset; omitted where the peer does not say where a point
// comes from.
void report(const char* peer, const char* scheme, const Grid& in, const Match& m,
            const std::array<Index, 2>* offset = nullptr) {
  std::printf("[ peers    ] %-24s %-13s %2td x %-2td -> %3td x %-3td  max deviation %.3e * size",
              peer, scheme, in.nu, in.nv, 2 * in.nu, 2 * in.nv, m.max_dev);
  if (offset) std::printf("  (grid index = base + (%td, %td))", (*offset)[0], (*offset)[1]);
  std::printf("\n");
}

struct TorusCase {
  Index nu, nv;
  std::uint64_t seed;
};
const TorusCase kCases[] = {{12, 8, 1}, {7, 5, 2}, {3, 4, 3}};

// ---------------------------------------------------------------------------------------------

TEST(PeerSubdivision, CubicUniformIsCatmullClarkCgal) {
  for (const TorusCase& tc : kCases) {
    SCOPED_TRACE(testing::Message() << tc.nu << " x " << tc.nv);
    const Grid in = torus(tc.nu, tc.nv, tc.seed);
    const double size = bbox_diagonal(in);
    const Grid out = nurbsub_level(make_surface(in, 3));
    const PolyMesh peer = cgal_catmull_clark(in);
    ASSERT_EQ(peer.points.size(), std::size_t(4 * tc.nu * tc.nv));
    const Match m = match(out, peer.points, size);
    ASSERT_TRUE(m.bijection) << m.why;
    expect_same_faces(out, m, peer, "CGAL Catmull-Clark");
    std::vector<int> ids;
    std::vector<std::array<Index, 2>> base;
    for (Index i = 0; i < tc.nu; ++i)
      for (Index j = 0; j < tc.nv; ++j) {
        ids.push_back(vid(in, i, j));  // CGAL keeps input vertex k as output vertex k
        base.push_back({2 * i, 2 * j});
      }
    const auto off = expect_constant_offset(out, m, ids, base, "CGAL Catmull-Clark");
    report("CGAL", "Catmull-Clark", in, m, &off);
    EXPECT_LE(m.max_dev, kCoordTol);
  }
}

TEST(PeerSubdivision, CubicUniformIsCatmullClarkOpenSubdiv) {
#if !NURBSUB_PEERS_HAVE_OSD
  GTEST_SKIP() << "OpenSubdiv (osdCPU) not found at configure time";
#else
  for (const TorusCase& tc : kCases) {
    SCOPED_TRACE(testing::Message() << tc.nu << " x " << tc.nv);
    const Grid in = torus(tc.nu, tc.nv, tc.seed);
    const double size = bbox_diagonal(in);
    const Grid out = nurbsub_level(make_surface(in, 3));
    const OsdResult peer = osd_catmull_clark(in);
    ASSERT_EQ(peer.mesh.points.size(), std::size_t(4 * tc.nu * tc.nv));
    const Match m = match(out, peer.mesh.points, size);
    ASSERT_TRUE(m.bijection) << m.why;
    expect_same_faces(out, m, peer.mesh, "OpenSubdiv Catmark");
    std::vector<std::array<Index, 2>> base;
    for (Index i = 0; i < tc.nu; ++i)
      for (Index j = 0; j < tc.nv; ++j) base.push_back({2 * i, 2 * j});
    const auto off = expect_constant_offset(out, m, peer.child_of_vertex, base, "OpenSubdiv Catmark");
    report("OpenSubdiv Far", "Catmull-Clark", in, m, &off);
    EXPECT_LE(m.max_dev, kCoordTol);
  }
#endif
}

TEST(PeerSubdivision, QuadraticUniformIsDooSabinCgal) {
  for (const TorusCase& tc : kCases) {
    SCOPED_TRACE(testing::Message() << tc.nu << " x " << tc.nv);
    const Grid in = torus(tc.nu, tc.nv, tc.seed);
    const double size = bbox_diagonal(in);
    const Grid out = nurbsub_level(make_surface(in, 2));
    const PolyMesh peer = cgal_doo_sabin(in);
    ASSERT_EQ(peer.points.size(), std::size_t(4 * tc.nu * tc.nv));
    const Match m = match(out, peer.points, size);
    ASSERT_TRUE(m.bijection) << m.why;
    expect_same_faces(out, m, peer, "CGAL Doo-Sabin");
    report("CGAL", "Doo-Sabin", in, m);
    EXPECT_LE(m.max_dev, kCoordTol);
  }
}

// The mask written out knows each point's input face and corner: this pins which grid index
// holds which corner (the CGAL output's vertex order is an implementation detail of DQQ).
TEST(PeerSubdivision, QuadraticUniformIsDooSabinMask) {
  for (const TorusCase& tc : kCases) {
    SCOPED_TRACE(testing::Message() << tc.nu << " x " << tc.nv);
    const Grid in = torus(tc.nu, tc.nv, tc.seed);
    const double size = bbox_diagonal(in);
    const Grid out = nurbsub_level(make_surface(in, 2));
    const PolyMesh peer = mask_doo_sabin(in);
    const Match m = match(out, peer.points, size);
    ASSERT_TRUE(m.bijection) << m.why;
    std::vector<int> ids;
    std::vector<std::array<Index, 2>> base;
    for (Index i = 0; i < tc.nu; ++i)
      for (Index j = 0; j < tc.nv; ++j)
        for (Index ci = 0; ci < 2; ++ci)
          for (Index cj = 0; cj < 2; ++cj) {
            ids.push_back(int(((i * tc.nv + j) * 2 + ci) * 2 + cj));
            base.push_back({2 * i + ci, 2 * j + cj});
          }
    const auto off = expect_constant_offset(out, m, ids, base, "Doo-Sabin mask");
    report("mask 9/16,3/16,3/16,1/16", "Doo-Sabin", in, m, &off);
    EXPECT_LE(m.max_dev, kCoordTol);
  }
}

// Uniform intervals of any (common) length are the same knots up to scale: still the same
// schemes.
TEST(PeerSubdivision, ScaledUniformIntervalsAreStillTheStationarySchemes) {
  const Grid in = torus(7, 5, 4);
  const double size = bbox_diagonal(in);
  for (int degree : {2, 3}) {
    const Grid out = nurbsub_level(make_surface(in, degree, std::vector<double>(7, 0.37),
                                                std::vector<double>(5, 2.5)));
    const PolyMesh peer = degree == 3 ? cgal_catmull_clark(in) : cgal_doo_sabin(in);
    const Match m = match(out, peer.points, size);
    ASSERT_TRUE(m.bijection) << "degree " << degree << ": " << m.why;
    EXPECT_LE(m.max_dev, kCoordTol) << "degree " << degree;
  }
}

// Non-uniform intervals: the result must differ from the stationary schemes. Measured without
// any matching: the largest distance from a nurbsub point to the nearest peer vertex.
TEST(PeerSubdivision, NonUniformIntervalsDifferFromTheStationarySchemes) {
  std::mt19937_64 rng(99);
  for (const TorusCase& tc : kCases) {
    SCOPED_TRACE(testing::Message() << tc.nu << " x " << tc.nv);
    const Grid in = torus(tc.nu, tc.nv, tc.seed);
    const double size = bbox_diagonal(in);
    std::vector<double> iu, iv;
    for (Index i = 0; i < tc.nu; ++i) iu.push_back(0.5 + 1.5 * unit(rng));
    for (Index j = 0; j < tc.nv; ++j) iv.push_back(0.5 + 1.5 * unit(rng));
    for (int degree : {2, 3}) {
      const Grid out = nurbsub_level(make_surface(in, degree, iu, iv));
      std::vector<std::pair<const char*, std::vector<P3>>> peers;
      if (degree == 3) {
        peers.emplace_back("CGAL Catmull-Clark", cgal_catmull_clark(in).points);
#if NURBSUB_PEERS_HAVE_OSD
        peers.emplace_back("OpenSubdiv Catmark", osd_catmull_clark(in).mesh.points);
#endif
      } else {
        peers.emplace_back("CGAL Doo-Sabin", cgal_doo_sabin(in).points);
      }
      for (const auto& [name, pts] : peers) {
        const Match m = match(out, pts, size);
        std::printf("[ peers    ] non-uniform degree %d %2td x %-2td vs %-18s: farthest nurbsub "
                    "point from any peer vertex %.3e * size\n",
                    degree, tc.nu, tc.nv, name, m.max_nearest);
        EXPECT_FALSE(m.bijection && m.max_dev <= kCoordTol) << name;
        EXPECT_GT(m.max_nearest, 1e-3) << name;
      }
      // Non-uniform in one direction only still differs.
      const Grid half = nurbsub_level(make_surface(in, degree, iu, {}));
      const PolyMesh peer = degree == 3 ? cgal_catmull_clark(in) : cgal_doo_sabin(in);
      EXPECT_GT(match(half, peer.points, size).max_nearest, 1e-3) << "degree " << degree;
    }
  }
}

// The matcher itself: a duplicated peer vertex breaks the bijection, a small displacement is
// matched but reported as a deviation above the tolerance, a wrong count is refused.
TEST(PeerSubdivision, MatcherRejectsBadPeers) {
  const Grid in = torus(7, 5, 2);
  const double size = bbox_diagonal(in);
  const Grid out = nurbsub_level(make_surface(in, 3));
  const PolyMesh peer = cgal_catmull_clark(in);
  ASSERT_TRUE(match(out, peer.points, size).bijection);

  std::vector<P3> dup = peer.points;
  dup[5] = dup[17];
  const Match md = match(out, dup, size);
  EXPECT_FALSE(md.bijection);
  EXPECT_FALSE(md.why.empty());

  std::vector<P3> moved = peer.points;
  moved[11][1] += 1e-10 * size;
  const Match mm = match(out, moved, size);
  EXPECT_TRUE(mm.bijection);
  EXPECT_GT(mm.max_dev, kCoordTol);

  std::vector<P3> fewer(peer.points.begin(), peer.points.end() - 1);
  EXPECT_FALSE(match(out, fewer, size).bijection);
}

}  // namespace
}  // namespace nurbsub::test
