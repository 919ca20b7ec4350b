#pragma once
// Text producers for the analysis (the caller writes them, e.g. with formats' write_output):
// MatrixMarket, the `nurbsub analyze --json` and `nurbsub tune --json` objects, and the
// characteristic map as SVG and OBJ.
#include <string>

#include "nurbsub/analysis/characteristic_map.hpp"
#include "nurbsub/analysis/subdivision_matrix.hpp"
#include "nurbsub/analysis/tune.hpp"

namespace nurbsub {

// "%%MatrixMarket matrix coordinate real general", 1-based, every nonzero, 17 digits.
std::string matrix_market(const SubdivisionMatrix& m);
// {"degree","valence","rule","size","eigenvalues","lambda","mu0","mu2",
//  "characteristic_map":{"regular","injective"},"limit_stencil":{"center","edge","face"}, ...}
// (docs/analysis.md lists every key).
// `patches` (odd degree): the check of the map itself, which "characteristic_map" then reports
// (the net's check goes under "net"); null: the net's check (even degree).
std::string analysis_json(const SubdivisionMatrix& m, const EvSpectrum& sp, const LimitStencil& ls,
                          const CharacteristicMap& cm, const PatchCheck* patches = nullptr);
std::string analysis_text(const SubdivisionMatrix& m, const EvSpectrum& sp, const LimitStencil& ls,
                          const CharacteristicMap& cm, const PatchCheck* patches = nullptr);
// A boundary vertex's matrix: {"degree","faces","edges","boundary","rule","rings","size",
// "eigenvalues","curve_eigenvalues","interior_eigenvalues","lambda_interior","max_imag",
// "checks":{"row_sum_error","outside_weight","curve_coupling"}}, and the same as text.
std::string boundary_analysis_json(const SubdivisionMatrix& m, const BoundarySpectrum& bs);
std::string boundary_analysis_text(const SubdivisionMatrix& m, const BoundarySpectrum& bs);
std::string tune_json(const TuneOptions& opt, const TuneResult& r);
std::string tune_text(const TuneOptions& opt, const TuneResult& r);
std::string characteristic_map_svg(const CharacteristicMap& cm);
std::string characteristic_map_obj(const CharacteristicMap& cm);

}  // namespace nurbsub
