#include "nurbsub/formats/svg.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include "area_colour.hpp"
#include "drawing.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "nurbsub/mesh/sample.hpp"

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

// ---------------------------------------------------------------------------------------------
// Drawings (drawing.hpp) as SVG

namespace drawing {

bool parse_colour(const std::string& c, double rgb[3]) {
  if (c.size() != 7 || c[0] != '#') return false;
  for (int k = 0; k < 3; ++k) {
    int v = 0;
    const auto r = std::from_chars(c.data() + 1 + 2 * k, c.data() + 3 + 2 * k, v, 16);
    if (r.ec != std::errc() || r.ptr != c.data() + 3 + 2 * k) return false;
    rgb[k] = v / 255.0;
  }
  return true;
}

namespace {
std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}
std::string points_attr(const std::vector<XY>& ps) {
  std::string out;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (i) out += ' ';
    out += fixed(ps[i].x);
    out += ',';
    out += fixed(ps[i].y);
  }
  return out;
}
}  // namespace

std::string to_svg(const Scene& scene) {
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + fixed(scene.width) + " " + fixed(scene.height) +
         "\" width=\"" + fixed(std::min(1600.0, scene.width)) + "\" height=\"" +
         fixed(std::min(1600.0, scene.width) * scene.height / scene.width) + "\">\n";
  out += "<title>" + escape(scene.title) + "</title>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + fixed(scene.width) + "\" height=\"" + fixed(scene.height) +
         "\" fill=\"white\"/>\n";
  for (const Shape& sh : scene.shapes) {
    const std::string role = sh.role.empty() ? "" : " class=\"" + escape(sh.role) + "\"";
    const std::string opacity = sh.opacity < 1 ? " opacity=\"" + fixed(sh.opacity) + "\"" : "";
    switch (sh.kind) {
      case Shape::polygon:
      case Shape::polyline:
        out += std::string(sh.kind == Shape::polygon ? "<polygon" : "<polyline") + role + " fill=\"" + sh.fill +
               "\" stroke=\"" + sh.stroke + "\" stroke-width=\"" + fixed(sh.stroke_width) +
               "\" stroke-linejoin=\"round\"" + opacity + " points=\"" + points_attr(sh.points) + "\"/>\n";
        break;
      case Shape::circle:
        if (sh.points.empty()) break;
        out += "<circle" + role + " fill=\"" + sh.fill + "\" stroke=\"none\" r=\"" + fixed(sh.radius) + "\" cx=\"" +
               fixed(sh.points[0].x) + "\" cy=\"" + fixed(sh.points[0].y) + "\"" + opacity + "/>\n";
        break;
      case Shape::text:
        if (sh.points.empty()) break;
        out += "<text" + role + " x=\"" + fixed(sh.points[0].x) + "\" y=\"" + fixed(sh.points[0].y) +
               "\" font-family=\"sans-serif\" font-size=\"" + fixed(sh.font_size) + "\" fill=\"" + sh.fill +
               "\" dominant-baseline=\"middle\"" + opacity + ">" + escape(sh.label) + "</text>\n";
        break;
    }
  }
  out += "</svg>\n";
  return out;
}

}  // namespace drawing

// ---------------------------------------------------------------------------------------------
// Surface and mesh pictures

namespace {

using drawing::Scene;
using drawing::Shape;

// The fixed view: isometric for 3D (from (1, 1, 1), z up), from above for 2D. Depth grows
// towards the viewer.
struct Projected {
  double x, y, depth;
};
Projected view(const double* p, int dim) {
  if (dim >= 3) {
    const double x = p[0], y = p[1], z = p[2];
    return {(y - x) / std::sqrt(2.0), (2 * z - x - y) / std::sqrt(6.0), x + y + z};
  }
  return {p[0], dim >= 2 ? p[1] : 0.0, 0.0};
}

// Per face strip (between points i and i + 1, cyclically when periodic) the knot interval.
std::vector<double> strip_intervals(const Direction& d) {
  const Index n = d.point_count();
  const Index strips = d.periodic ? n : n - 1;
  std::vector<double> h(std::size_t(std::max<Index>(strips, 0)));
  const Index m = d.degree / 2;
  for (Index i = 0; i < strips; ++i) {
    if (d.degree % 2 == 1) {
      h[std::size_t(i)] = d.intervals[std::size_t(d.periodic ? i : i + m + 1)];
    } else {
      const Index a = d.periodic ? i : i + m, b = d.periodic ? (i + 1) % n : i + 1 + m;
      h[std::size_t(i)] = 0.5 * (d.intervals[std::size_t(a)] + d.intervals[std::size_t(b)]);
    }
  }
  return h;
}

constexpr const char* kPlain = "#dcdcdc";

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// The exact surface's isolines: `count` per direction, each a list of projected points.
std::vector<std::vector<Projected>> isolines(const Surface& s, int count, int samples) {
  std::vector<std::vector<Projected>> lines;
  if (count <= 0) return lines;
  // Open directions are sampled end to end; periodic ones over a period, then closed.
  const auto along = [&](bool u) {
    const Direction& across = u ? s.v : s.u;
    const Index k = across.periodic ? count : std::max(count, 2);
    const Grid g = u ? sample_surface(s, samples, k) : sample_surface(s, k, samples);
    for (Index l = 0; l < k; ++l) {
      std::vector<Projected> line;
      for (Index t = 0; t < samples; ++t) line.push_back(view(u ? g.point(t, l) : g.point(l, t), g.dim));
      if ((u ? s.u : s.v).periodic) line.push_back(line.front());
      lines.push_back(std::move(line));
    }
  };
  along(true);
  along(false);
  return lines;
}

Scene surface_scene(const std::vector<Surface>& levels, const NetPictureOptions& opt) {
  if (levels.empty()) throw UsageError("a surface picture needs at least one level");
  if (opt.isoline_samples < 2 || opt.isolines < 0 || opt.isolines > 1000)
    throw UsageError("isolines: 0..1000 per direction with at least 2 samples each");
  for (std::size_t k = 0; k < levels.size(); ++k) validate(levels[k], "level " + std::to_string(k), false);

  // Project everything once; the bounding box over all levels fixes one scale for every panel.
  std::vector<std::vector<Projected>> nets;
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  const auto grow = [&](const Projected& p) {
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  };
  for (const Surface& s : levels) {
    std::vector<Projected> net;
    for (Index i = 0; i < s.points.nu; ++i)
      for (Index j = 0; j < s.points.nv; ++j) net.push_back(view(s.points.point(i, j), s.points.dim));
    for (const Projected& p : net) grow(p);
    nets.push_back(std::move(net));
  }
  const auto lines = isolines(levels.front(), opt.isolines, opt.isoline_samples);
  for (const auto& l : lines)
    for (const Projected& p : l) grow(p);
  double extent = std::max(max_x - min_x, max_y - min_y);
  if (!(extent > 0) || !std::isfinite(extent)) extent = 1.0;
  constexpr double kPanel = 600.0, kGap = 50.0, kTitle = 50.0, kLegend = 90.0;
  const double scale = kPanel / extent;
  const double panel_w = std::max((max_x - min_x) * scale, 1.0), panel_h = std::max((max_y - min_y) * scale, 1.0);

  // Face colours: the areas h_u * h_v over all levels, on one logarithmic scale.
  struct Areas {
    std::vector<double> hu, hv;
  };
  std::vector<Areas> areas;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const Surface& s : levels) {
    Areas a{strip_intervals(s.u), strip_intervals(s.v)};
    for (double x : a.hu)
      for (double y : a.hv)
        if (x * y > 0) lo = std::min(lo, x * y), hi = std::max(hi, x * y);
    areas.push_back(std::move(a));
  }
  bool any_zero = false;
  const auto colour = [&](double area) -> std::string {
    if (!opt.colour_by_interval) return kPlain;
    any_zero = any_zero || !(area > 0);
    return hex_colour(area_colour(area, lo, hi));
  };

  Scene scene;
  scene.title = "nurbsub: control nets by level";
  scene.width = kGap + double(levels.size()) * (panel_w + kGap);
  scene.height = kTitle + panel_h + kGap + kLegend;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const Surface& s = levels[k];
    const double left = kGap + double(k) * (panel_w + kGap), top = kTitle;
    const auto at = [&](const Projected& p) { return drawing::XY{left + (p.x - min_x) * scale, top + (max_y - p.y) * scale}; };
    const Index nu = s.points.nu, nv = s.points.nv;
    const Index fu = s.u.periodic ? nu : nu - 1, fv = s.v.periodic ? nv : nv - 1;
    struct Face {
      double depth;
      Index i, j;
    };
    std::vector<Face> faces;
    const auto& net = nets[k];
    const auto P = [&](Index i, Index j) -> const Projected& { return net[std::size_t((i % nu) * nv + (j % nv))]; };
    for (Index i = 0; i < fu; ++i)
      for (Index j = 0; j < fv; ++j)
        faces.push_back({P(i, j).depth + P(i + 1, j).depth + P(i + 1, j + 1).depth + P(i, j + 1).depth, i, j});
    std::stable_sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.depth < b.depth; });
    const double stroke = std::max(0.5, 1.6 - 0.35 * double(k));
    for (const Face& f : faces) {
      Shape sh;
      sh.kind = Shape::polygon;
      sh.role = "face";
      sh.points = {at(P(f.i, f.j)), at(P(f.i + 1, f.j)), at(P(f.i + 1, f.j + 1)), at(P(f.i, f.j + 1))};
      sh.fill = colour(areas[k].hu[std::size_t(f.i)] * areas[k].hv[std::size_t(f.j)]);
      sh.stroke = "#303030";
      sh.stroke_width = stroke;
      sh.opacity = 0.92;
      scene.shapes.push_back(std::move(sh));
    }
    for (const auto& l : lines) {
      Shape sh;
      sh.role = "isoline";
      for (const Projected& p : l) sh.points.push_back(at(p));
      sh.stroke = "#000000";
      sh.stroke_width = 1.4;
      sh.opacity = 0.75;
      scene.shapes.push_back(std::move(sh));
    }
    Shape title;
    title.kind = Shape::text;
    title.role = "title";
    title.points = {{left, kTitle / 2}};
    title.fill = "#222222";
    title.font_size = 24;
    title.label = "level " + std::to_string(k) + ": " + std::to_string(nu) + " x " + std::to_string(nv) + " points";
    scene.shapes.push_back(std::move(title));
  }

  // Legend: the colour ramp with its end values, the zero-strip colour, the isolines.
  const double y = kTitle + panel_h + kGap + 20;
  double x = kGap;
  const auto text = [&](const std::string& label) {
    Shape t;
    t.kind = Shape::text;
    t.role = "legend";
    t.points = {{x, y}};
    t.fill = "#222222";
    t.font_size = 18;
    t.label = label;
    x += 10.0 * double(label.size()) + 20;
    scene.shapes.push_back(std::move(t));
  };
  const auto swatch = [&](const std::string& fill) {
    Shape sw;
    sw.kind = Shape::polygon;
    sw.role = "legend";
    sw.points = {{x, y - 10}, {x + 24, y - 10}, {x + 24, y + 10}, {x, y + 10}};
    sw.fill = fill;
    sw.stroke = "#303030";
    scene.shapes.push_back(std::move(sw));
    x += 28;
  };
  if (opt.colour_by_interval && hi > 0) {
    text("knot-interval area h_u x h_v: " + number(lo));
    for (int i = 0; i <= 6; ++i) swatch(hex_colour(ramp_colour(i / 6.0)));
    x += 8;
    text(number(hi) + " (log scale)");
  }
  if (opt.colour_by_interval && any_zero) {
    swatch(hex_colour(zero_area_colour()));
    x += 4;
    text("zero-length strip");
  }
  if (!lines.empty()) {
    Shape l;
    l.role = "legend";
    l.points = {{x, y}, {x + 30, y}};
    l.stroke = "#000000";
    l.stroke_width = 2;
    scene.shapes.push_back(std::move(l));
    x += 40;
    text("exact surface (" + std::to_string(opt.isolines) + " isolines per direction)");
  }
  scene.width = std::max(scene.width, x + kGap);
  return scene;
}

}  // namespace

// The curve plot of curve_levels_svg as a drawing, for PNG: the same layout, colours and legend.
Scene curve_scene(const std::vector<Curve>& levels, const Curve& exact, int samples) {
  if (samples < 2) throw UsageError("the picture needs at least 2 samples of the curve, got " + std::to_string(samples));
  validate(exact, "exact curve", false);
  for (std::size_t k = 0; k < levels.size(); ++k) validate(levels[k], "level " + std::to_string(k), false);
  std::vector<std::vector<XY>> polys;
  for (const Curve& c : levels) polys.push_back(polygon(c));
  const std::vector<XY> curve = sample(exact, samples);
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  const auto grow = [&](const std::vector<XY>& ps) {
    for (const XY& p : ps) {
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
  };
  grow(curve);
  for (const auto& ps : polys) grow(ps);
  double extent = std::max(max_x - min_x, max_y - min_y);
  if (!(extent > 0) || !std::isfinite(extent)) extent = 1.0;
  const double scale = kExtent / extent;
  std::vector<std::string> labels{"exact curve (" + std::to_string(samples + 1) + " samples)"};
  for (std::size_t k = 0; k < levels.size(); ++k) labels.push_back(level_label(k, levels[k]));
  std::size_t longest = 0;
  for (const auto& l : labels) longest = std::max(longest, l.size());
  const double legend_w = 60.0 + 0.6 * kFont * double(longest);
  const double legend_h = kRow * double(labels.size()) + kPad / 2;
  const Canvas cv(min_x, max_y, scale, legend_h);
  const auto at = [&](const XY& p) { return drawing::XY{cv.X(p.x), cv.Y(p.y)}; };

  Scene scene;
  scene.title = "nurbsub: control polygons by level and the exact curve";
  scene.width = std::max((max_x - min_x) * scale, legend_w) + 2 * kPad;
  scene.height = (max_y - min_y) * scale + 2 * kPad + legend_h;
  Shape exact_line;
  exact_line.role = "exact";
  for (const XY& p : curve) exact_line.points.push_back(at(p));
  exact_line.stroke = "#222222";
  exact_line.stroke_width = 5;
  exact_line.opacity = 0.55;
  scene.shapes.push_back(std::move(exact_line));
  for (std::size_t k = 0; k < polys.size(); ++k) {
    const char* colour = kPalette[k % kPalette.size()];
    const double stroke = std::max(1.0, 2.6 - 0.4 * double(k));
    Shape line;
    line.role = "level";
    for (const XY& p : polys[k]) line.points.push_back(at(p));
    line.stroke = colour;
    line.stroke_width = stroke;
    line.opacity = 0.9;
    scene.shapes.push_back(std::move(line));
    if (levels[k].points.count <= 400)
      for (Index i = 0; i < levels[k].points.count; ++i) {
        Shape dot;
        dot.kind = Shape::circle;
        dot.points = {at(polys[k][std::size_t(i)])};
        dot.fill = colour;
        dot.radius = 1.6 * stroke;
        dot.opacity = 0.9;
        scene.shapes.push_back(std::move(dot));
      }
  }
  for (std::size_t r = 0; r < labels.size(); ++r) {
    const double y = kPad / 2 + kRow * double(r) + kRow / 2;
    Shape key;
    key.role = "legend";
    key.points = {{kPad, y}, {kPad + 40, y}};
    key.stroke = r == 0 ? "#222222" : kPalette[(r - 1) % kPalette.size()];
    key.stroke_width = r == 0 ? 5 : 3;
    key.opacity = r == 0 ? 0.55 : 1.0;
    scene.shapes.push_back(std::move(key));
    Shape text;
    text.kind = Shape::text;
    text.role = "legend";
    text.points = {{kPad + 52, y}};
    text.fill = "#222222";
    text.font_size = kFont;
    text.label = labels[r];
    scene.shapes.push_back(std::move(text));
  }
  return scene;
}

std::string surface_levels_svg(const std::vector<Surface>& levels, const NetPictureOptions& opt) {
  return drawing::to_svg(surface_scene(levels, opt));
}

std::string surface_levels_png(const std::vector<Surface>& levels, int pixels, const NetPictureOptions& opt) {
  if (!drawing::png_supported()) return drawing::to_png({}, pixels);  // throws, saying why
  return drawing::to_png(surface_scene(levels, opt), pixels);
}

std::string curve_levels_png(const std::vector<Curve>& levels, const Curve& exact, int samples, int pixels) {
  if (!drawing::png_supported()) return drawing::to_png({}, pixels);  // throws, saying why
  return drawing::to_png(curve_scene(levels, exact, samples), pixels);
}

bool png_available() { return drawing::png_supported(); }

}  // namespace nurbsub
