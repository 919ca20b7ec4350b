#pragma once
// Validity checks for output meshes. A plain linear scan of the OpenMesh mesh decides and
// measures every check (CGAL's polygon-mesh validity conditions included) without copying it; a
// mesh it does not find valid goes through CGAL's checks (BGL adaptors on the mesh itself), which
// name the defects. CGAL also runs the self-intersection test. No CGAL header is visible here
// (all of CGAL lives in validate_mesh.cpp).
//
// Element ids in reports are OpenMesh indices (FaceHandle/VertexHandle/EdgeHandle::idx()).
// The mesh should have no deleted-but-not-collected elements (call garbage_collection() first);
// deleted elements are skipped, but the ids are those of the uncollected arrays.
//
// validate_mesh() reads the mesh only, but on a mesh with isolated vertices the manifold check
// (CGAL PMP) attaches a temporary property to it while it runs: do not validate the same Mesh
// object from two threads at once. On large meshes the scan itself uses two threads.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

struct ValidationOptions {
  bool check_self_intersections = false;  // needs NURBSUB_WITH_PMP; otherwise a note "not available"
  // The multiplicity policy can make degenerate faces on purpose. When true, zero-area faces are a
  // note instead of a failure, and the self-intersection check identifies coincident vertices (so
  // faces that meet through a collapsed face are adjacent, not intersecting).
  bool allow_zero_area = false;
  std::optional<bool> expect_closed = std::nullopt;  // closed exactly where the input is closed
  std::optional<int> expect_euler = std::nullopt;    // Euler characteristic unchanged
  std::optional<int> expect_boundary_loops = std::nullopt;
  // Threads of the scan on large meshes: 0 for two where the machine has them, 1 for one (a
  // validation that runs beside other work).
  int threads = 0;
};

struct ValidationIssue {
  std::string check;          // the check's name, e.g. "zero-area faces"
  std::string message;
  std::vector<int> elements;  // element ids, of the kind named by `kind`
  // "face", "vertex", "edge", or "face pair" (then `elements` holds pairs a0,b0,a1,b1,...).
  std::string kind = {};
};

struct ValidationReport {
  std::vector<std::string> passed;         // names of checks that passed
  std::map<std::string, std::string> details;  // what a passed check found, e.g. "open, as expected"
  std::vector<ValidationIssue> failures;
  std::vector<ValidationIssue> notes;      // e.g. zero-area faces allowed by the policy
  bool ok() const;                         // no failures
  // One line per check outcome, in check order, with element ids (the first 10, then
  // "and N more"). Lines start with "ok  ", "FAIL" or "note".
  std::string summary() const;
};

// Names of the checks, in the order they run (also the order of summary()).
inline constexpr const char* kCheckValidPolygonMesh = "valid polygon mesh";
inline constexpr const char* kCheckFiniteCoordinates = "finite coordinates";
inline constexpr const char* kCheckAllQuads = "all quads";
inline constexpr const char* kCheckManifold = "manifold";
inline constexpr const char* kCheckClosed = "closed";
inline constexpr const char* kCheckEuler = "euler";
inline constexpr const char* kCheckBoundaryLoops = "boundary loops";
inline constexpr const char* kCheckZeroArea = "zero-area faces";
inline constexpr const char* kCheckSelfIntersections = "self-intersections";

// Relative tolerance of the zero-area check: a face is zero-area when the norm of its vector
// area is exactly 0 or below kZeroAreaRelTol * (bounding-box diagonal)^2.
inline constexpr double kZeroAreaRelTol = 1e-14;

ValidationReport validate_mesh(const Mesh& mesh, const ValidationOptions& opt = {});

// validate_mesh for a mesh that other threads may be reading meanwhile (a writer, say): the same
// report when the plain scan finds the mesh a valid polygon mesh, and then the mesh is only read;
// nullopt when it does not, because the element-by-element path that names the defects may
// attach a temporary property: call validate_mesh once nothing else reads the mesh.
std::optional<ValidationReport> validate_mesh_read_only(const Mesh& mesh, const ValidationOptions& opt = {});

int euler_characteristic(const Mesh& mesh);  // V - E + F (isolated vertices count)
int boundary_loop_count(const Mesh& mesh);   // cycles of border halfedges

// Throws ValidationError (exit code 4) with report.summary() when !report.ok().
void require_valid(const ValidationReport& report);

// True when the library was built with NURBSUB_WITH_PMP (self-intersection check available).
bool self_intersection_check_available();

}  // namespace nurbsub
