#pragma once
// What a model file holds: one curve or one tensor-product surface.
#include <string>
#include <variant>

#include "nurbsub/kernel/curve.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub {

using Model = std::variant<Curve, Surface>;

inline bool is_curve(const Model& m) { return std::holds_alternative<Curve>(m); }
inline bool is_surface(const Model& m) { return std::holds_alternative<Surface>(m); }

// Coordinates per control point (without the weight).
int dimension(const Model& m);
bool rational(const Model& m);
// Number of control points (nu * nv for a surface).
Index point_count(const Model& m);

// One line for logs and reports, e.g. "curve: degree 3, open, 8 points, 2D, rational".
std::string describe(const Model& m);

// The kernel's checks for whichever the model holds; throws InputError naming `what`.
void validate(const Model& m, const std::string& what = "model", bool check_multiplicity = true);

// Reads a model file in either format: OBJ free-form if the text has a `cstype` statement,
// JSON otherwise. Throws IoError if the file cannot be read, InputError if it is malformed.
Model load_model(const std::string& path);

}  // namespace nurbsub
