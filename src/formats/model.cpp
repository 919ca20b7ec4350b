#include "nurbsub/formats/model.hpp"

#include <sstream>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/formats/obj_freeform.hpp"

namespace nurbsub {

int dimension(const Model& m) {
  return is_curve(m) ? std::get<Curve>(m).points.dim : std::get<Surface>(m).points.dim;
}

bool rational(const Model& m) {
  return is_curve(m) ? std::get<Curve>(m).rational() : std::get<Surface>(m).rational();
}

Index point_count(const Model& m) {
  if (is_curve(m)) return std::get<Curve>(m).points.count;
  const Grid& g = std::get<Surface>(m).points;
  return g.nu * g.nv;
}

std::string describe(const Model& m) {
  std::ostringstream s;
  if (const Curve* c = std::get_if<Curve>(&m)) {
    s << "curve: " << describe(c->knots);
  } else {
    const Surface& f = std::get<Surface>(m);
    s << "surface: u " << describe(f.u) << "; v " << describe(f.v);
  }
  s << ", " << dimension(m) << "D" << (rational(m) ? ", rational" : "");
  return s.str();
}

void validate(const Model& m, const std::string& what, bool check_multiplicity) {
  if (const Curve* c = std::get_if<Curve>(&m))
    validate(*c, what, check_multiplicity);
  else
    validate(std::get<Surface>(m), what, check_multiplicity);
}

Model load_model(const std::string& path) {
  std::string text = read_file(path);
  if (looks_like_obj_freeform(text)) return read_obj_freeform(text, path);
  return read_json_model(text, path);
}

}  // namespace nurbsub
