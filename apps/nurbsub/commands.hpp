#pragma once
// The subcommands of `nurbsub`, as functions the executable's argument parser calls.
#include <optional>
#include <string>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/kernel/level.hpp"

namespace nurbsub::cli {

struct SubdivideArgs {
  std::string input, output;
  int levels = 1;
  LevelOptions level;
  ReadOptions read;
  bool validate = true;
  bool check_self_intersections = false;
  bool force = false;
  bool freeform = false;  // write .obj as free-form geometry
  bool timings = false;   // print per-phase times on stderr
  std::optional<double> max_points;
  int threads = 1;        // for surfaces: planning and the tensor pass
};

int run_subdivide(const SubdivideArgs& a);
int run_convert(const std::string& in, const std::string& out, const ReadOptions& r, bool force,
                bool freeform);
int run_info(const std::string& in, const ReadOptions& r);
int run_validate(const std::string& in, const ReadOptions& r, bool self_intersections);
int run_evaluate(const std::string& in, const std::string& out, Index su, Index sv,
                 const ReadOptions& r, bool force);

}  // namespace nurbsub::cli
