#pragma once
// CAD interchange: exact B-spline curves and surfaces in STEP (ISO 10303-21, AP214) and IGES 5.3
// files, through OCCT's data exchange. All OCCT code is in cad_occt.cpp; a build without OCCT
// (NURBSUB_WITH_OCCT off) has the same functions, which then throw UsageError saying so
// (cad_format_of and cad_available work in every build). What maps to what: docs/cad.md.
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/formats/model.hpp"

namespace nurbsub {

enum class CadFormat { step, iges };

// By extension, in any case: .step/.stp, .iges/.igs; nullopt for anything else.
std::optional<CadFormat> cad_format_of(const std::string& path);

// Whether this build reads and writes STEP and IGES (it was built with OCCT).
bool cad_available();

// One curve or surface entity of a file, as `nurbsub info` lists them.
struct CadEntity {
  int index = 0;           // 1-based, in file order: the number read_cad_model (--entity) takes
  std::string label;       // where it is in the file: "#17" (STEP instance), "DE 5" (IGES directory entry)
  std::string type;        // the file's type: "B_SPLINE_SURFACE_WITH_KNOTS", "IGES 128 (B-spline surface)"
  bool surface = false;    // a surface, else a curve
  bool supported = false;  // read_cad_model reads it
  std::string detail;      // supported: describe() of the model it gives; else why it is refused
};

// Every curve and surface entity of the file, supported or not, in file order. Throws IoError
// if the file cannot be read, InputError (naming the file and the line or entity) if it is
// malformed.
// `format` overrides the extension (a STEP file named otherwise).
std::vector<CadEntity> list_cad_entities(const std::string& path, std::optional<CadFormat> format = std::nullopt);

// The model of entity `entity` (an index from list_cad_entities). With 0: the file's only
// B-spline surface, or, if it has none, its only B-spline curve; any other file needs an index
// (InputError saying how many there are). A B-spline's knots, multiplicities and weights are
// read as they are; a direction flagged closed (STEP) or periodic (IGES) whose data is one
// period unrolled is read back as periodic. Throws InputError naming the file and entity for a
// refused or inconsistent entity.
Model read_cad_model(const std::string& path, int entity = 0, std::optional<CadFormat> format = std::nullopt);

// Writes the model as one exact B-spline curve (an edge) or surface (a face) to a .step/.stp
// or .iges/.igs file, through the atomic writer, reals with 17 significant digits. Periodic
// directions are written as OCCT writes periodic B-splines: one period unrolled, flagged closed
// (STEP) or periodic (IGES). Points have at most 3 coordinates (fewer are padded with zeros);
// more, or knots OCCT cannot hold (multiplicity above the degree inside), throw InputError.
void write_cad_model(const std::string& path, const Model& model);

// The text write_cad_model writes, for a file of `format` (`name` goes into errors and the STEP
// header's file name); for writers that choose their own destination (standard output).
std::string cad_text(const Model& model, CadFormat format, const std::string& name);

}  // namespace nurbsub
