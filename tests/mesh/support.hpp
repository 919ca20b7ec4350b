#pragma once
// Helpers shared by the mesh tests: temporary files, error messages, random surfaces, meshes
// built from face lists, bit-exact comparison of surfaces.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/mesh_types.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub::test {

inline std::string data_path(const std::string& file) {
  return std::string(NURBSUB_DATA_DIR) + "/" + file;
}

// A fresh directory, removed with everything in it at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "nurbsub-mesh-test-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of the error of type E that `f` throws; a test failure if it throws none.
template <class E, class F>
std::string thrown_message(F&& f, const char* expected) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an " << expected;
  return "";
}

template <class F>
std::string input_error(F&& f) {
  return thrown_message<InputError>(f, "InputError");
}

template <class F>
std::string io_error(F&& f) {
  return thrown_message<IoError>(f, "IoError");
}

#define EXPECT_CONTAINS(text, part)                                                   \
  EXPECT_NE(std::string(text).find(part), std::string::npos)                          \
      << "message: " << (text) << "\nexpected to contain: " << (part)

inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

inline ::testing::AssertionResult same_direction(const Direction& a, const Direction& b,
                                                 const char* name) {
  if (a.degree != b.degree || a.periodic != b.periodic || !same_bits(a.origin, b.origin) ||
      a.intervals.size() != b.intervals.size())
    return ::testing::AssertionFailure()
           << name << ": header differs (" << describe(a) << " vs " << describe(b) << ")";
  for (std::size_t c = 0; c < a.intervals.size(); ++c)
    if (!same_bits(a.intervals[c], b.intervals[c]))
      return ::testing::AssertionFailure() << name << ": interval " << c << " differs ("
                                           << a.intervals[c] << " vs " << b.intervals[c] << ")";
  return ::testing::AssertionSuccess();
}

// Every field equal bit for bit.
inline ::testing::AssertionResult same_surface(const Surface& a, const Surface& b) {
  if (auto r = same_direction(a.u, b.u, "u"); !r) return r;
  if (auto r = same_direction(a.v, b.v, "v"); !r) return r;
  if (a.points.nu != b.points.nu || a.points.nv != b.points.nv || a.points.dim != b.points.dim)
    return ::testing::AssertionFailure() << "grid sizes differ";
  for (std::size_t k = 0; k < a.points.coords.size(); ++k)
    if (!same_bits(a.points.coords[k], b.points.coords[k]))
      return ::testing::AssertionFailure() << "coordinate " << k << " differs ("
                                           << a.points.coords[k] << " vs " << b.points.coords[k]
                                           << ")";
  if (a.weights.size() != b.weights.size())
    return ::testing::AssertionFailure() << "weight counts differ";
  for (std::size_t k = 0; k < a.weights.size(); ++k)
    if (!same_bits(a.weights[k], b.weights[k]))
      return ::testing::AssertionFailure() << "weight " << k << " differs";
  return ::testing::AssertionSuccess();
}

// Random knot data: positive intervals with full mantissas, clamped open ends, a random
// origin, now and then a zero-length interior interval (a double knot).
inline Direction random_direction(int degree, Index n, bool periodic, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> length(0.05, 3.0), origin(-10.0, 10.0);
  Direction d = Direction::uniform(degree, n, periodic, true);
  d.origin = origin(rng);
  const Index count = Index(d.intervals.size());
  for (Index c = 0; c < count; ++c)
    if (d.intervals[std::size_t(c)] != 0) d.intervals[std::size_t(c)] = length(rng);
  if (!periodic && degree >= 2 && n > degree + 2) d.intervals[std::size_t(degree + 1)] = 0.0;
  return d;
}

inline Surface random_surface(int du, int dv, Index nu, Index nv, bool pu, bool pv,
                              bool rational, unsigned seed) {
  std::mt19937_64 rng(seed);
  Surface s;
  s.u = random_direction(du, nu, pu, rng);
  s.v = random_direction(dv, nv, pv, rng);
  s.points = Grid(nu, nv, 3);
  std::uniform_real_distribution<double> coord(-100.0, 100.0), weight(0.25, 4.0);
  for (double& x : s.points.coords) x = coord(rng);
  if (rational) {
    s.weights.resize(std::size_t(nu * nv));
    for (double& w : s.weights) w = weight(rng);
  }
  validate(s, "random surface", false);
  return s;
}

// A mesh with `n` vertices (at distinct points) and the given faces (vertex indices).
inline Mesh mesh_from_faces(int n, const std::vector<std::vector<int>>& faces) {
  Mesh m;
  for (int v = 0; v < n; ++v) m.add_vertex(Mesh::Point(v, v * 0.5, 0.0));
  for (const auto& f : faces) {
    std::vector<Mesh::VertexHandle> h;
    for (int v : f) h.push_back(m.vertex_handle(unsigned(v)));
    if (!m.add_face(h).is_valid()) throw std::runtime_error("test mesh: add_face failed");
  }
  return m;
}

// Faces of an nu x nv grid, vertex i * nv + j, wrapping in periodic directions.
inline std::vector<std::vector<int>> grid_faces(int nu, int nv, bool pu, bool pv) {
  std::vector<std::vector<int>> faces;
  auto v = [&](int i, int j) { return (i % nu) * nv + j % nv; };
  for (int i = 0; i < (pu ? nu : nu - 1); ++i)
    for (int j = 0; j < (pv ? nv : nv - 1); ++j)
      faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
  return faces;
}

}  // namespace nurbsub::test
