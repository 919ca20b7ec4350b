#pragma once
// Pictures: SVG plots of curve subdivision (the control polygon of every level over the exact
// curve), and SVG or PNG pictures of surfaces and meshes (the control net of every level, side
// by side). The surface pictures are built once as a list of shapes and then written as SVG or
// rendered by cairo (png_cairo.cpp, optional: NURBSUB_WITH_CAIRO), so both show the same thing.
#include <string>
#include <vector>

#include "nurbsub/kernel/curve.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub {

// An SVG document showing each level's control polygon (one <polyline> per level, with its
// points, in its own colour, listed in a legend as "level k: N points") and `exact` sampled at
// `samples` + 1 parameters over its domain (one <path>). Points are projected to (x, y): a 3D
// curve is seen from above, a 1D one lies on the x axis. The view fits the data with a margin.
// Throws UsageError if samples < 2.
std::string curve_levels_svg(const std::vector<Curve>& levels, const Curve& exact, int samples);

struct NetPictureOptions {
  // Isolines of the exact surface (levels.front(), the limit of every level), drawn over each
  // level: this many at equal parameter steps per direction, from the domain's start to its end
  // (periodic: over one period). 0 draws none.
  int isolines = 0;
  int isoline_samples = 96;  // points along each isoline, at least 2
  // Faces filled by knot-interval area h_u * h_v on a logarithmic colour scale (light: small,
  // dark: large) and faces of a zero-length strip (h_u or h_v = 0) in red; else light grey.
  bool colour_by_interval = true;
};

// The control net of each level, one panel per level from left to right, each titled
// "level k: nu x nv points", all at one scale so that the levels can be compared, with a legend
// of the colours. The view is fixed: 3D points are seen from the direction (1, 1, 1) towards the
// origin with z up (isometric: screen x = (y - x) / sqrt 2, screen y = (2z - x - y) / sqrt 6),
// faces painted from the farthest to the nearest; 2D points from above (x right, y up); 1D
// points on the x axis. One <polygon class="face"> per face of the net (a face of a periodic
// direction closes the net), one <polyline class="isoline"> per isoline and panel.
//
// A face's knot intervals: along an odd-degree direction the interval of the net edges it lies
// between (docs/formats-mesh.md, "Which interval goes where"); along an even-degree direction,
// whose intervals sit on points, the mean of its two points' intervals.
// Throws UsageError for no levels or isoline_samples < 2, InputError for an invalid surface.
std::string surface_levels_svg(const std::vector<Surface>& levels, const NetPictureOptions& opt = {});

// The same picture as a PNG file (its bytes), `pixels` wide, through cairo. Throws UsageError in
// a build without cairo (png_available() false) or for a width outside 16..16384.
std::string surface_levels_png(const std::vector<Surface>& levels, int pixels,
                               const NetPictureOptions& opt = {});
bool png_available();

}  // namespace nurbsub
