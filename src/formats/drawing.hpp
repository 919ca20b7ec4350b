#pragma once
// A picture as a list of shapes in drawing units (y down), rendered as SVG text (svg.cpp) or as
// PNG pixels (png_cairo.cpp), so that both outputs show the same thing.
#include <string>
#include <vector>

namespace nurbsub::drawing {

struct XY {
  double x = 0, y = 0;
};

struct Shape {
  enum Kind { polygon, polyline, circle, text } kind = polyline;
  std::string role;              // SVG class: "face", "net", "isoline", "legend", "title"...
  std::vector<XY> points;        // polygon/polyline vertices; circle/text: its centre/anchor
  std::string fill = "none";     // "#rrggbb" or "none"
  std::string stroke = "none";   // "#rrggbb" or "none"
  double stroke_width = 1.0;
  double opacity = 1.0;
  double radius = 0;             // circle
  std::string label;             // text
  double font_size = 20;         // text
};

struct Scene {
  double width = 0, height = 0;  // drawing units
  std::string title;             // SVG <title>
  std::vector<Shape> shapes;     // painted in order
};

// A colour "#rrggbb" as components in 0..1; false if malformed.
bool parse_colour(const std::string& c, double rgb[3]);

std::string to_svg(const Scene& scene);
// PNG file bytes, `pixels` wide (height in proportion). Throws UsageError without cairo.
std::string to_png(const Scene& scene, int pixels);
bool png_supported();

}  // namespace nurbsub::drawing
