// Every catmark shape of OpenSubdiv's regression suite (regression/shapes/catmark_*.h of the
// OpenSubdiv 3.5.0 that Debian packages; fetched by .ci/install-deps, not vendored) subdivided
// two levels at degree 3 by subdivide_quad_mesh and by OpenSubdiv's Far (uniform refinement,
// PrimvarRefinerReal<double>) with the shape's creases, corners, boundary rule, crease method
// and triangle rule: the two point sets agree to 1e-12 of the bounding-box diagonal. Shapes out
// of scope are skipped with their reason: non-manifold (detected), holes, hierarchical edits,
// interpolateboundary 0. Degrees 5 and 7: every shape in scope is accepted but the one asking for
// the degree-3 smooth triangle rule.
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "osd_oracle.hpp"

#ifndef NURBSUB_OSD_SHAPES_DIR
#error "NURBSUB_OSD_SHAPES_DIR must be defined (tests/quad/CMakeLists.txt)"
#endif

namespace nurbsub::test {
namespace {

constexpr int kLevels = 2;

struct Classified {
  osd::Shape shape;
  std::string skip;  // empty: in scope
};

std::vector<Classified> all_shapes() {
  const std::filesystem::path dir = NURBSUB_OSD_SHAPES_DIR;
  std::vector<Classified> out;
  if (!std::filesystem::is_directory(dir)) {
    ADD_FAILURE() << "OpenSubdiv's regression shapes are not at " << dir
                  << ": run .ci/install-deps (it downloads Debian's opensubdiv_3.5.0.orig.tar.xz, "
                     "checks its sha256 and extracts regression/shapes/ there; "
                     "or point -DNURBSUB_OSD_SHAPES_DIR at a copy)";
    return out;
  }
  for (const auto& h : osd::catmark_headers(dir)) {
    Classified c{osd::load_shape(h), {}};
    if (!c.shape.out_of_scope.empty()) {
      for (const auto& r : c.shape.out_of_scope) c.skip += (c.skip.empty() ? "" : ", ") + r;
    } else if (c.shape.problems.empty()) {
      // Our detector decides; OpenSubdiv's own tags must agree where it finds the shape manifold.
      const std::string nm = osd::nonmanifold_reason(c.shape.c.points.size(), c.shape.c.faces);
      const int osd_nm = osd::osd_nonmanifold_count(c.shape.c);
      if (!nm.empty())
        c.skip = "non-manifold: " + nm + (osd_nm ? "" : " (OpenSubdiv tags nothing non-manifold; OpenMesh cannot hold it)");
      else if (osd_nm)
        c.shape.problems.push_back("manifold by our check, but OpenSubdiv tags " + std::to_string(osd_nm) +
                                   " vertices and edges non-manifold");
    }
    out.push_back(std::move(c));
  }
  return out;
}

TEST(OsdShapes, CatmarkShapesAtDegree3EqualOpenSubdiv) {
  const std::vector<Classified> shapes = all_shapes();
  if (shapes.empty()) return;
  int in_scope = 0, accepted = 0, equal = 0;
  std::ostringstream table;
  for (const Classified& s : shapes) {
    table << std::left << std::setw(30) << s.shape.name << " ";
    if (!s.shape.problems.empty()) {
      ++in_scope;
      ADD_FAILURE() << s.shape.name << ": the shape parser could not read: " << s.shape.problems[0];
      table << "UNREADABLE " << s.shape.problems[0] << "\n";
      continue;
    }
    if (!s.skip.empty()) {
      table << "skipped: " << s.skip << "\n";
      continue;
    }
    ++in_scope;
    Mesh mesh;
    try {
      mesh = osd::mesh_of(s.shape.c);
    } catch (const InputError& e) {
      ADD_FAILURE() << s.shape.name << ": mesh_from_polygons refused a manifold shape: " << e.what();
      table << "MESH REFUSED " << e.what() << "\n";
      continue;
    }
    const std::vector<P3> reference = osd::osd_points(s.shape.c, kLevels);
    Mesh out;
    try {
      out = subdivide_quad_mesh(mesh, osd::options(kLevels, 3));
    } catch (const InputError& e) {
      ADD_FAILURE() << s.shape.name << ": refused: " << e.what();
      table << "REFUSED " << e.what() << "\n";
      continue;
    }
    ++accepted;
    const double tol = 1e-12 * bbox_diagonal(reference);
    const osd::SetMatch m = osd::match_point_sets(points_of(out), reference, tol);
    if (m.ok) {
      ++equal;
      table << "equal (" << reference.size() << " points, largest distance " << m.max_dist << ")\n";
    } else {
      ADD_FAILURE() << s.shape.name << ": differs from OpenSubdiv: " << m.why;
      table << "DIFFERS " << m.why << "\n";
    }
  }
  std::cout << table.str();
  const std::string summary = "catmark shapes: " + std::to_string(shapes.size()) + " total, " +
                              std::to_string(in_scope) + " in scope, " + std::to_string(accepted) +
                              " accepted, " + std::to_string(equal) + " equal to OpenSubdiv";
  std::cout << summary << "\n";
  RecordProperty("summary", summary);
  EXPECT_EQ(equal, in_scope) << summary;
  EXPECT_GT(in_scope, 40) << "fewer shapes in scope than expected: " << summary;
}

// Degrees 5 and 7 have no OpenSubdiv counterpart: every shape in scope, with its boundary rule,
// creases and corners, is taken (a shape asking for TRI_SUB_SMOOTH, a degree-3 rule, is refused
// saying so) (the rules for sharp features exist at every odd
// degree, walls.hpp) and gives the refined topology's vertex count with finite points. What the
// boundary curves are is checked against the curve kernel elsewhere (walls_oracle_test.cpp).
TEST(OsdShapes, CatmarkShapesAtDegrees5And7AreTaken) {
  const std::vector<Classified> shapes = all_shapes();
  if (shapes.empty()) return;
  for (int degree : {5, 7}) {
    int in_scope = 0, accepted = 0, refused_smooth_triangles = 0;
    for (const Classified& s : shapes) {
      if (!s.skip.empty() || !s.shape.problems.empty()) continue;
      Mesh mesh;
      try {
        mesh = osd::mesh_of(s.shape.c);
      } catch (const InputError&) {
        continue;  // reported by the degree-3 test
      }
      ++in_scope;
      const std::string what = s.shape.name + " at degree " + std::to_string(degree);
      if (s.shape.c.triangles == TriangleRule::smooth) {
        // TRI_SUB_SMOOTH is a degree-3 rule: refused at other degrees, saying so.
        ++refused_smooth_triangles;
        try {
          (void)subdivide_quad_mesh(mesh, osd::options(kLevels, degree));
          ADD_FAILURE() << what << ": the smooth triangle rule was taken at degree " << degree;
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("is a degree-3 rule"), std::string::npos) << e.what();
        }
        continue;
      }
      try {
        const Mesh out = subdivide_quad_mesh(mesh, osd::options(kLevels, degree));
        ++accepted;
        const std::vector<P3> pts = points_of(out);
        EXPECT_EQ(pts.size(), osd::osd_points(s.shape.c, kLevels).size())
            << what << ": not the refined topology's vertex count";
        for (const P3& p : pts)
          ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) << what;
      } catch (const InputError& e) {
        ADD_FAILURE() << what << ": refused: " << e.what();
      }
    }
    std::cout << "degree " << degree << ": " << in_scope << " shapes in scope, " << accepted << " accepted, "
              << refused_smooth_triangles << " refused for the degree-3 smooth triangle rule\n";
    EXPECT_EQ(accepted + refused_smooth_triangles, in_scope);
    EXPECT_LE(refused_smooth_triangles, 2);
    EXPECT_GT(in_scope, 40);
  }
}

}  // namespace
}  // namespace nurbsub::test
