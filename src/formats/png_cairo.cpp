// PNG output through cairo: the only translation unit that includes cairo. Renders a drawing
// Scene (drawing.hpp) into an ARGB image and encodes it with cairo's PNG writer, into memory.
#include <cairo.h>

#include <cmath>
#include <memory>

#include "drawing.hpp"
#include "lsan_suppressions.hpp"
#include "nurbsub/kernel/errors.hpp"

namespace nurbsub::drawing {

namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

bool set_colour(cairo_t* cr, const std::string& colour, double opacity) {
  double rgb[3];
  if (!parse_colour(colour, rgb)) return false;
  cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], opacity);
  return true;
}

void trace(cairo_t* cr, const Shape& s) {
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (i == 0)
      cairo_move_to(cr, s.points[i].x, s.points[i].y);
    else
      cairo_line_to(cr, s.points[i].x, s.points[i].y);
  }
  if (s.kind == Shape::polygon) cairo_close_path(cr);
}

}  // namespace

bool png_supported() { return true; }

std::string to_png(const Scene& scene, int pixels) {
  keep_lsan_suppressions();
  if (pixels < 16 || pixels > 16384) throw UsageError("PNG width " + std::to_string(pixels) + " is outside 16..16384 pixels");
  if (!(scene.width > 0 && scene.height > 0)) throw UsageError("nothing to draw");
  const double scale = pixels / scene.width;
  const int w = pixels, h = std::max(1, int(std::lround(scene.height * scale)));
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h), cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw ResourceError("cairo cannot make a " + std::to_string(w) + " x " + std::to_string(h) + " image");
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_t* c = cr.get();
  cairo_scale(c, scale, scale);
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  cairo_set_line_join(c, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(c, CAIRO_LINE_CAP_ROUND);
  cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (const Shape& s : scene.shapes) {
    switch (s.kind) {
      case Shape::polygon:
      case Shape::polyline:
        if (s.points.empty()) break;
        trace(c, s);
        if (s.kind == Shape::polygon && set_colour(c, s.fill, s.opacity)) cairo_fill_preserve(c);
        if (set_colour(c, s.stroke, s.opacity)) {
          cairo_set_line_width(c, s.stroke_width);
          cairo_stroke_preserve(c);
        }
        cairo_new_path(c);
        break;
      case Shape::circle:
        if (s.points.empty()) break;
        cairo_arc(c, s.points[0].x, s.points[0].y, s.radius, 0, 2 * M_PI);
        if (set_colour(c, s.fill, s.opacity)) cairo_fill(c);
        cairo_new_path(c);
        break;
      case Shape::text:
        if (s.points.empty() || !set_colour(c, s.fill, s.opacity)) break;
        cairo_set_font_size(c, s.font_size);
        // SVG's text is anchored at the start of its baseline, middle of the line: the same here.
        cairo_move_to(c, s.points[0].x, s.points[0].y + 0.35 * s.font_size);
        cairo_show_text(c, s.label.c_str());
        cairo_new_path(c);
        break;
    }
  }
  cairo_surface_flush(surface.get());
  std::string png;
  if (cairo_surface_write_to_png_stream(surface.get(), append, &png) != CAIRO_STATUS_SUCCESS)
    throw ResourceError("cairo could not encode the PNG image");
  return png;
}

}  // namespace nurbsub::drawing
