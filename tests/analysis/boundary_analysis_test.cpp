// The subdivision matrix of a boundary vertex with k faces under edge-only and edge-and-corner
// (docs/analysis.md, "Boundary vertices"): degree 3 against OpenSubdiv's Far (Catmark with
// VTX_BOUNDARY_EDGE_ONLY / EDGE_AND_CORNER, applied to unit vectors of the same sector mesh) and
// its eigenvalues against that matrix's (Eigen); every odd degree's boundary curve rows against
// the uniform B-spline curve's mask; the spectra's structure at degrees 3, 5, 7.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "nurbsub/analysis/subdivision_matrix.hpp"
#include "nurbsub/analysis/text.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_level.hpp"

#if NURBSUB_ANALYSIS_HAVE_OSD
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#endif

namespace nurbsub {
namespace {

SubdivisionMatrix boundary_matrix(int d, int k, BoundaryRule br = BoundaryRule::edge_only, int rings = 0) {
  return subdivision_matrix(SchemeOptions{.degree = d, .valence = k, .rule = nullptr, .rings = rings, .boundary = br});
}

std::vector<double> sorted_real(const std::vector<std::complex<double>>& v) {
  std::vector<double> r;
  for (const auto& z : v) r.push_back(z.real());
  std::sort(r.begin(), r.end(), std::greater<>());
  return r;
}

// Binomial coefficient as a double (small arguments).
double binom(int n, int r) {
  if (r < 0 || r > n) return 0;
  double c = 1;
  for (int i = 1; i <= r; ++i) c = c * (n - r + i) / i;
  return c;
}

TEST(AnalysisBoundary, SectorMeshAndNeighbourhood) {
  for (int k = 1; k <= 6; ++k) {
    SCOPED_TRACE("k " + std::to_string(k));
    const int M = 4;
    const SectorMesh sm = boundary_sector_mesh(k, M);
    EXPECT_TRUE(sm.boundary);
    EXPECT_EQ(sm.valence, k);
    EXPECT_EQ(sm.topology.face_count(), k * M * M);
    EXPECT_EQ(sm.topology.valence[std::size_t(sm.ev)], k + 1);
    Index h0 = -1;
    for (Index h = 0; h < sm.topology.halfedge_count(); ++h)
      if (sm.topology.from[h] == sm.ev && sm.topology.twin[h] == -1) h0 = h;
    ASSERT_GE(h0, 0);
    for (int R = 1; R <= 3; ++R) {
      const std::vector<Index> nb = boundary_neighbourhood(sm.topology, h0, R);
      EXPECT_EQ(Index(nb.size()), 1 + k * R * (R + 1) + R);
    }
    // Too many rings: the far boundary of the grid is reached.
    EXPECT_THROW(boundary_neighbourhood(sm.topology, h0, M), InputError);
  }
}

// Every row of the boundary curve (x and the points on the two boundary edges) is the uniform
// degree-d B-spline curve's refinement mask (p'_{2i+s} = 2^-d sum_j C(d + 1, 2(i - j) + s +
// (d + 1)/2) p_j, vertex points at even indices; below with t, u the signed positions from x),
// reads no interior point, and the curve block's
// eigenvalues are 1, 1/2, .., 1/2^(2R).
TEST(AnalysisBoundary, CurveRowsAreTheBSplineCurveMask) {
  for (int d : {3, 5, 7})
    for (int k : {1, 2, 3, 5}) {
      SCOPED_TRACE("d " + std::to_string(d) + " k " + std::to_string(k));
      const SubdivisionMatrix m = boundary_matrix(d, k);
      EXPECT_LE(m.outside_weight, 1e-14);
      EXPECT_LE(m.row_sum_error, 1e-14);
      const BoundarySpectrum bs = boundary_spectrum(m);
      EXPECT_LE(bs.curve_coupling, 1e-15);
      const int R = m.rings, c = int(bs.curve_rows.size());
      ASSERT_EQ(c, 2 * R + 1);
      // Along the curve: position t = -R .. R (edge 0's points at -1 .. -R, x at 0, edge k's at
      // 1 .. R); curve_rows lists x, edge 0's (i, 0) for i = 1..R, then edge k's points.
      auto pos = [&](int a) { return a == 0 ? 0 : a <= R ? -a : a - R; };
      const double scale = std::ldexp(1.0, -d);
      for (int a = 0; a < c; ++a)
        for (int b = 0; b < c; ++b) {
          // p'_t = 2^-d sum_u C(d + 1, (d + 1)/2 + t - 2u) p_u (t fine, u coarse, both from x).
          const int t = pos(a), u = pos(b);
          const double w = scale * binom(d + 1, (d + 1) / 2 + t - 2 * u);
          EXPECT_NEAR(m.S(bs.curve_rows[std::size_t(a)], bs.curve_rows[std::size_t(b)]), w, 1e-15)
              << "curve row " << t << ", column " << u;
        }
      const std::vector<double> ev = sorted_real(bs.curve);
      ASSERT_EQ(int(ev.size()), 2 * R + 1);
      for (int i = 0; i <= 2 * R; ++i) EXPECT_NEAR(ev[std::size_t(i)], std::ldexp(1.0, -i), 1e-13);
    }
}

// At a regular boundary vertex (k = 2) the interior block's leading eigenvalue is 1/2 at every
// degree (the function linear across the boundary, zero on it, is reproduced), so 1/2 is double.
TEST(AnalysisBoundary, RegularBoundaryHasADoubleHalf) {
  for (int d : {3, 5, 7}) {
    SCOPED_TRACE("d " + std::to_string(d));
    const BoundarySpectrum bs = boundary_spectrum(boundary_matrix(d, 2));
    EXPECT_NEAR(bs.lambda_interior, 0.5, 1e-13);
    EXPECT_NEAR(std::abs(bs.values[0]), 1.0, 1e-13);
    EXPECT_NEAR(bs.values[1].real(), 0.5, 1e-13);
    EXPECT_NEAR(bs.values[2].real(), 0.5, 1e-13);
    EXPECT_LT(std::abs(bs.values[3]), 0.5 - 1e-6);
  }
}

// "c" or "i": the block an eigenvalue of S comes from (both when both have it).
std::string origin(const BoundarySpectrum& bs, std::complex<double> z) {
  auto has = [&](const std::vector<std::complex<double>>& v) {
    for (const auto& w : v)
      if (std::abs(w - z) < 1e-10) return true;
    return false;
  };
  return std::string(has(bs.curve) ? "c" : "") + (has(bs.interior) ? "i" : "");
}

// The structure at degrees 3, 5, 7 and k = 1..6: 1 is simple (the constant, from the curve
// block) and the curve's 1/2 is an eigenvalue; the spectrum is real; the union of the blocks'
// spectra is the whole matrix's (a solve of S, to 1e-7: where the blocks share an eigenvalue S
// has a Jordan block). Prints the leading values (docs/analysis.md's table).
TEST(AnalysisBoundary, SpectraAtDegrees3To7) {
  for (int d : {3, 5, 7})
    for (int k = 1; k <= 6; ++k) {
      SCOPED_TRACE("d " + std::to_string(d) + " k " + std::to_string(k));
      const SubdivisionMatrix m = boundary_matrix(d, k);
      EXPECT_LE(m.outside_weight, 1e-14);
      EXPECT_LE(m.row_sum_error, 1e-14);
      const BoundarySpectrum bs = boundary_spectrum(m);
      ASSERT_EQ(Index(bs.values.size()), m.size());
      EXPECT_NEAR(bs.values[0].real(), 1.0, 1e-13);
      EXPECT_LT(std::abs(bs.values[1]), 1 - 1e-6);  // 1 is simple
      EXPECT_EQ(origin(bs, 0.5).find('c'), 0u);
      EXPECT_LE(bs.max_imag, 1e-10);
      Eigen::EigenSolver<Eigen::MatrixXd> es(m.S, false);
      std::vector<std::complex<double>> whole(es.eigenvalues().data(), es.eigenvalues().data() + m.size());
      const std::vector<double> a = sorted_real(bs.values), b = sorted_real(whole);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-7);
      const std::vector<double> in = sorted_real(bs.interior);
      std::printf("| %d | %d | %.6f | %s | %.6f (%s) | %.6f (%s) | %.6f (%s) |\n", d, k, bs.lambda_interior,
                  in.size() > 1 ? std::to_string(in[1]).c_str() : "-", bs.values[1].real(),
                  origin(bs, bs.values[1]).c_str(), bs.values[2].real(), origin(bs, bs.values[2]).c_str(),
                  bs.values[3].real(), origin(bs, bs.values[3]).c_str());
    }
}

// The interior block is the interior EV of valence 2k restricted to the functions odd under the
// mirror in the boundary (the walls mirror the knot windows, and the curve rows keep a zero
// boundary zero): its leading eigenvalue is lambda of valence 2k and, for k >= 3, its second is
// lambda of valence k (Fourier block 2 of valence 2k is block 1 of valence k), at every degree;
// the interior analysis (ev_spectrum, another planner on a closed mesh) is the oracle.
TEST(AnalysisBoundary, InteriorBlockIsTheMirroredInteriorEv) {
  for (int d : {3, 5, 7})
    for (int k = 2; k <= 8; ++k) {
      SCOPED_TRACE("d " + std::to_string(d) + " k " + std::to_string(k));
      const BoundarySpectrum bs = boundary_spectrum(boundary_matrix(d, k));
      const auto rule = default_ev_rule(d);
      const double l2k = ev_spectrum(subdivision_matrix(SchemeOptions{.degree = d, .valence = 2 * k, .rule = rule})).lambda;
      EXPECT_NEAR(bs.lambda_interior, l2k, 1e-12);
      if (k >= 3) {
        const double lk = ev_spectrum(subdivision_matrix(SchemeOptions{.degree = d, .valence = k, .rule = rule})).lambda;
        EXPECT_NEAR(sorted_real(bs.interior)[1], lk, 1e-12);
      }
    }
}

// Degree 3, one ring, in closed form (the mirror above, with Catmull-Clark's frequency-theta
// eigenvalues (5 + cos t +- cos(t/2) sqrt(18 + 2 cos t)) / 16): the interior block's
// eigenvalues are those at t = pi j / k, j = 1 .. k - 1, and 1/4 (the face points' alternating
// mode, t = pi).
TEST(AnalysisBoundary, DegreeThreeInteriorClosedForm) {
  for (int k = 1; k <= 12; ++k) {
    SCOPED_TRACE("k " + std::to_string(k));
    const BoundarySpectrum bs = boundary_spectrum(boundary_matrix(3, k));
    std::vector<double> want{0.25};
    for (int j = 1; j < k; ++j) {
      const double t = std::numbers::pi * j / k, c = std::cos(t), r = std::cos(t / 2) * std::sqrt(18 + 2 * c);
      want.push_back((5 + c + r) / 16);
      want.push_back((5 + c - r) / 16);
    }
    std::sort(want.begin(), want.end(), std::greater<>());
    const std::vector<double> got = sorted_real(bs.interior);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-13);
  }
}

// The ordering (degrees 3, 5, 7; Biermann, Levin and Zorin 2000): k = 1: 1/2, then 1/4 twice
// (curve and interior); k = 2: 1/2 twice; k >= 3: lambda_interior > 1/2, and exactly
// ceil(k/2) - 1 eigenvalues lie strictly between 1 and 1/2, all of the interior (its values at
// t = pi j / k < pi / 2, by the mirror), 1/2 being the interior's too at even k (t = pi / 2, the
// regular value). So the curve's 1/2 is second for k = 3, ties with the interior's at k = 4,
// and from k = 5 on the two leading values both belong to the interior (their eigenvectors
// vanish on the boundary).
TEST(AnalysisBoundary, OrderingOfTheSubdominantValues) {
  for (int d : {3, 5, 7})
    for (int k = 1; k <= 10; ++k) {
      SCOPED_TRACE("d " + std::to_string(d) + " k " + std::to_string(k));
      const BoundarySpectrum bs = boundary_spectrum(boundary_matrix(d, k));
      const double l1 = bs.values[1].real(), l2 = bs.values[2].real(), l3 = bs.values[3].real();
      if (k == 1) {
        EXPECT_NEAR(l1, 0.5, 1e-13);
        EXPECT_NEAR(l2, 0.25, 1e-13);
        EXPECT_NEAR(l3, 0.25, 1e-13);
        EXPECT_EQ(origin(bs, l1), "c");
        EXPECT_EQ(origin(bs, l2), "ci");
        continue;
      }
      if (k == 2) {
        EXPECT_NEAR(l1, 0.5, 1e-13);
        EXPECT_NEAR(l2, 0.5, 1e-13);
        EXPECT_LT(l3, 0.5 - 1e-3);
        continue;
      }
      EXPECT_GT(l1, 0.5 + 1e-3);
      EXPECT_EQ(origin(bs, l1), "i");
      int above = 0;
      for (std::size_t i = 1; i < bs.values.size(); ++i)
        if (bs.values[i].real() > 0.5 + 1e-9) {
          ++above;
          EXPECT_EQ(origin(bs, bs.values[i]), "i");
        }
      EXPECT_EQ(above, (k + 1) / 2 - 1);
      EXPECT_NEAR(bs.values[std::size_t(above) + 1].real(), 0.5, 1e-13);
      EXPECT_EQ(origin(bs, 0.5), k % 2 ? "c" : "ci");
    }
}

// Edge-and-corner differs from edge-only only at k = 1, where the vertex is a corner and keeps
// its place.
TEST(AnalysisBoundary, EdgeAndCorner) {
  for (int d : {3, 5, 7})
    for (int k = 1; k <= 4; ++k) {
      SCOPED_TRACE("d " + std::to_string(d) + " k " + std::to_string(k));
      const SubdivisionMatrix a = boundary_matrix(d, k, BoundaryRule::edge_only);
      const SubdivisionMatrix b = boundary_matrix(d, k, BoundaryRule::edge_and_corner);
      EXPECT_LE(b.outside_weight, 1e-14);
      EXPECT_LE(b.row_sum_error, 1e-14);
      if (k > 1) {
        EXPECT_EQ((a.S - b.S).cwiseAbs().maxCoeff(), 0.0);
        continue;
      }
      EXPECT_GT((a.S - b.S).cwiseAbs().maxCoeff(), 1e-3);
      Eigen::RowVectorXd unit = Eigen::RowVectorXd::Zero(b.size());
      unit[0] = 1;
      EXPECT_EQ((b.S.row(0) - unit).cwiseAbs().maxCoeff(), 0.0);
      const BoundarySpectrum bs = boundary_spectrum(b);
      EXPECT_LE(bs.max_imag, 1e-10);
      EXPECT_NEAR(bs.values[0].real(), 1.0, 1e-13);
    }
}

TEST(AnalysisBoundary, Refusals) {
  EXPECT_THROW(boundary_matrix(4, 3), InputError);
  EXPECT_THROW(boundary_matrix(3, 3, BoundaryRule::clamped), InputError);
  EXPECT_THROW(boundary_matrix(3, 0), InputError);
  const SubdivisionMatrix m = boundary_matrix(3, 3);
  EXPECT_THROW(ev_spectrum(m), InputError);
  EXPECT_THROW(fourier_block(m, 0), InputError);
  EXPECT_THROW(limit_stencil(m), InputError);
  EXPECT_THROW(rotation_matrix(m), InputError);
  EXPECT_THROW(boundary_spectrum(subdivision_matrix(SchemeOptions{.degree = 3, .valence = 5, .rule = nullptr})), InputError);
}

TEST(AnalysisBoundary, Text) {
  const SubdivisionMatrix m = boundary_matrix(3, 3);
  const BoundarySpectrum bs = boundary_spectrum(m);
  const std::string j = boundary_analysis_json(m, bs);
  for (const char* key : {"\"faces\": 3", "\"edges\": 4", "\"boundary\": \"edge-only\"", "\"lambda_interior\"",
                          "\"curve_eigenvalues\"", "\"interior_eigenvalues\"", "\"curve_coupling\""})
    EXPECT_NE(j.find(key), std::string::npos) << key;
  EXPECT_NE(boundary_analysis_text(m, bs).find("boundary vertex of 3 faces (4 edges), edge-only"), std::string::npos);
  EXPECT_NE(matrix_market(m).find("boundary vertex of 3 faces"), std::string::npos);
}

#if NURBSUB_ANALYSIS_HAVE_OSD
// A primvar of as many components as the coarse mesh has vertices: refining the unit vectors
// gives each fine vertex its whole row.
struct Row {
  Eigen::VectorXd x;
  void Clear(void* = nullptr) { x.setZero(); }
  void AddWithWeight(const Row& s, double w) { x += w * s.x; }
};

// OpenSubdiv's level-1 matrix of the sector mesh (Catmark, the boundary rule), rows in
// refine_topology's numbering of the fine vertices, over every coarse vertex.
Eigen::MatrixXd osd_level(const SectorMesh& sm, BoundaryRule br) {
  namespace Far = OpenSubdiv::Far;
  namespace Sdc = OpenSubdiv::Sdc;
  const PolyTopology& t = sm.topology;
  const Index V = t.vertex_count, E = t.edge_count, F = t.face_count();
  std::vector<int> counts(std::size_t(F), 4), idx;
  for (Index h = 0; h < t.halfedge_count(); ++h) idx.push_back(int(t.from[h]));
  Far::TopologyDescriptor desc;
  desc.numVertices = int(V);
  desc.numFaces = int(F);
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = idx.data();
  Sdc::Options o;
  o.SetVtxBoundaryInterpolation(br == BoundaryRule::edge_only ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                                              : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, o)));
  if (!refiner) throw std::runtime_error("OpenSubdiv rejected the sector mesh");
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
  std::vector<Row> src(static_cast<std::size_t>(V)), dst(static_cast<std::size_t>(refiner->GetLevel(1).GetNumVertices()));
  for (Index v = 0; v < V; ++v) src[std::size_t(v)].x = Eigen::VectorXd::Unit(V, v);
  for (Row& r : dst) r.x = Eigen::VectorXd::Zero(V);
  const Far::PrimvarRefinerReal<double> primvar(*refiner);
  Row* out = dst.data();
  primvar.Interpolate(1, src.data(), out);
  const Far::TopologyLevel& l0 = refiner->GetLevel(0);
  Eigen::MatrixXd W(V + E + F, V);
  for (Index v = 0; v < V; ++v) W.row(v) = dst[std::size_t(l0.GetVertexChildVertex(int(v)))].x.transpose();
  for (Index e = 0; e < E; ++e) {
    const Index h = t.edge_halfedge[std::size_t(e)];
    const int oe = l0.FindEdge(int(t.from[h]), int(t.to(h)));
    if (oe < 0) throw std::runtime_error("edge not found in OpenSubdiv's level");
    W.row(V + e) = dst[std::size_t(l0.GetEdgeChildVertex(oe))].x.transpose();
  }
  for (Index f = 0; f < F; ++f) W.row(V + E + f) = dst[std::size_t(l0.GetFaceChildVertex(int(f)))].x.transpose();
  return W;
}

// Degree 3: the matrix, entry by entry, is OpenSubdiv's (its rows of the fine neighbourhood
// restricted to the coarse one, which they are invariant on), and its eigenvalues are those of
// OpenSubdiv's matrix (Eigen's dense solver; the oracle for the interior values); the curve's
// are 1, 1/2, 1/4 (and 1/8 twice with two rings).
TEST(AnalysisBoundary, DegreeThreeEqualsOpenSubdiv) {
  for (BoundaryRule br : {BoundaryRule::edge_only, BoundaryRule::edge_and_corner})
    for (int R : {1, 2})
      for (int k = 1; k <= 8; ++k) {
        SCOPED_TRACE(to_string(br) + " R " + std::to_string(R) + " k " + std::to_string(k));
        const int M = R + 4;
        const SectorMesh sm = boundary_sector_mesh(k, M);
        const SchemeOptions opt{.degree = 3, .valence = k, .rule = nullptr, .rings = R, .boundary = br};
        const SubdivisionMatrix m = subdivision_matrix(sm, opt);
        EXPECT_LE(m.outside_weight, 1e-14);
        const Eigen::MatrixXd W = osd_level(sm, br);
        Index h0 = -1;
        for (Index h = 0; h < sm.topology.halfedge_count(); ++h)
          if (sm.topology.from[h] == sm.ev && sm.topology.twin[h] == -1) h0 = h;
        const std::vector<Index> coarse = boundary_neighbourhood(sm.topology, h0, R);
        const std::vector<Index> fine = boundary_neighbourhood(refine_topology(sm.topology), 4 * h0, R);
        Eigen::MatrixXd O(Index(fine.size()), Index(coarse.size()));
        double outside = 0;
        for (std::size_t a = 0; a < fine.size(); ++a) {
          double in = 0;
          for (std::size_t b = 0; b < coarse.size(); ++b) in += O(Index(a), Index(b)) = W(fine[a], coarse[b]);
          outside = std::max(outside, std::abs(1 - in));
        }
        EXPECT_LE(outside, 1e-14);  // OpenSubdiv's rows are invariant on the neighbourhood too
        EXPECT_LE((m.S - O).cwiseAbs().maxCoeff(), 1e-15);
        // Eigenvalues: OpenSubdiv's matrix solved whole (to 1e-7: where the curve's and the
        // interior's blocks share an eigenvalue it has Jordan blocks, which the solver splits by
        // about 1e-8) and block by block (to 1e-12).
        const BoundarySpectrum bs = boundary_spectrum(m);
        {
          Eigen::EigenSolver<Eigen::MatrixXd> es(O, false);
          std::vector<std::complex<double>> osd(es.eigenvalues().data(), es.eigenvalues().data() + O.rows());
          const std::vector<double> a = sorted_real(bs.values), b = sorted_real(osd);
          for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-7);
        }
        {
          SubdivisionMatrix om = m;
          om.S = O;
          const BoundarySpectrum ob = boundary_spectrum(om);
          EXPECT_EQ(ob.curve_coupling, 0.0);
          const std::vector<double> a = sorted_real(bs.values), b = sorted_real(ob.values);
          for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12);
        }
        std::vector<double> curve = sorted_real(bs.curve);
        std::vector<double> want = {1, 0.5, 0.25};
        if (R == 2) want = {1, 0.5, 0.25, 0.125, 0.125};
        if (br == BoundaryRule::edge_and_corner && k == 1) continue;  // a corner: not one curve
        ASSERT_EQ(curve.size(), want.size());
        for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(curve[i], want[i], 1e-14);
      }
}
#endif

}  // namespace
}  // namespace nurbsub
