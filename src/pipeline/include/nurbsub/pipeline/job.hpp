#pragma once
// One subdivision job, document to document, as the CLI runs it: the resource check before
// anything is allocated, the levels (grid meshes through the grid path, subdivide_mesh; other
// meshes through the quad-mesh path, subdivide_quad_mesh; models through the curve and surface
// kernels), and validation of the result against what the input's topology promises (closed
// where the input is closed, the same Euler characteristic and boundary loops).
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/resources/resources.hpp"
#include "nurbsub/kernel/level.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/validate/validate_mesh.hpp"

namespace nurbsub {

struct JobOptions {
  int levels = 1;
  LevelOptions level;
  int threads = 1;        // surfaces, grid meshes, the quad-mesh path: the result is the same for any number
  MeshDefaults defaults;  // meshes without knot data: these degrees, uniform intervals
  // The quad-mesh path: the rule at extraordinary vertices (null: default_ev_rule(degree),
  // catmull-clark at degree 3, unmodified otherwise).
  std::shared_ptr<const EvRule> ev_rule;
  bool validate = true;   // surfaces and meshes: validate the result's mesh (CGAL)
  // With `validate`: the result's mesh is validated on a thread of its own, started as the job
  // returns (JobResult::pending), so that the caller can write the result meanwhile and keep it
  // only once it passed. Otherwise the job validates before it returns.
  bool validate_beside = false;
  bool check_self_intersections = false;
  // Refuse jobs whose output has more control points than this; default: what fits in the
  // memory available when the job starts.
  std::optional<double> max_points;
  // A surface model's result handed back as its mesh (the one validated, so that a mesh output
  // does not build it twice).
  bool result_as_mesh = false;
  // Surfaces and grid meshes: also hand back the grid surface of every level (levels 0 ..
  // levels), for pictures that show the levels side by side.
  bool keep_surface_levels = false;
  // Called as each phase starts ("subdivide" once per level, then "validate").
  std::function<void(const char* phase, int level, int levels)> progress;
};

// A validation running on a thread of its own (JobOptions::validate_beside). The thread only
// reads the mesh (validate_mesh_read_only), so the mesh can be written meanwhile; a mesh the
// plain scan does not find valid is validated again by wait(), on the caller's thread, to name
// its defects. The mesh is kept alive until the thread is done; the destructor waits for it.
class PendingValidation {
 public:
  PendingValidation(std::shared_ptr<const Mesh> mesh, const ValidationOptions& v, bool quads,
                    std::string source);
  ~PendingValidation();
  PendingValidation(const PendingValidation&) = delete;
  PendingValidation& operator=(const PendingValidation&) = delete;

  // The report, once the check is done: throws ValidationError, as run_job would, when the mesh
  // failed, or the check's own exception.
  const ValidationReport& wait();
  // How long the check took on its thread (after wait()).
  double seconds() const { return seconds_; }

 private:
  void run() noexcept;

  std::shared_ptr<const Mesh> mesh_;
  ValidationOptions options_;
  bool quads_;
  std::string source_;
  std::optional<ValidationReport> report_;
  std::exception_ptr error_;
  double seconds_ = 0;
  std::thread thread_;
};

struct JobResult {
  Document result;
  std::vector<Curve> curve_levels;          // a curve's control polygon at levels 0 .. levels
  std::vector<Surface> surface_levels;      // with keep_surface_levels: the grids at levels 0 .. levels
  std::optional<ValidationReport> report;   // when validated (notes included)
  std::shared_ptr<PendingValidation> pending;  // with validate_beside: the validation under way
};

// What the topology of a mesh promises every subdivision of it: closed exactly where it is
// closed, the same Euler characteristic and number of boundary loops.
ValidationOptions topology_expectations(const Mesh& input);

// check_resources for a job's options.
void check_resources(const Document& input, const JobOptions& opt);

// validate_mesh; with `quads` false a face that is not a quad is a note, not a failure (polygon
// meshes, and the even-degree dual scheme, which makes an n-gon around each extraordinary
// vertex of valence n).
ValidationReport validate_mesh_faces(const Mesh& mesh, const ValidationOptions& v, bool quads);

// What a grid surface's topology (open rectangle, tube, torus) promises its control mesh.
ValidationOptions grid_expectations(const Surface& s);

// Runs the job. Throws InputError (located in the input file), ResourceError, ValidationError
// (the report's summary) as the CLI reports them.
JobResult run_job(Document input, const JobOptions& opt);

}  // namespace nurbsub
