#include "nurbsub/mesh/sharp_features.hpp"

#include <cmath>
#include <stdexcept>

#include <OpenMesh/Core/Utils/PropertyManager.hh>

#include "nurbsub/mesh/grid_mesh.hpp"

namespace nurbsub {

std::string to_string(BoundaryRule r) {
  switch (r) {
    case BoundaryRule::clamped: return "clamped";
    case BoundaryRule::edge_only: return "edge-only";
    case BoundaryRule::edge_and_corner: return "edge-and-corner";
  }
  return "?";
}
std::string to_string(CreaseMethod m) { return m == CreaseMethod::chaikin ? "chaikin" : "uniform"; }
std::string to_string(TriangleRule r) { return r == TriangleRule::smooth ? "smooth" : "catmark"; }

std::optional<BoundaryRule> boundary_rule_from_string(const std::string& s) {
  for (BoundaryRule r : {BoundaryRule::clamped, BoundaryRule::edge_only, BoundaryRule::edge_and_corner})
    if (s == to_string(r)) return r;
  return std::nullopt;
}
std::optional<CreaseMethod> crease_method_from_string(const std::string& s) {
  for (CreaseMethod m : {CreaseMethod::uniform, CreaseMethod::chaikin})
    if (s == to_string(m)) return m;
  return std::nullopt;
}
std::optional<TriangleRule> triangle_rule_from_string(const std::string& s) {
  for (TriangleRule r : {TriangleRule::catmark, TriangleRule::smooth})
    if (s == to_string(r)) return r;
  return std::nullopt;
}

bool SharpFeatures::any_sharp() const {
  for (float s : edge)
    if (s > 0) return true;
  for (float s : vertex)
    if (s > 0) return true;
  return false;
}

namespace {

template <class Handle, class T>
bool has(const Mesh& mesh, const char* name) {
  return OpenMesh::hasProperty<Handle, T>(const_cast<Mesh&>(mesh), name);
}

// A stored rule: its int, checked against the enum's range.
template <class Enum>
std::optional<Enum> stored_rule(const Mesh& mesh, const char* name, int last) {
  if (!has<void, int>(mesh, name)) return std::nullopt;
  const int v = OpenMesh::getProperty<void, int>(const_cast<Mesh&>(mesh), name)();
  if (v < 0 || v > last)
    throw InputError(std::string("mesh property \"") + name + "\" holds " + std::to_string(v) +
                     ", which names no rule (0 .. " + std::to_string(last) + ")");
  return Enum(v);
}

// Through the raw handle: PropertyManager's set_persistent does not compile for mesh
// properties.
void set_mesh_int(Mesh& mesh, const char* name, int v) {
  OpenMesh::MPropHandleT<int> h;
  if (!mesh.get_property_handle(h, name)) mesh.add_property(h, name);
  mesh.mproperty(h).set_persistent(true);
  mesh.property(h) = v;
}

}  // namespace

std::optional<BoundaryRule> stored_boundary_rule(const Mesh& mesh) {
  return stored_rule<BoundaryRule>(mesh, kBoundaryRuleProperty, 2);
}

SharpFeatures read_sharp_features(const Mesh& mesh) {
  SharpFeatures f;
  Mesh& m = const_cast<Mesh&>(mesh);
  if (has<OpenMesh::EdgeHandle, float>(mesh, kSharpnessProperty)) {
    OpenMesh::EPropHandleT<float> p;
    m.get_property_handle(p, kSharpnessProperty);
    f.edge = m.property(p).data_vector();
    for (auto e : mesh.edges()) {
      const float s = f.edge[std::size_t(e.idx())];
      if (!(s >= 0)) {  // NaN too
        const auto h = mesh.halfedge_handle(e, 0);
        throw InputError("edge " + std::to_string(e.idx()) + " (vertices " +
                         std::to_string(mesh.from_vertex_handle(h).idx()) + " - " +
                         std::to_string(mesh.to_vertex_handle(h).idx()) + ") has sharpness " +
                         std::to_string(s) + ": sharpness is 0 (smooth) or more (10 or more: infinitely sharp)");
      }
    }
  }
  if (has<OpenMesh::VertexHandle, float>(mesh, kCornerProperty)) {
    auto p = OpenMesh::getProperty<OpenMesh::VertexHandle, float>(m, kCornerProperty);
    f.vertex.resize(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
      const float s = p[v];
      if (!(s >= 0))
        throw MeshElementError(MeshElementError::Element::vertex, v.idx(),
                               "vertex " + std::to_string(v.idx()) + " has corner sharpness " +
                                   std::to_string(s) + ": sharpness is 0 (smooth) or more");
      f.vertex[std::size_t(v.idx())] = s;
    }
  }
  f.boundary = stored_boundary_rule(mesh);
  f.crease_method = stored_rule<CreaseMethod>(mesh, kCreaseMethodProperty, 1).value_or(CreaseMethod::uniform);
  f.triangles = stored_rule<TriangleRule>(mesh, kTriangleRuleProperty, 1).value_or(TriangleRule::catmark);
  return f;
}

void remove_sharp_features(Mesh& mesh) {
  if (has<OpenMesh::EdgeHandle, float>(mesh, kSharpnessProperty)) {
    OpenMesh::EPropHandleT<float> p;
    mesh.get_property_handle(p, kSharpnessProperty);
    mesh.remove_property(p);
  }
  if (has<OpenMesh::VertexHandle, float>(mesh, kCornerProperty)) {
    OpenMesh::VPropHandleT<float> p;
    mesh.get_property_handle(p, kCornerProperty);
    mesh.remove_property(p);
  }
  for (const char* name : {kBoundaryRuleProperty, kCreaseMethodProperty, kTriangleRuleProperty})
    if (has<void, int>(mesh, name)) {
      OpenMesh::MPropHandleT<int> p;
      mesh.get_property_handle(p, name);
      mesh.remove_property(p);
    }
}

void write_sharp_features(Mesh& mesh, SharpFeatures f) {
  remove_sharp_features(mesh);
  bool edge_sharp = false, vertex_sharp = false;
  for (float s : f.edge) edge_sharp |= s != 0;
  for (float s : f.vertex) vertex_sharp |= s != 0;
  if (edge_sharp) {
    if (f.edge.size() != mesh.n_edges()) throw std::logic_error("write_sharp_features: one sharpness per edge");
    OpenMesh::EPropHandleT<float> p;
    mesh.add_property(p, kSharpnessProperty);
    mesh.property(p).set_persistent(true);
    mesh.property(p).data_vector() = std::move(f.edge);
  }
  if (vertex_sharp) {
    if (f.vertex.size() != mesh.n_vertices()) throw std::logic_error("write_sharp_features: one sharpness per vertex");
    OpenMesh::VPropHandleT<float> p;
    mesh.add_property(p, kCornerProperty);
    mesh.property(p).set_persistent(true);
    mesh.property(p).data_vector() = std::move(f.vertex);
  }
  if (f.boundary) set_mesh_int(mesh, kBoundaryRuleProperty, int(*f.boundary));
  if (f.crease_method != CreaseMethod::uniform)
    set_mesh_int(mesh, kCreaseMethodProperty, int(f.crease_method));
  if (f.triangles != TriangleRule::catmark) set_mesh_int(mesh, kTriangleRuleProperty, int(f.triangles));
}

}  // namespace nurbsub
