// ValidationReport formatting and the small public helpers that need no CGAL.
#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string_view>

#include "plain_checks.hpp"
#include "nurbsub/validate/validate_mesh.hpp"

namespace nurbsub {
namespace {

constexpr std::size_t kMaxListed = 10;

std::string plural(std::string_view kind) {
  if (kind.empty()) return "elements";
  if (kind == "vertex") return "vertices";
  return std::string(kind) + "s";
}

std::string format_elements(const ValidationIssue& issue) {
  if (issue.elements.empty()) return {};
  std::ostringstream s;
  const bool pairs = issue.kind == "face pair";
  const std::size_t step = pairs ? 2 : 1;
  const std::size_t count = issue.elements.size() / step;
  s << " [" << plural(issue.kind) << " ";
  for (std::size_t i = 0; i < std::min(count, kMaxListed); ++i) {
    if (i) s << ", ";
    if (pairs)
      s << '(' << issue.elements[2 * i] << ',' << issue.elements[2 * i + 1] << ')';
    else
      s << issue.elements[i];
  }
  if (count > kMaxListed) s << " and " << (count - kMaxListed) << " more";
  s << ']';
  return s.str();
}

}  // namespace

bool ValidationReport::ok() const { return failures.empty(); }

std::string ValidationReport::summary() const {
  // Order: the known checks in run order, then any other names in order of appearance.
  std::vector<std::string> order = {kCheckValidPolygonMesh, kCheckFiniteCoordinates, kCheckAllQuads,
                                    kCheckManifold,         kCheckClosed,            kCheckEuler,
                                    kCheckBoundaryLoops,    kCheckZeroArea,          kCheckSelfIntersections};
  auto add_name = [&](const std::string& n) {
    if (std::find(order.begin(), order.end(), n) == order.end()) order.push_back(n);
  };
  for (const auto& n : passed) add_name(n);
  for (const auto& i : failures) add_name(i.check);
  for (const auto& i : notes) add_name(i.check);

  std::ostringstream s;
  for (const auto& name : order) {
    if (std::find(passed.begin(), passed.end(), name) != passed.end()) {
      s << "ok   " << name;
      if (auto d = details.find(name); d != details.end()) s << ": " << d->second;
      s << '\n';
    }
    for (const auto& i : failures)
      if (i.check == name) s << "FAIL " << name << ": " << i.message << format_elements(i) << '\n';
    for (const auto& i : notes)
      if (i.check == name) s << "note " << name << ": " << i.message << format_elements(i) << '\n';
  }
  return s.str();
}

void require_valid(const ValidationReport& report) {
  if (!report.ok()) throw ValidationError("mesh validation failed:\n" + report.summary());
}

int euler_characteristic(const Mesh& mesh) {
  using namespace validate_detail;
  return count_vertices(mesh) - count_edges(mesh) + count_faces(mesh);
}

int boundary_loop_count(const Mesh& mesh) {
  return static_cast<int>(validate_detail::boundary_loop_representatives(mesh).size());
}

}  // namespace nurbsub
