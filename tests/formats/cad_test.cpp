// STEP and IGES: every kind of model written by nurbsub and read back by OCCT's own readers
// (STEPControl_Reader, IGESControl_Reader, used here directly as the oracle), then by nurbsub's;
// subdivision through STEP against subdivision through JSON; bad files.
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <StepGeom_BSplineCurve.hxx>
#include <StepToGeom.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESGeom_BSplineCurve.hxx>
#include <IGESGeom_BSplineSurface.hxx>
#include <StepGeom_BSplineCurveWithKnots.hxx>
#include <StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve.hxx>
#include <StepGeom_BSplineSurfaceWithKnots.hxx>
#include <StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface.hxx>
#include <StepGeom_CartesianPoint.hxx>
#include <Interface_InterfaceModel.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Pln.hxx>

#include <filesystem>
#include <fstream>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/cad.hpp"
#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "test_util.hpp"

namespace nurbsub {
namespace {

namespace fs = std::filesystem;
using test::bits;

std::string data(const std::string& name) { return std::string(NURBSUB_DATA_DIR) + "/" + name; }

class Cad : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nurbsub-cad-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    return out;
  }
  fs::path dir_;
};

// ---- What the file should hold: the model's data, derived from the model ---------------------

// One direction as a flat (full) knot vector and, for each pole in the file, the model's point
// index. Periodic directions are held unrolled, as OCCT writes periodic B-splines: what
// unwrap_periodic gives, less the leading points whose basis functions vanish on the domain
// when the domain starts at a multiple knot (OCCT's periodic form ends that knot's run at the
// domain's start; see Cad.OcctUnrollsPeriodicLikeThis below).
struct Flat {
  std::vector<double> knots;
  std::vector<Index> source;
};
Flat expected_flat(const Direction& d) {
  if (!d.periodic) {
    Flat f{d.knots(), {}};
    for (Index i = 0; i < d.point_count(); ++i) f.source.push_back(i);
    return f;
  }
  const Unwrapped u = unwrap_periodic(d);
  std::size_t lead = 0;
  while (lead + 1 < std::size_t(d.degree) && u.knots.intervals[std::size_t(d.degree) + lead] == 0) ++lead;
  const std::vector<double> k = u.knots.knots();
  return {std::vector<double>(k.begin() + long(lead), k.end()), std::vector<Index>(u.source.begin() + long(lead), u.source.end())};
}

double coord(const gp_Pnt& p, int k) { return k == 0 ? p.X() : k == 1 ? p.Y() : p.Z(); }

// The multiplicities of a flat knot vector, counted from the values.
std::vector<int> runs(const std::vector<double>& flat) {
  std::vector<int> m;
  for (std::size_t i = 0; i < flat.size(); ++i) {
    if (i == 0 || flat[i] != flat[i - 1])
      m.push_back(1);
    else
      ++m.back();
  }
  return m;
}

// ---- The oracle: OCCT's own readers -----------------------------------------------------------
//
// Two views of what OCCT reads. The data, exactly: the B-spline entity as OCCT's parser
// (STEPControl_Reader, IGESControl_Reader) gives it, with its knots, multiplicities, control
// points, weights and closed/periodic flags. The geometry: OCCT's translation of the file to
// curves and surfaces, evaluated against nurbsub's evaluation of the model. (OCCT's
// translation may change the representation: it splits curves at C0 knots, makes closed STEP
// curves periodic, clamps unclamped IGES curves; so the exact comparison is on the entities.)

// A B-spline as a file holds it, in either format; index 0 is u (or the curve), 1 is v.
struct Held {
  int degree[2] = {0, 0};
  std::vector<double> flat[2];  // full knot vectors
  std::vector<int> mults[2];    // as the file states them (STEP), or counted (IGES)
  Index n[2] = {1, 1};
  std::vector<gp_Pnt> poles;  // (i, j) at i * n[1] + j
  std::vector<double> weights;  // empty: the file says polynomial
  bool closed[2] = {false, false};  // STEP closed flags, IGES periodic flags
};

std::vector<double> expand(const std::vector<double>& knots, const std::vector<int>& mults) {
  std::vector<double> f;
  for (std::size_t i = 0; i < knots.size(); ++i) f.insert(f.end(), std::size_t(mults[i]), knots[i]);
  return f;
}

template <class E>
Held held_step_curve(const E& e) {
  Held h;
  h.degree[0] = e->Degree();
  std::vector<double> k;
  for (int i = 1; i <= e->NbKnots(); ++i) k.push_back(e->KnotsValue(i));
  for (int i = 1; i <= e->NbKnotMultiplicities(); ++i) h.mults[0].push_back(e->KnotMultiplicitiesValue(i));
  h.flat[0] = expand(k, h.mults[0]);
  h.n[0] = e->NbControlPointsList();
  for (int i = 1; i <= e->NbControlPointsList(); ++i) {
    const auto p = e->ControlPointsListValue(i);
    h.poles.emplace_back(p->CoordinatesValue(1), p->NbCoordinates() > 1 ? p->CoordinatesValue(2) : 0.0,
                         p->NbCoordinates() > 2 ? p->CoordinatesValue(3) : 0.0);
  }
  h.closed[0] = e->ClosedCurve() == StepData_LTrue;
  return h;
}

template <class E>
Held held_step_surface(const E& e) {
  Held h;
  h.degree[0] = e->UDegree();
  h.degree[1] = e->VDegree();
  std::vector<double> uk, vk;
  for (int i = 1; i <= e->NbUKnots(); ++i) uk.push_back(e->UKnotsValue(i));
  for (int i = 1; i <= e->NbVKnots(); ++i) vk.push_back(e->VKnotsValue(i));
  for (int i = 1; i <= e->NbUMultiplicities(); ++i) h.mults[0].push_back(e->UMultiplicitiesValue(i));
  for (int i = 1; i <= e->NbVMultiplicities(); ++i) h.mults[1].push_back(e->VMultiplicitiesValue(i));
  h.flat[0] = expand(uk, h.mults[0]);
  h.flat[1] = expand(vk, h.mults[1]);
  h.n[0] = e->NbControlPointsListI();
  h.n[1] = e->NbControlPointsListJ();
  for (int i = 1; i <= h.n[0]; ++i)
    for (int j = 1; j <= h.n[1]; ++j) {
      const auto p = e->ControlPointsListValue(i, j);
      h.poles.emplace_back(p->CoordinatesValue(1), p->CoordinatesValue(2), p->CoordinatesValue(3));
    }
  h.closed[0] = e->UClosed() == StepData_LTrue;
  h.closed[1] = e->VClosed() == StepData_LTrue;
  return h;
}

// The one B-spline curve (or surface) entity of a file nurbsub wrote, as OCCT parsed it.
Held occt_held(const std::string& file, bool surface) {
  std::vector<Held> found;
  if (cad_format_of(file) == CadFormat::step) {
    STEPControl_Reader r;
    EXPECT_EQ(r.ReadFile(file.c_str()), IFSelect_RetDone) << file;
    const Handle(Interface_InterfaceModel) m = r.Model();
    for (int i = 1; i <= m->NbEntities(); ++i) {
      const Handle(Standard_Transient)& e = m->Value(i);
      if (surface) {
        if (auto s = Handle(StepGeom_BSplineSurfaceWithKnots)::DownCast(e); !s.IsNull()) found.push_back(held_step_surface(s));
        if (auto s = Handle(StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface)::DownCast(e); !s.IsNull()) {
          found.push_back(held_step_surface(s));
          for (int a = 1; a <= s->NbWeightsDataI(); ++a)
            for (int b = 1; b <= s->NbWeightsDataJ(); ++b) found.back().weights.push_back(s->WeightsDataValue(a, b));
        }
      } else {
        if (auto c = Handle(StepGeom_BSplineCurveWithKnots)::DownCast(e); !c.IsNull()) found.push_back(held_step_curve(c));
        if (auto c = Handle(StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve)::DownCast(e); !c.IsNull()) {
          found.push_back(held_step_curve(c));
          for (int a = 1; a <= c->NbWeightsData(); ++a) found.back().weights.push_back(c->WeightsDataValue(a));
        }
      }
    }
  } else {
    IGESControl_Reader r;
    EXPECT_EQ(r.ReadFile(file.c_str()), IFSelect_RetDone) << file;
    const Handle(IGESData_IGESModel) m = r.IGESModel();
    for (int i = 1; i <= m->NbEntities(); ++i) {
      if (auto c = Handle(IGESGeom_BSplineCurve)::DownCast(m->Entity(i)); !c.IsNull() && !surface) {
        Held h;
        h.degree[0] = c->Degree();
        for (int k = -c->Degree(); k <= c->UpperIndex() + 1; ++k) h.flat[0].push_back(c->Knot(k));
        h.mults[0] = runs(h.flat[0]);
        h.n[0] = c->NbPoles();
        for (int k = 0; k < c->NbPoles(); ++k) h.poles.push_back(c->Pole(k));
        if (!c->IsPolynomial())
          for (int k = 0; k < c->NbPoles(); ++k) h.weights.push_back(c->Weight(k));
        h.closed[0] = c->IsPeriodic();
        found.push_back(h);
      }
      if (auto s = Handle(IGESGeom_BSplineSurface)::DownCast(m->Entity(i)); !s.IsNull() && surface) {
        Held h;
        h.degree[0] = s->DegreeU();
        h.degree[1] = s->DegreeV();
        for (int k = -s->DegreeU(); k <= s->UpperIndexU() + 1; ++k) h.flat[0].push_back(s->KnotU(k));
        for (int k = -s->DegreeV(); k <= s->UpperIndexV() + 1; ++k) h.flat[1].push_back(s->KnotV(k));
        h.mults[0] = runs(h.flat[0]);
        h.mults[1] = runs(h.flat[1]);
        h.n[0] = s->NbPolesU();
        h.n[1] = s->NbPolesV();
        for (int a = 0; a < h.n[0]; ++a)
          for (int b = 0; b < h.n[1]; ++b) {
            h.poles.push_back(s->Pole(a, b));
            if (!s->IsPolynomial()) h.weights.push_back(s->Weight(a, b));
          }
        h.closed[0] = s->IsPeriodicU();
        h.closed[1] = s->IsPeriodicV();
        found.push_back(h);
      }
    }
  }
  EXPECT_EQ(found.size(), 1u) << file;
  return found.empty() ? Held{} : found.front();
}

void expect_held(const Held& h, int axis, const Direction& d, const std::string& what) {
  const Flat want = expected_flat(d);
  EXPECT_EQ(h.degree[axis], d.degree) << what;
  EXPECT_EQ(h.n[axis], Index(want.source.size())) << what;
  test::expect_bits_equal(h.flat[axis], want.knots, what + " knots");
  EXPECT_EQ(h.mults[axis], runs(want.knots)) << what << " multiplicities";
  if (d.periodic) {
    EXPECT_TRUE(h.closed[axis]) << what << ": a periodic direction is flagged closed/periodic";
  }
}

void expect_file_holds(const Curve& model, const Held& h, const std::string& what) {
  expect_held(h, 0, model.knots, what);
  const Flat f = expected_flat(model.knots);
  ASSERT_EQ(h.poles.size(), f.source.size()) << what;
  EXPECT_EQ(h.weights.empty(), !model.rational()) << what;
  for (std::size_t i = 0; i < f.source.size(); ++i) {
    const Index p = f.source[i];
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(bits(coord(h.poles[i], k)), bits(k < model.points.dim ? model.points.point(p)[k] : 0.0))
          << what << " pole " << i << "." << k;
    if (model.rational() && h.weights.size() == f.source.size()) {
      EXPECT_EQ(bits(h.weights[i]), bits(model.weights[std::size_t(p)])) << what << " weight " << i;
    }
  }
}

void expect_file_holds(const Surface& model, const Held& h, const std::string& what) {
  expect_held(h, 0, model.u, what + " u");
  expect_held(h, 1, model.v, what + " v");
  const Flat fu = expected_flat(model.u), fv = expected_flat(model.v);
  ASSERT_EQ(h.poles.size(), fu.source.size() * fv.source.size()) << what;
  EXPECT_EQ(h.weights.empty(), !model.rational()) << what;
  for (std::size_t i = 0; i < fu.source.size(); ++i)
    for (std::size_t j = 0; j < fv.source.size(); ++j) {
      const Index pi = fu.source[i], pj = fv.source[j];
      const std::size_t at = i * fv.source.size() + j;
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(bits(coord(h.poles[at], k)), bits(model.points.point(pi, pj)[k])) << what << " pole " << i << "," << j;
      if (model.rational() && h.weights.size() == h.poles.size()) {
        ASSERT_EQ(bits(h.weights[at]), bits(model.weights[std::size_t(pi * model.points.nv + pj)])) << what;
      }
    }
}

// OCCT's translation of the file to geometry.
TopoDS_Shape occt_shape(const std::string& file) {
  if (cad_format_of(file) == CadFormat::step) {
    STEPControl_Reader r;
    EXPECT_EQ(r.ReadFile(file.c_str()), IFSelect_RetDone) << file;
    r.TransferRoots();
    return r.OneShape();
  }
  // Without this OCCT's IGES reader splits B-splines at C0 knots into C1 pieces.
  Interface_Static::SetIVal("read.iges.bspline.continuity", 0);
  IGESControl_Reader r;
  EXPECT_EQ(r.ReadFile(file.c_str()), IFSelect_RetDone) << file;
  r.TransferRoots();
  return r.OneShape();
}

Handle(Geom_Curve) occt_curve(const std::string& file) {
  if (cad_format_of(file) == CadFormat::step) {
    // OCCT's STEP reader splits a curve at C0 knots into C1 edges, with no option to keep it
    // whole; its geometry translator (StepToGeom) on the parsed entity gives the one curve.
    STEPControl_Reader r;
    EXPECT_EQ(r.ReadFile(file.c_str()), IFSelect_RetDone) << file;
    for (int i = 1; i <= r.Model()->NbEntities(); ++i)
      if (auto e = Handle(StepGeom_BSplineCurve)::DownCast(r.Model()->Value(i)); !e.IsNull())
        return StepToGeom::MakeBSplineCurve(e);
    return {};
  }
  int edges = 0;
  Handle(Geom_Curve) found;
  for (TopExp_Explorer ex(occt_shape(file), TopAbs_EDGE); ex.More(); ex.Next(), ++edges) {
    double a, b;
    found = BRep_Tool::Curve(TopoDS::Edge(ex.Current()), a, b);
  }
  EXPECT_EQ(edges, 1) << file;
  return found;
}

Handle(Geom_Surface) occt_surface(const std::string& file) {
  int faces = 0;
  Handle(Geom_Surface) found;
  for (TopExp_Explorer ex(occt_shape(file), TopAbs_FACE); ex.More(); ex.Next(), ++faces)
    found = BRep_Tool::Surface(TopoDS::Face(ex.Current()));
  EXPECT_EQ(faces, 1) << file;
  return found;
}

void expect_same_geometry(const Curve& model, const Handle(Geom_Curve)& occt, const std::string& what) {
  ASSERT_FALSE(occt.IsNull()) << what;
  const auto [a, b] = domain(model.knots);
  double size = 0;
  for (double x : model.points.coords) size = std::max(size, std::abs(x));
  for (int s = 0; s <= 16; ++s) {
    const double t = a + (b - a) * s / 16.0;
    const std::vector<double> p = evaluate(model, t);
    const gp_Pnt q = occt->Value(t);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(coord(q, k), k < model.points.dim ? p[std::size_t(k)] : 0.0, 1e-13 * size) << what << " t=" << t;
  }
}

void expect_same_geometry(const Surface& model, const Handle(Geom_Surface)& occt, const std::string& what) {
  ASSERT_FALSE(occt.IsNull()) << what;
  const auto [ua, ub] = domain(model.u);
  const auto [va, vb] = domain(model.v);
  double size = 0;
  for (double x : model.points.coords) size = std::max(size, std::abs(x));
  for (int s = 0; s <= 6; ++s)
    for (int r = 0; r <= 6; ++r) {
      const double u = ua + (ub - ua) * s / 6.0, v = va + (vb - va) * r / 6.0;
      const std::vector<double> p = test::evaluate_surface(model, u, v);
      const gp_Pnt q = occt->Value(u, v);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(coord(q, k), p[std::size_t(k)], 1e-13 * size) << what << " at " << u << "," << v;
    }
}

// ---- The models: every kind -----------------------------------------------------------------

struct Case {
  std::string name;
  Model model;
  bool dyadic;  // knot intervals are exact binary fractions, so knots -> intervals is exact
};

Direction periodic(int degree, std::vector<double> h) { return Direction::periodic_from_intervals(degree, std::move(h)); }

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"clamped_cubic_2d", load_json_model(data("curve-cubic-nonuniform.json")), false});
  out.push_back({"periodic_quadratic_2d", load_json_model(data("curve-periodic-quadratic.json")), true});
  out.push_back({"rational_circle_2d", load_json_model(data("curve-rational-circle.json")), true});
  out.push_back({"surface_small", load_json_model(data("surface-small.json")), false});
  std::mt19937_64 rng(14);
  out.push_back({"open_unclamped_quartic", test::random_curve(rng, 4, 9, 3, false, false, false), false});
  out.push_back({"clamped_rational_quintic", test::random_curve(rng, 5, 11, 3, false, true, true), false});
  {
    Curve c = test::random_curve(rng, 3, 7, 3, true, false, true);  // periodic cubic, rational
    c.knots = periodic(3, {1, 0.5, 2, 0.25, 1, 1.5, 0.75});
    out.push_back({"periodic_rational_cubic", c, true});
  }
  out.push_back({"periodic_random_quartic", test::random_curve(rng, 4, 8, 3, true, false, false), false});
  {
    Curve c = test::random_curve(rng, 3, 8, 3, false, true, false);
    c.knots = Direction::open_from_knots(3, std::vector<double>{0, 0, 0, 0, 1, 1, 1, 2, 3, 3, 3, 3});  // interior knot of multiplicity 3
    out.push_back({"interior_multiplicity", c, true});
  }
  {
    // A periodic direction with a double knot at parameter 0: OCCT's periodic form cannot start
    // there, so the writer gives the period unrolled.
    Curve c = test::random_curve(rng, 3, 6, 3, true, false, false);
    c.knots = periodic(3, {0, 1, 2, 1, 0.5, 1});
    out.push_back({"periodic_double_knot_at_0", c, true});
  }
  out.push_back({"surface_rational_random", test::random_surface(rng, 3, 6, false, 2, 5, false, true, true), false});
  out.push_back({"surface_unclamped", test::random_surface(rng, 2, 5, false, 3, 6, false, false, false), false});
  {
    Surface s = test::random_surface(rng, 3, 7, false, 2, 6, true, true, true);
    s.v = periodic(2, {1, 0.5, 1.5, 1, 2, 0.75});
    out.push_back({"surface_periodic_v_rational", s, false});
  }
  {
    Surface s = test::random_surface(rng, 3, 6, true, 3, 7, true, false, false);
    s.u = periodic(3, {1, 2, 1, 0.5, 1, 1});
    s.v = periodic(3, {0.5, 0.5, 1, 2, 1, 1, 0.25});
    out.push_back({"surface_periodic_both", s, true});
  }
  return out;
}

TEST(CadBuild, HasOcct) { EXPECT_TRUE(cad_available()); }

// The convention expected_flat relies on, shown by OCCT itself: a periodic cubic whose first
// knot is double, unrolled by SetNotPeriodic, has the run 0, 0 end at flat index 3 (the degree).
TEST(CadBuild, OcctUnrollsPeriodicLikeThis) {
  TColgp_Array1OfPnt p(1, 6);
  for (int i = 1; i <= 6; ++i) p(i) = gp_Pnt(i, 0, 0);
  const double ks[] = {0, 1, 3, 4, 4.5, 5.5};
  const int ms[] = {2, 1, 1, 1, 1, 2};
  TColStd_Array1OfReal k(1, 6);
  TColStd_Array1OfInteger m(1, 6);
  for (int i = 0; i < 6; ++i) k(i + 1) = ks[i], m(i + 1) = ms[i];
  Handle(Geom_BSplineCurve) c = new Geom_BSplineCurve(p, k, m, 3, Standard_True);
  c->SetNotPeriodic();
  TColStd_Array1OfReal flat(1, c->NbPoles() + 4);
  c->KnotSequence(flat);
  EXPECT_EQ(std::vector<double>(flat.begin(), flat.end()),
            (std::vector<double>{-1.5, -1, 0, 0, 1, 3, 4, 4.5, 5.5, 5.5, 6.5, 8.5}));
  // The same curve in nurbsub's terms (odd degree: interval i on the edge from point i) gives
  // these knots with one more in front, and one more point.
  const Direction d = Direction::periodic_from_intervals(3, {0, 1, 2, 1, 0.5, 1});
  const std::vector<double> ours = unwrap_periodic(d).knots.knots();
  EXPECT_EQ(std::vector<double>(ours.begin() + 1, ours.end()), std::vector<double>(flat.begin(), flat.end()));
  EXPECT_EQ(expected_flat(d).knots, std::vector<double>(flat.begin(), flat.end()));
}

TEST_F(Cad, EveryModelReadBackByOcctExactly) {
  for (const Case& c : cases())
    for (const char* ext : {".step", ".stp", ".iges", ".igs"}) {
      const std::string file = path(c.name + ext);
      ASSERT_NO_THROW(write_cad_model(file, c.model)) << file;
      if (const Curve* curve = std::get_if<Curve>(&c.model)) {
        expect_file_holds(*curve, occt_held(file, false), file);
        expect_same_geometry(*curve, occt_curve(file), file);
      } else {
        expect_file_holds(std::get<Surface>(c.model), occt_held(file, true), file);
        expect_same_geometry(std::get<Surface>(c.model), occt_surface(file), file);
      }
    }
}

TEST_F(Cad, StepReals17SignificantDigitsAndSchema) {
  write_cad_model(path("c.step"), load_json_model(data("surface-small.json")));
  const std::string text = read_file(path("c.step"));
  EXPECT_NE(text.find("AUTOMOTIVE_DESIGN"), std::string::npos);  // AP214
  EXPECT_NE(text.find("B_SPLINE_SURFACE_WITH_KNOTS"), std::string::npos);
  // 0.4 as 17 significant digits: 4.0000000000000002E-01.
  EXPECT_NE(text.find("4.0000000000000002E-01"), std::string::npos);
}

// Points padded to 3D on output come back 3D: compare against the padded model.
Model padded(const Model& m) {
  if (dimension(m) == 3) return m;
  if (const Curve* c = std::get_if<Curve>(&m)) {
    Curve p = *c;
    p.points = PointArray(c->points.count, 3);
    for (Index i = 0; i < c->points.count; ++i)
      for (int k = 0; k < c->points.dim; ++k) p.points.point(i)[k] = c->points.point(i)[k];
    return p;
  }
  return m;
}

void expect_close_knots(const Direction& got, const Direction& want, bool exact, const std::string& what) {
  EXPECT_EQ(got.degree, want.degree) << what;
  EXPECT_EQ(got.periodic, want.periodic) << what;
  ASSERT_EQ(got.intervals.size(), want.intervals.size()) << what;
  if (exact && !want.periodic) {
    EXPECT_EQ(bits(got.origin), bits(want.origin)) << what;
  }
  double scale = 0;
  for (double h : want.intervals) scale += h;
  for (std::size_t i = 0; i < got.intervals.size(); ++i) {
    if (exact) {
      EXPECT_EQ(bits(got.intervals[i]), bits(want.intervals[i])) << what << " interval " << i;
    } else {
      EXPECT_NEAR(got.intervals[i], want.intervals[i], 1e-14 * scale) << what << " interval " << i;
    }
  }
}

TEST_F(Cad, EveryModelReadBackByNurbsub) {
  for (const Case& c : cases())
    for (const char* ext : {".step", ".iges"}) {
      const std::string file = path(c.name + ext);
      write_cad_model(file, c.model);
      Model back;
      ASSERT_NO_THROW(back = read_cad_model(file)) << file;
      const Model want = padded(c.model);
      ASSERT_EQ(back.index(), want.index()) << file;
      if (const Curve* w = std::get_if<Curve>(&want)) {
        const Curve& b = std::get<Curve>(back);
        // The double knot at parameter 0 is written unrolled, without OCCT's periodic form:
        // STEP still flags it closed and IGES periodic, so it comes back periodic all the same.
        expect_close_knots(b.knots, w->knots, c.dyadic, file);
        test::expect_bits_equal(b.points.coords, w->points.coords, file + " points");
        test::expect_bits_equal(b.weights, w->weights, file + " weights");
      } else {
        const Surface& b = std::get<Surface>(back);
        const Surface& ws = std::get<Surface>(want);
        expect_close_knots(b.u, ws.u, c.dyadic, file + " u");
        expect_close_knots(b.v, ws.v, c.dyadic, file + " v");
        test::expect_bits_equal(b.points.coords, ws.points.coords, file + " points");
        test::expect_bits_equal(b.weights, ws.weights, file + " weights");
      }
    }
}

TEST_F(Cad, SubdividedThroughStepEqualsThroughJson) {
  const Model json = load_json_model(data("surface-small.json"));
  write_cad_model(path("s.step"), json);
  const Model step = read_cad_model(path("s.step"));
  SubdivideOptions opt;
  opt.levels = 3;
  const Surface a = subdivide(std::get<Surface>(json), opt);
  const Surface b = subdivide(std::get<Surface>(step), opt);
  test::expect_identical(b, a);
}

TEST_F(Cad, ListsEntities) {
  write_cad_model(path("s.step"), load_json_model(data("surface-small.json")));
  const std::vector<CadEntity> list = list_cad_entities(path("s.step"));
  int surfaces = 0;
  for (const CadEntity& e : list) {
    EXPECT_EQ(e.label.front(), '#');
    EXPECT_FALSE(e.detail.empty());
    if (e.surface && e.supported) {
      ++surfaces;
      EXPECT_EQ(e.type, "B_SPLINE_SURFACE_WITH_KNOTS");
      EXPECT_NE(e.detail.find("surface: u degree 3"), std::string::npos) << e.detail;
      // The listed index reads that entity.
      EXPECT_TRUE(is_surface(read_cad_model(path("s.step"), e.index)));
    }
  }
  EXPECT_EQ(surfaces, 1);
  write_cad_model(path("c.igs"), load_json_model(data("curve-rational-circle.json")));
  const auto iges = list_cad_entities(path("c.igs"));
  ASSERT_EQ(iges.size(), 1u);
  EXPECT_EQ(iges[0].label, "DE 1");
  EXPECT_EQ(iges[0].type, "IGES 126 (B-spline curve)");
  EXPECT_TRUE(iges[0].supported);
}

// A file OCCT writes with a plane and two B-spline faces.
std::string foreign_step(const std::string& file) {
  BRep_Builder b;
  TopoDS_Compound all;
  b.MakeCompound(all);
  b.Add(all, BRepBuilderAPI_MakeFace(gp_Pln(gp::XOY()), -1, 1, -1, 1).Face());
  for (int k = 0; k < 2; ++k) {
    TColgp_Array2OfPnt poles(1, 2, 1, 2);
    for (int i = 1; i <= 2; ++i)
      for (int j = 1; j <= 2; ++j) poles(i, j) = gp_Pnt(i + 3 * k, j, i * j);
    TColStd_Array1OfReal knots(1, 2);
    knots(1) = 0, knots(2) = 1;
    TColStd_Array1OfInteger mults(1, 2);
    mults(1) = 2, mults(2) = 2;
    Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 1, 1);
    b.Add(all, BRepBuilderAPI_MakeFace(s, 1e-7).Face());
  }
  STEPControl_Writer w;
  w.Transfer(all, STEPControl_AsIs);
  w.Write(file.c_str());
  return file;
}

TEST_F(Cad, OtherGeometryListedAndRefused) {
  const std::string file = foreign_step(path("mixed.step"));
  const auto list = list_cad_entities(file);
  int plane = 0, bsplines = 0;
  for (const CadEntity& e : list) {
    if (e.type == "PLANE") {
      plane = e.index;
      EXPECT_TRUE(e.surface);
      EXPECT_FALSE(e.supported);
      EXPECT_NE(e.detail.find("not a B-spline surface"), std::string::npos) << e.detail;
    }
    if (e.supported && e.surface) ++bsplines;
  }
  ASSERT_GT(plane, 0);
  EXPECT_EQ(bsplines, 2);
  try {
    read_cad_model(file, plane);
    FAIL() << "a plane was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("entity " + std::to_string(plane)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PLANE"), std::string::npos) << e.what();
  }
  // Two B-spline surfaces: the choice is the user's.
  try {
    read_cad_model(file);
    FAIL() << "no entity chosen, yet read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 B-spline surfaces"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--entity"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_cad_model(file, int(list.size()) + 1), InputError);
}

std::string contents_of(const std::string& file) { return read_file(file); }

void expect_input_error(const std::string& file, const std::vector<std::string>& parts) {
  try {
    list_cad_entities(file);
    FAIL() << file << " was read";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(file + ": ", 0), 0u) << m;  // names the file first
    for (const std::string& p : parts) EXPECT_NE(m.find(p), std::string::npos) << m << " lacks " << p;
  }
  EXPECT_THROW(read_cad_model(file), InputError);
}

TEST_F(Cad, MalformedAndTruncatedStepAreLocated) {
  write_cad_model(path("good.step"), load_json_model(data("surface-small.json")));
  const std::string good = contents_of(path("good.step"));
  const auto put = [&](const std::string& name, const std::string& text) {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  };
  const auto before = files().size();
  expect_input_error(put("truncated.step", good.substr(0, good.size() / 2)), {"Line "});
  std::string syntax = good;
  syntax.replace(syntax.find("CARTESIAN_POINT('',("), 20, "CARTESIAN_POINT('',((");
  expect_input_error(put("syntax.step", syntax), {"Line "});
  std::string dangling = good;
  // The surface's first control point reference, made to point nowhere.
  const auto at = dangling.find("(#", dangling.find("B_SPLINE_SURFACE_WITH_KNOTS"));
  ASSERT_NE(at, std::string::npos);
  dangling.replace(at + 1, dangling.find(',', at) - at - 1, "#9999");
  expect_input_error(put("dangling.step", dangling), {"#9999"});
  // Knot data that parses but does not add up: multiplicities that do not match the points.
  std::string counts = good;
  const auto m = counts.find("(4,1,4)");
  ASSERT_NE(m, std::string::npos);
  counts.replace(m, 7, "(4,2,4)");
  try {
    read_cad_model(put("counts.step", counts));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("B_SPLINE_SURFACE_WITH_KNOTS"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("multiplicities add up"), std::string::npos) << e.what();
  }
  expect_input_error(put("empty.step", ""), {});
  expect_input_error(put("garbage.step", std::string("\x01\x02\xff garbage\n", 13)), {});
  // Reading wrote nothing: only the inputs are here.
  EXPECT_EQ(files().size(), before + 6);
}

TEST_F(Cad, TruncatedIgesIsAnInputError) {
  write_cad_model(path("good.igs"), load_json_model(data("surface-small.json")));
  const std::string good = contents_of(path("good.igs"));
  std::ofstream(path("cut.igs"), std::ios::binary) << good.substr(0, good.size() / 3);
  EXPECT_THROW(read_cad_model(path("cut.igs")), InputError);
}

TEST_F(Cad, MissingFileIsAnIoError) { EXPECT_THROW(read_cad_model(path("none.step")), IoError); }

TEST_F(Cad, WhatCannotBeWrittenLeavesNoFile) {
  Curve four = std::get<Curve>(load_json_model(data("curve-cubic-nonuniform.json")));
  four.points = PointArray(four.points.count, 4);
  EXPECT_THROW(write_cad_model(path("four.step"), four), InputError);
  Curve multiple = std::get<Curve>(load_json_model(data("curve-cubic-nonuniform.json")));
  multiple.knots = Direction::open_from_knots(3, std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2});  // 4 inside
  EXPECT_THROW(write_cad_model(path("multiple.igs"), multiple), InputError);
  EXPECT_THROW(write_cad_model(path("x.stl"), multiple), UsageError);
  EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace nurbsub
