#pragma once
// Wavefront OBJ free-form geometry, the B-spline subset: `cstype [rat] bspline`, `deg`, `v`,
// `curv` / `surf` with `parm u` / `parm v` and `end`. See docs/formats-json.md for what is read,
// what is written and the conventions (control points u fastest, full knot vectors).
#include <string>

#include "nurbsub/formats/model.hpp"

namespace nurbsub {

// True if the text has a `cstype` statement, i.e. it is meant as OBJ free-form geometry.
bool looks_like_obj_freeform(const std::string& text);

// The one curve or surface in the file (3D points; rational if `cstype rat bspline`).
// Other statements (faces, normals, groups, materials, trimming loops...) are skipped.
// Throws InputError naming `source_name` and the line for anything malformed, including a
// second curve or surface: one file holds one model.
Model read_obj_freeform(const std::string& text, const std::string& source_name);

// The model as OBJ free-form text, coordinates in shortest round-trip form. Periodic directions
// are written unwrapped as the equivalent open (unclamped) B-spline over one period, reusing
// the vertices cyclically. Points of fewer than 3 coordinates are padded with zeros; more than
// 3 throw InputError, as OBJ vertices cannot hold them.
std::string write_obj_freeform(const Model& model);

}  // namespace nurbsub
