#include "nurbsub/formats/svg.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"

namespace nurbsub {

namespace {

struct XY {
  double x, y;
};

XY project(const double* p, int dim) { return {p[0], dim >= 2 ? p[1] : 0.0}; }

// A qualitative palette that stays distinguishable on white (Tableau 10).
constexpr std::array<const char*, 10> kPalette = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                  "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                  "#bcbd22", "#17becf"};

// Drawing coordinates: the data's larger extent maps to kExtent units, so every width and size
// below is relative to the view, and two decimals resolve 1e-5 of the extent.
constexpr double kExtent = 1000.0;
constexpr double kPad = 40.0;
constexpr double kFont = 22.0;
constexpr double kRow = 30.0;

std::string fixed(double x) {
  char buf[48];
  auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed, 2);
  return std::string(buf, r.ptr);
}

class Canvas {
 public:
  Canvas(double min_x, double max_y, double scale, double top)
      : min_x_(min_x), max_y_(max_y), scale_(scale), top_(top) {}
  double X(double x) const { return kPad + (x - min_x_) * scale_; }
  double Y(double y) const { return top_ + kPad + (max_y_ - y) * scale_; }  // SVG y points down

 private:
  double min_x_, max_y_, scale_, top_;
};

std::vector<XY> polygon(const Curve& c) {
  std::vector<XY> p;
  for (Index i = 0; i < c.points.count; ++i) p.push_back(project(c.points.point(i), c.points.dim));
  if (c.knots.periodic && !p.empty()) p.push_back(p.front());  // closed control polygon
  return p;
}

std::vector<XY> sample(const Curve& c, int samples) {
  auto [a, b] = domain(c.knots);
  std::vector<XY> p;
  for (int k = 0; k <= samples; ++k) {
    double t = k == samples ? b : a + (b - a) * double(k) / double(samples);
    std::vector<double> q = evaluate(c, t);
    p.push_back(project(q.data(), int(q.size())));
  }
  return p;
}

std::string level_label(std::size_t k, const Curve& c) {
  return "level " + std::to_string(k) + ": " + std::to_string(c.points.count) + " points";
}

}  // namespace

std::string curve_levels_svg(const std::vector<Curve>& levels, const Curve& exact, int samples) {
  if (samples < 2) throw UsageError("the SVG needs at least 2 samples of the curve, got " + std::to_string(samples));
  validate(exact, "exact curve", false);
  for (std::size_t k = 0; k < levels.size(); ++k) validate(levels[k], "level " + std::to_string(k), false);

  std::vector<std::vector<XY>> polys;
  for (const Curve& c : levels) polys.push_back(polygon(c));
  const std::vector<XY> curve = sample(exact, samples);

  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  auto grow = [&](const std::vector<XY>& ps) {
    for (const XY& p : ps) {
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y);
      max_y = std::max(max_y, p.y);
    }
  };
  grow(curve);
  for (const auto& ps : polys) grow(ps);
  double extent = std::max(max_x - min_x, max_y - min_y);
  if (!(extent > 0) || !std::isfinite(extent)) extent = 1.0;  // a single point: any scale works
  const double scale = kExtent / extent;

  // Legend rows above the plot: the exact curve, then one per level.
  std::vector<std::string> labels{"exact curve (" + std::to_string(samples + 1) + " samples)"};
  for (std::size_t k = 0; k < levels.size(); ++k) labels.push_back(level_label(k, levels[k]));
  std::size_t longest = 0;
  for (const auto& l : labels) longest = std::max(longest, l.size());
  const double legend_w = 60.0 + 0.6 * kFont * double(longest);
  const double legend_h = kRow * double(labels.size()) + kPad / 2;
  const double width = std::max((max_x - min_x) * scale, legend_w) + 2 * kPad;
  const double height = (max_y - min_y) * scale + 2 * kPad + legend_h;
  const Canvas cv(min_x, max_y, scale, legend_h);

  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + fixed(width) + " " + fixed(height) +
         "\" width=\"" + fixed(std::min(900.0, width)) + "\" height=\"" +
         fixed(std::min(900.0, width) * height / width) + "\">\n";
  out += "<title>nurbsub: control polygons by level and the exact curve</title>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + fixed(width) + "\" height=\"" + fixed(height) +
         "\" fill=\"white\"/>\n";

  // The exact curve underneath: finer levels converge onto it and must stay visible.
  out += "<path class=\"exact\" fill=\"none\" stroke=\"#222222\" stroke-opacity=\"0.55\" stroke-width=\"5\" "
         "stroke-linejoin=\"round\" stroke-linecap=\"round\" d=\"";
  for (std::size_t i = 0; i < curve.size(); ++i) {
    out += i ? " L" : "M";
    out += fixed(cv.X(curve[i].x));
    out += ' ';
    out += fixed(cv.Y(curve[i].y));
  }
  out += "\"/>\n";

  for (std::size_t k = 0; k < polys.size(); ++k) {
    const char* colour = kPalette[k % kPalette.size()];
    const double stroke = std::max(1.0, 2.6 - 0.4 * double(k));  // finer levels, thinner lines
    out += "<g class=\"level\" id=\"level-" + std::to_string(k) + "\" stroke=\"" + colour + "\" fill=\"" +
           colour + "\" opacity=\"0.9\">\n";
    out += "<polyline fill=\"none\" stroke-width=\"" + fixed(stroke) + "\" stroke-linejoin=\"round\" points=\"";
    for (std::size_t i = 0; i < polys[k].size(); ++i) {
      if (i) out += ' ';
      out += fixed(cv.X(polys[k][i].x));
      out += ',';
      out += fixed(cv.Y(polys[k][i].y));
    }
    out += "\"/>\n";
    // Dots for the control points while they are few enough to tell apart.
    if (levels[k].points.count <= 400)
      for (Index i = 0; i < levels[k].points.count; ++i)
        out += "<circle stroke=\"none\" r=\"" + fixed(1.6 * stroke) + "\" cx=\"" + fixed(cv.X(polys[k][std::size_t(i)].x)) +
               "\" cy=\"" + fixed(cv.Y(polys[k][std::size_t(i)].y)) + "\"/>\n";
    out += "</g>\n";
  }

  out += "<g class=\"legend\" font-family=\"sans-serif\" font-size=\"" + fixed(kFont) + "\" fill=\"#222222\">\n";
  for (std::size_t r = 0; r < labels.size(); ++r) {
    const double y = kPad / 2 + kRow * double(r) + kRow / 2;
    const char* colour = r == 0 ? "#222222" : kPalette[(r - 1) % kPalette.size()];
    out += "<line x1=\"" + fixed(kPad) + "\" x2=\"" + fixed(kPad + 40) + "\" y1=\"" + fixed(y) + "\" y2=\"" +
           fixed(y) + "\" stroke=\"" + colour + "\" stroke-width=\"" + (r == 0 ? "5" : "3") +
           "\"" + (r == 0 ? " stroke-opacity=\"0.55\"" : "") + "/>\n";
    out += "<text x=\"" + fixed(kPad + 52) + "\" y=\"" + fixed(y) + "\" dominant-baseline=\"middle\">" + labels[r] +
           "</text>\n";
  }
  out += "</g>\n</svg>\n";
  return out;
}

}  // namespace nurbsub
