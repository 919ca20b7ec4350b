#pragma once
// The OpenMesh mesh type used everywhere: polygonal, array kernel, double-precision points
// (OpenMesh's default traits are float).
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

namespace nurbsub {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using Mesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;

}  // namespace nurbsub
