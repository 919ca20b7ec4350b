// STEP and IGES through OCCT's data exchange: the only translation unit that includes OCCT.
//
// Writing: the model becomes a Geom_BSplineCurve (as an edge) or a Geom_BSplineSurface (as a
// face), OCCT's translators make the file's entities, and OCCT's own file writers print them
// into memory with reals at 17 significant digits (OCCT's default is 12 for STEP and 9 for
// IGES, which loses bits); the text goes through the project's atomic writer.
//
// Reading: OCCT parses the file into its entity model (StepGeom_* / IGESGeom_* objects), and the
// B-spline entities' data (degree, control points, knots with multiplicities, weights, closed and
// periodic flags) is read from those objects as written in the file: no translation to shapes,
// so no unit scaling, healing or reparametrisation comes in between.
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESData_IGESWriter.hxx>
#include <IGESData_Protocol.hxx>
#include <IGESGeom_BSplineCurve.hxx>
#include <IGESGeom_BSplineSurface.hxx>
#include <IGESSelect_WorkLibrary.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Precision.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <StepGeom_BSplineCurve.hxx>
#include <StepGeom_BSplineCurveWithKnots.hxx>
#include <StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve.hxx>
#include <StepGeom_BSplineSurface.hxx>
#include <StepGeom_BSplineSurfaceWithKnots.hxx>
#include <StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface.hxx>
#include <StepGeom_CartesianPoint.hxx>
#include <StepGeom_Curve.hxx>
#include <StepGeom_HArray1OfCartesianPoint.hxx>
#include <StepGeom_HArray2OfCartesianPoint.hxx>
#include <StepGeom_Surface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColStd_HArray1OfInteger.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TColgp_HArray1OfXYZ.hxx>
#include <TColgp_HArray2OfXYZ.hxx>
#include <TColStd_HArray2OfReal.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <XSControl_WorkSession.hxx>

#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <csignal>
#include <cstring>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>
#include <string_view>

#include "cad_common.hpp"
#include "lsan_suppressions.hpp"
#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/cad.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"

namespace nurbsub {

namespace {

// ---------------------------------------------------------------------------------------------
// OCCT's console output

// OCCT reports through its default messenger, which prints to the console (transfer statistics,
// parser errors). The CLI owns the console, so the console printers are replaced, once, by one
// that keeps the failure messages of the current call: parser errors are reported from them.
class FailCollector : public Message_Printer {
 public:
  std::vector<std::string> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    out.swap(fails_);
    return out;
  }

 protected:
  void send(const TCollection_AsciiString& text, const Message_Gravity gravity) const override {
    if (gravity < Message_Fail) return;
    std::string s = text.ToCString();
    // "**** ERR StepFile : Undefined Parsing: Line 35: ... ****" -> "Undefined Parsing: Line 35: ..."
    const auto strip = [](std::string t) {
      const char* junk = " *\r\n\t";
      t.erase(0, t.find_first_not_of(junk));
      const auto last = t.find_last_not_of(junk);
      t.erase(last == std::string::npos ? 0 : last + 1);
      return t;
    };
    s = strip(s);
    if (s.rfind("ERR ", 0) == 0) {
      const auto colon = s.find(" : ");
      if (colon != std::string::npos) s = s.substr(colon + 3);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!s.empty() && fails_.size() < 20) fails_.push_back(strip(s));
  }

 private:
  mutable std::mutex mutex_;
  mutable std::vector<std::string> fails_;
};

FailCollector& collector() {
  static Handle(FailCollector) printer;
  static std::once_flag once;
  std::call_once(once, [] {
    keep_lsan_suppressions();
    const Handle(Message_Messenger)& m = Message::DefaultMessenger();
    Message_SequenceOfPrinters printers = m->Printers();
    for (Message_SequenceOfPrinters::Iterator it(printers); it.More(); it.Next()) m->RemovePrinter(it.Value());
    printer = new FailCollector;
    m->AddPrinter(printer);
  });
  return *printer;
}

std::string format_name(CadFormat f) { return f == CadFormat::step ? "STEP" : "IGES"; }

CadFormat format_of(const std::string& path) {
  auto f = cad_format_of(path);
  if (!f) throw UsageError(path + ": not a STEP (.step, .stp) or IGES (.iges, .igs) file name");
  return *f;
}

// ---------------------------------------------------------------------------------------------
// Writing

// OCCT arrays are 1-based.
struct OcctDirection {
  std::vector<double> knots;  // distinct values
  std::vector<int> mults;
  bool periodic = false;     // the model's direction is periodic (the data is one period unrolled)
  std::vector<Index> poles;  // for each OCCT pole, the model point it is
};

// Distinct knots and multiplicities of `full` (a full knot vector whose interval c is
// intervals[c]), from knot `first` to knot `last` inclusive. Equal knots are told by a zero
// interval, not by comparing values, so that intervals below a knot's ulp are caught.
void group_knots(const std::vector<double>& full, const std::vector<double>& intervals, Index first,
                 Index last, OcctDirection& out, const std::string& what) {
  out.knots.push_back(full[std::size_t(first)]);
  out.mults.push_back(1);
  for (Index c = first; c < last; ++c) {
    if (intervals[std::size_t(c)] == 0) {
      ++out.mults.back();
      continue;
    }
    const double k = full[std::size_t(c + 1)];
    if (!(k > out.knots.back()))
      throw InputError(what + ": knot interval " + std::to_string(c) + " (" + std::to_string(intervals[std::size_t(c)]) +
                       ") is too small to give distinct knots, which STEP and IGES need");
    out.knots.push_back(k);
    out.mults.push_back(1);
  }
}

OcctDirection open_direction(const Direction& dir, const std::vector<Index>& source, const std::string& what) {
  OcctDirection o;
  const std::vector<double> full = dir.knots();
  group_knots(full, dir.intervals, 0, Index(full.size()) - 1, o, what);
  o.poles = source;
  return o;
}

// Whether OCCT, given the periodic B-spline with the distinct knots `knots`, multiplicities
// `mults` (first = last) and the poles `poles` (model point indices), unrolls it (SetNotPeriodic,
// as its STEP and IGES writers do) into exactly the flat knots `flat` and the poles `unrolled`.
// The poles are probed as markers: pole k at x = its model index.
bool occt_unrolls_to(int degree, const std::vector<double>& knots, const std::vector<int>& mults,
                     const std::vector<Index>& poles, const std::vector<double>& flat,
                     const std::vector<Index>& unrolled) {
  try {
    TColgp_Array1OfPnt p(1, int(poles.size()));
    for (std::size_t i = 0; i < poles.size(); ++i) p(int(i + 1)) = gp_Pnt(double(poles[i]), 0, 0);
    TColStd_Array1OfReal k(1, int(knots.size()));
    TColStd_Array1OfInteger m(1, int(knots.size()));
    for (std::size_t i = 0; i < knots.size(); ++i) {
      k(int(i + 1)) = knots[i];
      m(int(i + 1)) = mults[i];
    }
    Handle(Geom_BSplineCurve) probe = new Geom_BSplineCurve(p, k, m, degree, Standard_True);
    probe->SetNotPeriodic();
    if (probe->NbPoles() != int(unrolled.size())) return false;
    for (int j = 1; j <= probe->NbPoles(); ++j)
      if (probe->Pole(j).X() != double(unrolled[std::size_t(j - 1)])) return false;
    TColStd_Array1OfReal f(1, probe->NbPoles() + degree + 1);
    probe->KnotSequence(f);
    if (f.Length() != int(flat.size())) return false;
    for (int j = 1; j <= f.Length(); ++j)
      if (f(j) != flat[std::size_t(j - 1)]) return false;
    return true;
  } catch (const Standard_Failure&) {
    return false;
  }
}

// A periodic direction as OCCT writes a periodic B-spline: one period unrolled, as an open
// direction. unwrap_periodic gives n + d points over knots t_0 .. t_{n+2d} with the domain
// starting at t_d; OCCT's unrolled form leaves out the first `lead` of them when t_d is a
// multiple knot continuing after d (t_d = t_{d+1} = ...), whose basis functions vanish on the
// domain: its run of equal knots ends at index d. Writing that form directly (rather than
// OCCT's periodic objects, whose unrolling rounds rational surface poles) gives exactly the file
// OCCT writes, so OCCT's readers, which roll such data up again, read what was meant. The
// convention is checked against OCCT itself; should it differ, the plain unrolled data (the
// same curve) is written.
OcctDirection occt_direction(const Direction& dir, const std::string& what) {
  if (!dir.periodic) {
    std::vector<Index> identity(std::size_t(dir.point_count()));
    std::iota(identity.begin(), identity.end(), Index(0));
    return open_direction(dir, identity, what);
  }
  const Unwrapped u = unwrap_periodic(dir);
  const Index d = dir.degree, n = dir.point_count();
  const std::vector<double> full = u.knots.knots();
  Index lead = 0;
  while (lead < d - 1 && u.knots.intervals[std::size_t(d + lead)] == 0) ++lead;
  Direction trimmed = u.knots;
  trimmed.intervals.erase(trimmed.intervals.begin(), trimmed.intervals.begin() + lead);
  trimmed.origin = full[std::size_t(lead)];
  std::vector<Index> source(u.source.begin() + lead, u.source.end());

  // OCCT's periodic form of the same data: the distinct knots of the period from t_d, the
  // first's multiplicity being its whole run (repeated as the last's), poles from the trimmed start.
  OcctDirection periodic;
  group_knots(full, u.knots.intervals, d + lead, n + d + lead, periodic, what);
  Index run = 1;  // t_{d+lead} and the equal knots before it
  for (Index c = d + lead - 1; c >= 0 && u.knots.intervals[std::size_t(c)] == 0; --c) ++run;
  periodic.mults.front() = int(run);
  periodic.mults.back() = periodic.mults.front();
  std::vector<Index> ring(source.begin(), source.begin() + n);
  std::vector<double> flat(full.begin() + lead, full.end());
  OcctDirection o = occt_unrolls_to(int(d), periodic.knots, periodic.mults, ring, flat, source)
                        ? open_direction(trimmed, source, what)
                        : open_direction(u.knots, u.source, what);
  o.periodic = true;
  return o;
}

TColStd_Array1OfReal knot_array(const OcctDirection& o) {
  TColStd_Array1OfReal a(1, int(o.knots.size()));
  for (std::size_t i = 0; i < o.knots.size(); ++i) a(int(i + 1)) = o.knots[i];
  return a;
}
TColStd_Array1OfInteger mult_array(const OcctDirection& o) {
  TColStd_Array1OfInteger a(1, int(o.mults.size()));
  for (std::size_t i = 0; i < o.mults.size(); ++i) a(int(i + 1)) = o.mults[i];
  return a;
}

gp_Pnt point3(const double* p, int dim) {
  return gp_Pnt(p[0], dim > 1 ? p[1] : 0.0, dim > 2 ? p[2] : 0.0);
}

TopoDS_Shape curve_shape(const Curve& c, const std::string& what, Handle(Geom_BSplineCurve)& geom) {
  const OcctDirection o = occt_direction(c.knots, what + ": knots");
  TColgp_Array1OfPnt poles(1, int(o.poles.size()));
  TColStd_Array1OfReal weights(1, int(o.poles.size()));
  for (std::size_t i = 0; i < o.poles.size(); ++i) {
    const Index p = o.poles[i];
    poles(int(i + 1)) = point3(c.points.point(p), c.points.dim);
    weights(int(i + 1)) = c.rational() ? c.weights[std::size_t(p)] : 1.0;
  }
  const auto knots = knot_array(o);
  const auto mults = mult_array(o);
  geom = c.rational() ? new Geom_BSplineCurve(poles, weights, knots, mults, c.knots.degree)
                      : new Geom_BSplineCurve(poles, knots, mults, c.knots.degree);
  BRepBuilderAPI_MakeEdge edge(geom);
  if (!edge.IsDone()) throw InputError(what + ": OCCT cannot make an edge of this curve");
  return edge.Edge();
}

Handle(Geom_BSplineSurface) surface_geom(const Surface& s, const std::string& what) {
  const OcctDirection ou = occt_direction(s.u, what + ": u knots");
  const OcctDirection ov = occt_direction(s.v, what + ": v knots");
  const int nu = int(ou.poles.size()), nv = int(ov.poles.size());
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  TColStd_Array2OfReal weights(1, nu, 1, nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const Index pi = ou.poles[std::size_t(i)], pj = ov.poles[std::size_t(j)];
      poles(i + 1, j + 1) = point3(s.points.point(pi, pj), s.points.dim);
      weights(i + 1, j + 1) = s.rational() ? s.weights[std::size_t(pi * s.points.nv + pj)] : 1.0;
    }
  const auto uk = knot_array(ou), vk = knot_array(ov);
  const auto um = mult_array(ou), vm = mult_array(ov);
  if (s.rational()) return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, s.u.degree, s.v.degree);
  return new Geom_BSplineSurface(poles, uk, vk, um, vm, s.u.degree, s.v.degree);
}

std::string step_text(const TopoDS_Shape& shape, const std::string& path) {
  STEPControl_Writer writer;
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone)
    throw InputError(path + ": OCCT could not translate the model to STEP");
  Handle(StepData_StepModel) model = writer.Model();
  Handle(StepData_Protocol) protocol = Handle(StepData_Protocol)::DownCast(writer.WS()->Protocol());
  if (model.IsNull() || protocol.IsNull()) throw InputError(path + ": OCCT made no STEP model");
  StepData_StepWriter out(model);
  // 17 significant digits (1 + 16 decimals); OCCT's zero suppression garbles long formats.
  out.FloatWriter().SetFormat("%.16E");
  out.SendModel(protocol);
  std::ostringstream text;
  if (!out.Print(text)) throw IoError("cannot write " + path + ": OCCT's STEP writer failed");
  return text.str();
}

// OCCT's IGES translator sets an entity's periodic flags from OCCT's periodic objects, which the
// writer does not use (see occt_direction): set them from the model's directions.
void set_iges_periodic(const Handle(IGESData_IGESModel)& model, bool periodic_u, bool periodic_v) {
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(IGESData_IGESEntity) ent = model->Entity(i);
    if (auto c = Handle(IGESGeom_BSplineCurve)::DownCast(ent); !c.IsNull() && periodic_u) {
      const int top = c->UpperIndex(), d = c->Degree();
      Handle(TColStd_HArray1OfReal) knots = new TColStd_HArray1OfReal(-d, top + 1);
      Handle(TColStd_HArray1OfReal) weights = new TColStd_HArray1OfReal(0, top);
      Handle(TColgp_HArray1OfXYZ) poles = new TColgp_HArray1OfXYZ(0, top);
      for (int k = -d; k <= top + 1; ++k) knots->SetValue(k, c->Knot(k));
      for (int k = 0; k <= top; ++k) {
        weights->SetValue(k, c->Weight(k));
        poles->SetValue(k, c->Pole(k).XYZ());
      }
      c->Init(top, d, c->IsPlanar(), c->IsClosed(), c->IsPolynomial(), Standard_True, knots, weights, poles, c->UMin(),
              c->UMax(), c->Normal());
    }
    if (auto s = Handle(IGESGeom_BSplineSurface)::DownCast(ent); !s.IsNull() && (periodic_u || periodic_v)) {
      const int tu = s->UpperIndexU(), tv = s->UpperIndexV(), du = s->DegreeU(), dv = s->DegreeV();
      Handle(TColStd_HArray1OfReal) ku = new TColStd_HArray1OfReal(-du, tu + 1);
      Handle(TColStd_HArray1OfReal) kv = new TColStd_HArray1OfReal(-dv, tv + 1);
      for (int k = -du; k <= tu + 1; ++k) ku->SetValue(k, s->KnotU(k));
      for (int k = -dv; k <= tv + 1; ++k) kv->SetValue(k, s->KnotV(k));
      Handle(TColStd_HArray2OfReal) weights = new TColStd_HArray2OfReal(0, tu, 0, tv);
      Handle(TColgp_HArray2OfXYZ) poles = new TColgp_HArray2OfXYZ(0, tu, 0, tv);
      for (int a = 0; a <= tu; ++a)
        for (int b = 0; b <= tv; ++b) {
          weights->SetValue(a, b, s->Weight(a, b));
          poles->SetValue(a, b, s->Pole(a, b).XYZ());
        }
      s->Init(tu, tv, du, dv, s->IsClosedU(), s->IsClosedV(), s->IsPolynomial(), s->IsPeriodicU() || periodic_u,
              s->IsPeriodicV() || periodic_v, ku, kv, weights, poles, s->UMin(), s->UMax(), s->VMin(), s->VMax());
    }
  }
}

std::string iges_text(const Handle(Geom_Geometry)& geom, bool periodic_u, bool periodic_v, const std::string& path) {
  IGESControl_Writer writer("MM", 0);
  const bool added = Handle(Geom_Curve)::DownCast(geom).IsNull()
                         ? writer.AddGeom(Handle(Geom_Surface)::DownCast(geom))
                         : writer.AddGeom(Handle(Geom_Curve)::DownCast(geom));
  if (!added) throw InputError(path + ": OCCT could not translate the model to IGES");
  writer.ComputeModel();
  set_iges_periodic(writer.Model(), periodic_u, periodic_v);
  IGESData_IGESWriter out(writer.Model());
  out.FloatWriter().SetFormat("%.16E");  // 17 significant digits, as for STEP
  out.SendModel(IGESSelect_WorkLibrary::DefineProtocol());
  std::ostringstream text;
  if (!out.Print(text)) throw IoError("cannot write " + path + ": OCCT's IGES writer failed");
  return text.str();
}

// ---------------------------------------------------------------------------------------------
// Reading

// STEP type names from OCCT class names: StepGeom_BSplineSurfaceWithKnots -> B_SPLINE_SURFACE_WITH_KNOTS.
std::string step_type(const Handle(Standard_Transient)& ent) {
  std::string name = ent->DynamicType()->Name();
  const auto u = name.find('_');
  if (u != std::string::npos) name = name.substr(u + 1);
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool upper = std::isupper(static_cast<unsigned char>(c));
    if (upper && i > 0) {
      const bool after_lower = std::islower(static_cast<unsigned char>(name[i - 1]));
      const bool before_lower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      if (after_lower || (before_lower && std::isupper(static_cast<unsigned char>(name[i - 1])))) out += '_';
    }
    out += char(std::toupper(static_cast<unsigned char>(c)));
  }
  return out;
}

const std::map<int, const char*>& iges_geometry_types() {
  static const std::map<int, const char*> types = {
      {100, "circular arc"}, {102, "composite curve"}, {104, "conic arc"},
      {108, "plane"}, {110, "line"}, {112, "parametric spline curve"},
      {114, "parametric spline surface"}, {118, "ruled surface"}, {120, "surface of revolution"},
      {122, "tabulated cylinder"}, {126, "B-spline curve"}, {128, "B-spline surface"},
      {130, "offset curve"}, {140, "offset surface"}, {141, "boundary"},
      {142, "curve on a parametric surface"}, {143, "bounded surface"}, {144, "trimmed surface"},
      {190, "plane surface"}, {192, "right circular cylindrical surface"},
      {194, "right circular conical surface"}, {196, "spherical surface"}, {198, "toroidal surface"}};
  return types;
}
bool iges_is_surface(int type) {
  return type == 108 || type == 114 || type == 118 || type == 120 || type == 122 || type == 128 ||
         type == 140 || type == 143 || type == 144 || type >= 190;
}

// One entity of the file with, for B-splines, its data in the model's terms.
struct Found {
  CadEntity entity;
  std::optional<Model> model;
  std::string error;  // a B-spline entity whose data is inconsistent: why (naming file and entity)
  bool bspline() const { return model || !error.empty(); }
};

// Full knot vector from distinct knots and multiplicities, after the checks a file can fail.
struct KnotData {
  std::vector<double> knots;
  std::vector<int> mults;
};
Direction open_direction_from(int degree, const KnotData& k, Index points, const std::string& where) {
  if (degree < 1 || degree > kMaxDegree)
    throw InputError(where + ": degree " + std::to_string(degree) + " is outside 1.." + std::to_string(kMaxDegree));
  if (k.knots.size() != k.mults.size())
    throw InputError(where + ": " + std::to_string(k.knots.size()) + " knots but " + std::to_string(k.mults.size()) +
                     " multiplicities");
  if (k.knots.size() < 2) throw InputError(where + ": fewer than 2 distinct knots");
  long long total = 0;
  for (std::size_t i = 0; i < k.mults.size(); ++i) {
    if (k.mults[i] < 1)
      throw InputError(where + ": multiplicity " + std::to_string(k.mults[i]) + " of knot " + std::to_string(i + 1) +
                       " is below 1");
    total += k.mults[i];
    if (!std::isfinite(k.knots[i])) throw InputError(where + ": knot " + std::to_string(i + 1) + " is not finite");
    if (i > 0 && !(k.knots[i] > k.knots[i - 1]))
      throw InputError(where + ": knot " + std::to_string(i + 1) + " does not increase");
  }
  if (total != points + degree + 1)
    throw InputError(where + ": the multiplicities add up to " + std::to_string(total) + " knots, but " +
                     std::to_string(points) + " points of degree " + std::to_string(degree) + " need " +
                     std::to_string(points + degree + 1));
  std::vector<double> full;
  full.reserve(std::size_t(total));
  for (std::size_t i = 0; i < k.knots.size(); ++i) full.insert(full.end(), std::size_t(k.mults[i]), k.knots[i]);
  return Direction::open_from_knots(degree, full);
}

void check_weights(const std::vector<double>& w, const std::string& where) {
  for (std::size_t i = 0; i < w.size(); ++i)
    if (!(std::isfinite(w[i]) && w[i] > 0))
      throw InputError(where + ": weight " + std::to_string(i + 1) + " (" + std::to_string(w[i]) + ") is not positive");
}
// All weights equal: a polynomial curve (OCCT writes such data as non-rational too).
bool all_equal(const std::vector<double>& w) {
  return std::all_of(w.begin(), w.end(), [&](double x) { return x == w.front(); });
}

// A curve read as open; recovered as periodic if `closed` and its data is one period unrolled.
Curve finish_curve(Curve c, bool closed) {
  if (!closed) return c;
  const int dim = c.points.dim;
  auto same = [&](Index a, Index b) {
    for (int k = 0; k < dim; ++k)
      if (c.points.point(a)[k] != c.points.point(b)[k]) return false;
    return !c.rational() || c.weights[std::size_t(a)] == c.weights[std::size_t(b)];
  };
  auto r = cad::rewrap_periodic(c.knots, same);
  if (!r) return c;
  Curve p;
  p.knots = r->knots;
  p.points = PointArray(Index(r->pick.size()), dim);
  for (std::size_t i = 0; i < r->pick.size(); ++i) {
    std::copy_n(c.points.point(r->pick[i]), dim, p.points.point(Index(i)));
    if (c.rational()) p.weights.push_back(c.weights[std::size_t(r->pick[i])]);
  }
  return p;
}

Surface finish_surface(Surface s, bool closed_u, bool closed_v) {
  const int dim = s.points.dim;
  auto same_points = [&](Index ia, Index ja, Index ib, Index jb) {
    for (int k = 0; k < dim; ++k)
      if (s.points.point(ia, ja)[k] != s.points.point(ib, jb)[k]) return false;
    return !s.rational() || s.weights[std::size_t(ia * s.points.nv + ja)] == s.weights[std::size_t(ib * s.points.nv + jb)];
  };
  if (closed_u) {
    auto r = cad::rewrap_periodic(s.u, [&](Index a, Index b) {
      for (Index j = 0; j < s.points.nv; ++j)
        if (!same_points(a, j, b, j)) return false;
      return true;
    });
    if (r) {
      Surface t;
      t.u = r->knots;
      t.v = s.v;
      t.points = Grid(Index(r->pick.size()), s.points.nv, dim);
      for (Index i = 0; i < t.points.nu; ++i)
        for (Index j = 0; j < t.points.nv; ++j) {
          std::copy_n(s.points.point(r->pick[std::size_t(i)], j), dim, t.points.point(i, j));
          if (s.rational()) t.weights.push_back(s.weights[std::size_t(r->pick[std::size_t(i)] * s.points.nv + j)]);
        }
      s = std::move(t);
    }
  }
  if (closed_v) {
    auto r = cad::rewrap_periodic(s.v, [&](Index a, Index b) {
      for (Index i = 0; i < s.points.nu; ++i)
        if (!same_points(i, a, i, b)) return false;
      return true;
    });
    if (r) {
      Surface t;
      t.u = s.u;
      t.v = r->knots;
      t.points = Grid(s.points.nu, Index(r->pick.size()), dim);
      for (Index i = 0; i < t.points.nu; ++i)
        for (Index j = 0; j < t.points.nv; ++j) {
          std::copy_n(s.points.point(i, r->pick[std::size_t(j)]), dim, t.points.point(i, j));
          if (s.rational()) t.weights.push_back(s.weights[std::size_t(i * s.points.nv + r->pick[std::size_t(j)])]);
        }
      s = std::move(t);
    }
  }
  return s;
}

// Coordinates of a STEP point, all points of one entity having the same count (1 to 3).
void step_point(const Handle(StepGeom_CartesianPoint)& p, int& dim, double* out, const std::string& where) {
  if (p.IsNull()) throw InputError(where + ": a control point is missing");
  const int n = p->NbCoordinates();
  if (n < 1 || n > 3) throw InputError(where + ": a control point has " + std::to_string(n) + " coordinates");
  if (dim == 0) dim = n;
  if (n != dim)
    throw InputError(where + ": control points with " + std::to_string(dim) + " and " + std::to_string(n) + " coordinates");
  for (int k = 0; k < n; ++k) {
    out[k] = p->CoordinatesValue(k + 1);
    if (!std::isfinite(out[k])) throw InputError(where + ": a control point coordinate is not finite");
  }
}

template <class E>
KnotData step_knots_curve(const E& e) {
  KnotData k;
  for (int i = 1; i <= e->NbKnots(); ++i) k.knots.push_back(e->KnotsValue(i));
  for (int i = 1; i <= e->NbKnotMultiplicities(); ++i) k.mults.push_back(e->KnotMultiplicitiesValue(i));
  return k;
}

Curve step_curve(const Handle(StepGeom_BSplineCurve)& e, const KnotData& knots, const std::vector<double>* weights,
                 const std::string& where) {
  const Handle(StepGeom_HArray1OfCartesianPoint) list = e->ControlPointsList();
  if (list.IsNull() || list->Length() < 1) throw InputError(where + ": no control points");
  const Index n = list->Length();
  Curve c;
  c.knots = open_direction_from(e->Degree(), knots, n, where);
  int dim = 0;
  double xyz[3];
  std::vector<double> coords;
  for (Index i = 0; i < n; ++i) {
    step_point(list->Value(list->Lower() + int(i)), dim, xyz, where);
    coords.insert(coords.end(), xyz, xyz + dim);
  }
  c.points.count = n;
  c.points.dim = dim;
  c.points.coords = std::move(coords);
  if (weights) {
    if (Index(weights->size()) != n)
      throw InputError(where + ": " + std::to_string(weights->size()) + " weights for " + std::to_string(n) + " points");
    check_weights(*weights, where);
    if (!all_equal(*weights)) c.weights = *weights;
  }
  return finish_curve(std::move(c), e->ClosedCurve() == StepData_LTrue);
}

template <class E>
void step_knots_surface(const E& e, KnotData& u, KnotData& v) {
  for (int i = 1; i <= e->NbUKnots(); ++i) u.knots.push_back(e->UKnotsValue(i));
  for (int i = 1; i <= e->NbUMultiplicities(); ++i) u.mults.push_back(e->UMultiplicitiesValue(i));
  for (int i = 1; i <= e->NbVKnots(); ++i) v.knots.push_back(e->VKnotsValue(i));
  for (int i = 1; i <= e->NbVMultiplicities(); ++i) v.mults.push_back(e->VMultiplicitiesValue(i));
}

Surface step_surface(const Handle(StepGeom_BSplineSurface)& e, const KnotData& ku, const KnotData& kv,
                     const Handle(TColStd_HArray2OfReal)& weights, const std::string& where) {
  const Handle(StepGeom_HArray2OfCartesianPoint) list = e->ControlPointsList();
  if (list.IsNull() || list->ColLength() < 1 || list->RowLength() < 1) throw InputError(where + ": no control points");
  const Index nu = list->ColLength(), nv = list->RowLength();
  Surface s;
  s.u = open_direction_from(e->UDegree(), ku, nu, where + ": u");
  s.v = open_direction_from(e->VDegree(), kv, nv, where + ": v");
  int dim = 0;
  double xyz[3];
  std::vector<double> coords;
  for (Index i = 0; i < nu; ++i)
    for (Index j = 0; j < nv; ++j) {
      step_point(list->Value(list->LowerRow() + int(i), list->LowerCol() + int(j)), dim, xyz, where);
      coords.insert(coords.end(), xyz, xyz + dim);
    }
  s.points.nu = nu;
  s.points.nv = nv;
  s.points.dim = dim;
  s.points.coords = std::move(coords);
  if (!weights.IsNull()) {
    if (weights->ColLength() != nu || weights->RowLength() != nv)
      throw InputError(where + ": " + std::to_string(weights->ColLength()) + " x " + std::to_string(weights->RowLength()) +
                       " weights for " + std::to_string(nu) + " x " + std::to_string(nv) + " points");
    std::vector<double> w;
    for (Index i = 0; i < nu; ++i)
      for (Index j = 0; j < nv; ++j) w.push_back(weights->Value(weights->LowerRow() + int(i), weights->LowerCol() + int(j)));
    check_weights(w, where);
    if (!all_equal(w)) s.weights = std::move(w);
  }
  return finish_surface(std::move(s), e->UClosed() == StepData_LTrue, e->VClosed() == StepData_LTrue);
}

// What a refused STEP entity is, in a few words.
std::string step_refusal(const Handle(Standard_Transient)& ent, bool surface) {
  if (ent->IsKind(STANDARD_TYPE(StepGeom_BSplineCurve)) || ent->IsKind(STANDARD_TYPE(StepGeom_BSplineSurface)))
    return "a B-spline without explicit knots (uniform, quasi-uniform or Bezier form) is not supported";
  return std::string("not a B-spline ") + (surface ? "surface" : "curve") + " (only those with knots are read)";
}

// Located messages for a file that OCCT parsed with failures.
std::string first_fails(const Interface_CheckIterator& checks, const Handle(Interface_InterfaceModel)& model) {
  std::string out;
  int count = 0;
  for (checks.Start(); checks.More(); checks.Next()) {
    const Handle(Interface_Check)& ch = checks.Value();
    for (int i = 1; i <= ch->NbFails(); ++i) {
      if (count++ == 3) return out + "; ...";
      std::string where;
      const int num = checks.Number();
      if (num > 0 && !model.IsNull() && num <= model->NbEntities()) {
        Handle(TCollection_HAsciiString) label = model->StringLabel(model->Value(num));
        where = "entity " + std::string(label.IsNull() ? std::to_string(num) : label->ToCString()) + ": ";
      }
      out += (out.empty() ? "" : "; ") + where + ch->CFail(i);
    }
  }
  return out;
}

// OCCT 7.6's STEP reader follows an ORIENTED_EDGE's edge_element to compute its derived start and
// end (StepShape_OrientedEdge::EdgeStart) without guarding against a cycle: an oriented edge that
// refers to itself, directly or through other oriented edges, recurses until the stack overflows
// (found by fuzz_step). Such files are refused before OCCT sees them, from the text: every
// `#N = ORIENTED_EDGE('name', *, *, #M, ...)` gives N -> M, and a cycle among those is an error.
void refuse_oriented_edge_cycles(std::string_view text, const std::string& path) {
  static constexpr std::string_view kType = "ORIENTED_EDGE";
  std::map<long long, long long> next;
  const auto space = [&](std::size_t& i) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  const auto number = [&](std::size_t& i, long long& out) {
    std::size_t start = i;
    out = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && i - start < 18)
      out = out * 10 + (text[i++] - '0');
    return i > start;
  };
  for (std::size_t at = text.find(kType); at != std::string_view::npos; at = text.find(kType, at + 1)) {
    // Backwards: "#N =" before the type name.
    std::size_t b = at;
    while (b > 0 && std::isspace(static_cast<unsigned char>(text[b - 1]))) --b;
    if (b == 0 || text[b - 1] != '=') continue;
    --b;
    while (b > 0 && std::isspace(static_cast<unsigned char>(text[b - 1]))) --b;
    std::size_t digits = b;
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(text[digits - 1]))) --digits;
    if (digits == b || digits == 0 || text[digits - 1] != '#') continue;
    long long id = 0;
    std::size_t d = digits;
    if (!number(d, id)) continue;
    // Forwards: ( 'name' , param , param , #M
    std::size_t i = at + kType.size();
    space(i);
    if (i >= text.size() || text[i] != '(') continue;
    ++i;
    space(i);
    if (i < text.size() && text[i] == '\'') {  // a string, '' inside it being a quote
      for (++i; i < text.size(); ++i)
        if (text[i] == '\'') {
          if (i + 1 < text.size() && text[i + 1] == '\'') ++i;
          else break;
        }
      ++i;
    } else {
      while (i < text.size() && text[i] != ',') ++i;
    }
    int commas = 0;
    while (i < text.size() && commas < 3) {
      if (text[i] == ',') ++commas;
      else if (text[i] == ';' || text[i] == '(' || text[i] == ')') break;
      ++i;
    }
    if (commas < 3) continue;
    space(i);
    long long ref = 0;
    if (i < text.size() && text[i] == '#' && number(++i, ref)) next[id] = ref;
  }
  std::map<long long, int> state;  // 1: on the current path, 2: known to end
  for (const auto& [start, target] : next) {
    (void)target;
    std::vector<long long> path_ids;
    long long cur = start;
    while (true) {
      auto it = next.find(cur);
      if (it == next.end() || state[cur] == 2) break;
      if (state[cur] == 1)
        throw InputError(path + ": malformed STEP file: entity #" + std::to_string(cur) +
                         ": ORIENTED_EDGE refers back to itself through its edge_element");
      state[cur] = 1;
      path_ids.push_back(cur);
      cur = it->second;
    }
    for (long long p : path_ids) state[p] = 2;
  }
}

void check_readable(const std::string& path, CadFormat format) {
  const std::string text = read_file(path);  // IoError naming the path and the reason if unreadable
  if (format == CadFormat::step) refuse_oriented_edge_cycles(text, path);
}

std::vector<Found> scan_step(const std::string& path) {
  STEPControl_Reader reader;
  collector().take();
  const IFSelect_ReturnStatus status = reader.ReadFile(path.c_str());
  std::vector<std::string> fails = collector().take();
  Handle(StepData_StepModel) model = reader.StepModel();
  if (status != IFSelect_RetDone || model.IsNull()) {
    std::string why = fails.empty() ? "OCCT's STEP reader could not read it" : fails.front();
    throw InputError(path + ": not a readable STEP file: " + why);
  }
  const std::string located = first_fails(reader.WS()->ModelCheckList(), model);
  if (!located.empty()) throw InputError(path + ": malformed STEP file: " + located);
  if (!fails.empty()) throw InputError(path + ": malformed STEP file: " + fails.front());

  std::vector<Found> found;
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(Standard_Transient)& ent = model->Value(i);
    const bool curve = ent->IsKind(STANDARD_TYPE(StepGeom_Curve));
    const bool surface = ent->IsKind(STANDARD_TYPE(StepGeom_Surface));
    if (!curve && !surface) continue;
    Found f;
    f.entity.index = int(found.size()) + 1;
    Handle(TCollection_HAsciiString) label = model->StringLabel(ent);
    f.entity.label = label.IsNull() ? std::string(1, '#').append(std::to_string(i)) : std::string(label->ToCString());
    f.entity.type = step_type(ent);
    f.entity.surface = surface;
    const std::string where =
        path + ": entity " + std::to_string(f.entity.index) + " (" + f.entity.label + " " + f.entity.type + ")";
    try {
    if (auto c = Handle(StepGeom_BSplineCurveWithKnots)::DownCast(ent); !c.IsNull()) {
      f.model = step_curve(c, step_knots_curve(c), nullptr, where);
    } else if (auto r = Handle(StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve)::DownCast(ent); !r.IsNull()) {
      std::vector<double> w;
      for (int k = 1; k <= r->NbWeightsData(); ++k) w.push_back(r->WeightsDataValue(k));
      f.model = step_curve(r, step_knots_curve(r), &w, where);
    } else if (auto s = Handle(StepGeom_BSplineSurfaceWithKnots)::DownCast(ent); !s.IsNull()) {
      KnotData u, v;
      step_knots_surface(s, u, v);
      f.model = step_surface(s, u, v, nullptr, where);
    } else if (auto rs = Handle(StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface)::DownCast(ent); !rs.IsNull()) {
      KnotData u, v;
      step_knots_surface(rs, u, v);
      f.model = step_surface(rs, u, v, rs->WeightsData(), where);
    } else {
      f.entity.detail = step_refusal(ent, surface);
    }
    } catch (const InputError& e) {
      f.error = e.what();
    }
    found.push_back(std::move(f));
  }
  return found;
}

Curve iges_curve(const Handle(IGESGeom_BSplineCurve)& e, const std::string& where) {
  const int d = e->Degree(), top = e->UpperIndex();
  if (top < 0 || e->NbPoles() != top + 1) throw InputError(where + ": no control points");
  if (d < 1 || d > kMaxDegree)
    throw InputError(where + ": degree " + std::to_string(d) + " is outside 1.." + std::to_string(kMaxDegree));
  if (e->NbKnots() != top + d + 2) throw InputError(where + ": wrong knot count");
  std::vector<double> full;
  for (int i = -d; i <= top + 1; ++i) {
    full.push_back(e->Knot(i));
    if (!std::isfinite(full.back())) throw InputError(where + ": a knot is not finite");
    if (full.size() > 1 && full.back() < full[full.size() - 2])
      throw InputError(where + ": knot " + std::to_string(full.size()) + " decreases");
  }
  Curve c;
  c.knots = Direction::open_from_knots(d, full);
  c.points = PointArray(top + 1, 3);
  std::vector<double> w;
  for (int i = 0; i <= top; ++i) {
    const gp_Pnt p = e->TransformedPole(i);
    double* q = c.points.point(i);
    q[0] = p.X(), q[1] = p.Y(), q[2] = p.Z();
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(q[k])) throw InputError(where + ": a control point coordinate is not finite");
    w.push_back(e->Weight(i));
  }
  check_weights(w, where);
  if (!all_equal(w)) c.weights = std::move(w);
  return finish_curve(std::move(c), e->IsPeriodic());
}

Surface iges_surface(const Handle(IGESGeom_BSplineSurface)& e, const std::string& where) {
  const int du = e->DegreeU(), dv = e->DegreeV(), tu = e->UpperIndexU(), tv = e->UpperIndexV();
  if (tu < 0 || tv < 0 || e->NbPolesU() != tu + 1 || e->NbPolesV() != tv + 1)
    throw InputError(where + ": no control points");
  for (int d : {du, dv})
    if (d < 1 || d > kMaxDegree)
      throw InputError(where + ": degree " + std::to_string(d) + " is outside 1.." + std::to_string(kMaxDegree));
  if (e->NbKnotsU() != tu + du + 2 || e->NbKnotsV() != tv + dv + 2) throw InputError(where + ": wrong knot count");
  auto knots = [&](int d, int top, bool u) {
    std::vector<double> full;
    for (int i = -d; i <= top + 1; ++i) {
      full.push_back(u ? e->KnotU(i) : e->KnotV(i));
      if (!std::isfinite(full.back())) throw InputError(where + ": a knot is not finite");
      if (full.size() > 1 && full.back() < full[full.size() - 2])
        throw InputError(where + ": " + (u ? "u" : "v") + " knot " + std::to_string(full.size()) + " decreases");
    }
    return Direction::open_from_knots(d, full);
  };
  Surface s;
  s.u = knots(du, tu, true);
  s.v = knots(dv, tv, false);
  s.points = Grid(tu + 1, tv + 1, 3);
  std::vector<double> w;
  for (int i = 0; i <= tu; ++i)
    for (int j = 0; j <= tv; ++j) {
      const gp_Pnt p = e->TransformedPole(i, j);
      double* q = s.points.point(i, j);
      q[0] = p.X(), q[1] = p.Y(), q[2] = p.Z();
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(q[k])) throw InputError(where + ": a control point coordinate is not finite");
      w.push_back(e->Weight(i, j));
    }
  check_weights(w, where);
  if (!all_equal(w)) s.weights = std::move(w);
  return finish_surface(std::move(s), e->IsPeriodicU(), e->IsPeriodicV());
}

std::vector<Found> scan_iges(const std::string& path) {
  IGESControl_Reader reader;
  collector().take();
  const IFSelect_ReturnStatus status = reader.ReadFile(path.c_str());
  std::vector<std::string> fails = collector().take();
  Handle(IGESData_IGESModel) model = reader.IGESModel();
  if (status != IFSelect_RetDone || model.IsNull()) {
    std::string why = fails.empty() ? "OCCT's IGES reader could not read it" : fails.front();
    throw InputError(path + ": not a readable IGES file: " + why);
  }
  const std::string located = first_fails(reader.WS()->ModelCheckList(), model);
  if (!located.empty()) throw InputError(path + ": malformed IGES file: " + located);

  std::vector<Found> found;
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(IGESData_IGESEntity) ent = model->Entity(i);
    if (ent.IsNull()) continue;
    const int type = ent->TypeNumber();
    const auto known = iges_geometry_types().find(type);
    if (known == iges_geometry_types().end()) continue;
    Found f;
    f.entity.index = int(found.size()) + 1;
    f.entity.label = "DE " + std::to_string(model->DNum(ent));
    f.entity.type = "IGES " + std::to_string(type) + " (" + known->second + ")";
    f.entity.surface = iges_is_surface(type);
    const std::string where =
        path + ": entity " + std::to_string(f.entity.index) + " (" + f.entity.label + ", " + f.entity.type + ")";
    try {
      if (auto c = Handle(IGESGeom_BSplineCurve)::DownCast(ent); !c.IsNull())
        f.model = iges_curve(c, where);
      else if (auto s = Handle(IGESGeom_BSplineSurface)::DownCast(ent); !s.IsNull())
        f.model = iges_surface(s, where);
    } catch (const InputError& e) {
      f.error = e.what();
    }
    if (!f.bspline())
      f.entity.detail = std::string("not a B-spline ") + (f.entity.surface ? "surface" : "curve") +
                        " (only IGES 126 and 128 are read)";
    found.push_back(std::move(f));
  }
  return found;
}

// OCCT's parsers crash on some damaged files (fuzz_step found a null entity dereferenced while
// OCCT loads the model, besides the ORIENTED_EDGE cycle above). So the file is first parsed and
// scanned in a child process, as mesh_files.cpp reads old .om files: if OCCT's reader dies there,
// the file is an input error here; otherwise this process parses it (again: the price is a
// second parse). The child's console output goes nowhere and it dies by the default action of
// any signal that stops it (not by a handler of ours, a sanitizer's or a fuzzer's).
void probe_in_child(const std::string& path, CadFormat format) {
  std::fflush(nullptr);
  const pid_t child = fork_without_temporaries();  // its handlers leave our files alone
  if (child == 0) {
    if (std::FILE* null = std::fopen("/dev/null", "w")) {
      dup2(fileno(null), STDOUT_FILENO);
      dup2(fileno(null), STDERR_FILENO);
    }
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    try {
      static_cast<void>(format == CadFormat::step ? scan_step(path) : scan_iges(path));
    } catch (...) {
      // Errors are reported by the parent's own parse.
    }
    _exit(0);
  }
  if (child < 0) throw IoError("cannot start a process to read '" + path + "': " + std::strerror(errno));
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw InputError(path + ": malformed " + format_name(format) + " file: OCCT's reader crashed on it (signal " +
                     std::to_string(WTERMSIG(status)) + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(path + ": malformed " + format_name(format) + " file: OCCT's reader failed on it");
}

// Every entity of the file; models are validated here, so a listed "supported" one reads.
std::vector<Found> scan(const std::string& path, std::optional<CadFormat> given) {
  const CadFormat format = given ? *given : format_of(path);
  check_readable(path, format);
  collector();
  probe_in_child(path, format);
  try {
    std::vector<Found> found = format == CadFormat::step ? scan_step(path) : scan_iges(path);
    for (Found& f : found) {
      if (f.model) {
        const std::string where = path + ": entity " + std::to_string(f.entity.index) + " (" + f.entity.label + " " +
                                  f.entity.type + ")";
        try {
          validate(*f.model, where);
          f.entity.supported = true;
          f.entity.detail = describe(*f.model);
        } catch (const InputError& e) {
          f.error = e.what();
          f.model.reset();
        }
      }
      if (!f.error.empty()) {
        // The listing's line names the entity already: keep what follows the location.
        const auto at = f.error.find("): ");
        f.entity.detail = "inconsistent B-spline data: " + (at == std::string::npos ? f.error : f.error.substr(at + 3));
      }
    }
    return found;
  } catch (const Standard_Failure& e) {
    throw InputError(path + ": malformed " + format_name(format) + " file: OCCT: " + e.GetMessageString());
  }
}

}  // namespace

bool cad_available() { return true; }

std::vector<CadEntity> list_cad_entities(const std::string& path, std::optional<CadFormat> format) {
  std::vector<CadEntity> out;
  for (Found& f : scan(path, format)) out.push_back(std::move(f.entity));
  return out;
}

Model read_cad_model(const std::string& path, int entity, std::optional<CadFormat> format) {
  std::vector<Found> found = scan(path, format);
  const std::string hint = " (`nurbsub info " + path + "` lists them)";
  if (entity < 0 || entity > int(found.size()))
    throw InputError(path + ": no entity " + std::to_string(entity) + ": the file has " + std::to_string(found.size()) +
                     " curve and surface entities" + hint);
  if (entity > 0) {
    Found& f = found[std::size_t(entity - 1)];
    if (!f.error.empty()) throw InputError(f.error);
    if (!f.model)
      throw InputError(path + ": entity " + std::to_string(entity) + " (" + f.entity.label + " " + f.entity.type +
                       ") cannot be read: " + f.entity.detail);
    return *f.model;
  }
  std::vector<Found*> surfaces, curves;
  for (Found& f : found)
    if (f.bspline()) (f.entity.surface ? surfaces : curves).push_back(&f);
  const auto take = [](Found* f) {
    if (!f->model) throw InputError(f->error);
    return *f->model;
  };
  if (surfaces.size() == 1) return take(surfaces.front());
  if (surfaces.empty() && curves.size() == 1) return take(curves.front());
  if (surfaces.empty() && curves.empty())
    throw InputError(path + ": no B-spline curve or surface that can be read among its " + std::to_string(found.size()) +
                     " curve and surface entities" + hint);
  throw InputError(path + ": holds " + std::to_string(surfaces.size()) + " B-spline surfaces and " +
                   std::to_string(curves.size()) + " B-spline curves; choose one with --entity N" + hint);
}

std::string cad_text(const Model& model, CadFormat format, const std::string& path) {
  try {
    validate(model, "model", true);
  } catch (const InputError& e) {
    // Typically multiplicities above the degree (--multiplicity grow), which B-spline entities cannot hold.
    throw InputError(path + ": cannot be written as " + format_name(format) + ": " + e.what());
  }
  if (dimension(model) > 3)
    throw InputError(path + ": the model has " + std::to_string(dimension(model)) +
                     " coordinates per point; STEP and IGES hold at most 3");
  collector();
  std::string text;
  try {
    if (const Curve* c = std::get_if<Curve>(&model)) {
      Handle(Geom_BSplineCurve) geom;
      TopoDS_Shape edge = curve_shape(*c, path, geom);
      text = format == CadFormat::step ? step_text(edge, path) : iges_text(geom, c->knots.periodic, false, path);
    } else {
      const Surface& surface = std::get<Surface>(model);
      Handle(Geom_BSplineSurface) geom = surface_geom(surface, path);
      if (format == CadFormat::step) {
        BRepBuilderAPI_MakeFace face(geom, Precision::Confusion());
        if (!face.IsDone()) throw InputError(path + ": OCCT cannot make a face of this surface");
        text = step_text(face.Face(), path);
      } else {
        text = iges_text(geom, surface.u.periodic, surface.v.periodic, path);
      }
    }
  } catch (const Standard_Failure& e) {
    throw InputError(path + ": OCCT cannot hold this model: " + e.GetMessageString());
  }
  collector().take();
  return text;
}

void write_cad_model(const std::string& path, const Model& model) {
  write_file_atomic(path, cad_text(model, format_of(path), path));
}

}  // namespace nurbsub
