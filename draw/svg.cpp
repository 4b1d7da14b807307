#include "draw/svg.h"

#include <cstdio>
#include <sstream>

namespace pushbench::draw {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string colour(Rgba c) {
  char b[64];
  std::snprintf(b, sizeof b, "rgb(%d,%d,%d)", c.r, c.g, c.b);
  std::string s = b;
  return s;
}

std::string opacity(const char* attr, Rgba c) {
  return c.a == 255 ? "" : std::string(" ") + attr + "=\"" + num(c.a / 255.0) + "\"";
}

std::string points(const std::vector<Px>& pts) {
  std::string s;
  for (const Px& p : pts) s += num(p.x) + "," + num(p.y) + " ";
  if (!s.empty()) s.pop_back();
  return s;
}

std::string escape(const std::string& t) {
  std::string s;
  for (char c : t) {
    switch (c) {
      case '&':
        s += "&amp;";
        break;
      case '<':
        s += "&lt;";
        break;
      case '>':
        s += "&gt;";
        break;
      case '"':
        s += "&quot;";
        break;
      default:
        s += c;
    }
  }
  return s;
}

// Text::size is the font's line height (ascent - descent, as the rasterizer's TrueType scale);
// SVG sizes fonts by the em: DejaVu Sans has ascent 0.928 em and descent 0.236 em.
constexpr double kEmPerLineHeight = 1.0 / 1.164;

}  // namespace

std::string to_svg(const Canvas& c, double dpi) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(c.width / dpi)
    << "in\" height=\"" << num(c.height / dpi) << "in\" viewBox=\"0 0 " << c.width << " "
    << c.height << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"" << colour(c.background) << "\"/>\n";
  for (const Primitive& prim : c.items) {
    if (const Stroke* s = std::get_if<Stroke>(&prim)) {
      o << "<" << (s->closed ? "polygon" : "polyline") << " points=\"" << points(s->points)
        << "\" fill=\"none\" stroke=\"" << colour(s->colour) << "\""
        << opacity("stroke-opacity", s->colour) << " stroke-width=\"" << num(s->width)
        << "\" stroke-linejoin=\"round\"/>\n";
    } else if (const Fill* f = std::get_if<Fill>(&prim)) {
      o << "<polygon points=\"" << points(f->points) << "\" fill=\"" << colour(f->colour) << "\""
        << opacity("fill-opacity", f->colour)
        << (f->antialias ? "" : " shape-rendering=\"crispEdges\"") << "/>\n";
    } else if (const Disc* d = std::get_if<Disc>(&prim)) {
      o << "<circle cx=\"" << num(d->centre.x) << "\" cy=\"" << num(d->centre.y) << "\" r=\""
        << num(d->radius) << "\" fill=\"" << (d->fill.a ? colour(d->fill) : "none") << "\""
        << opacity("fill-opacity", d->fill);
      if (d->stroke.a)
        o << " stroke=\"" << colour(d->stroke) << "\"" << opacity("stroke-opacity", d->stroke)
          << " stroke-width=\"" << num(d->width) << "\"";
      o << "/>\n";
    } else if (const Text* t = std::get_if<Text>(&prim)) {
      const char* anchor = t->anchor == Anchor::kMiddle ? "middle"
                           : t->anchor == Anchor::kEnd  ? "end"
                                                        : "start";
      o << "<text x=\"" << num(t->at.x) << "\" y=\"" << num(t->at.y)
        << "\" font-family=\"DejaVu Sans\" font-size=\"" << num(t->size * kEmPerLineHeight)
        << "\" fill=\"" << colour(t->colour) << "\"" << opacity("fill-opacity", t->colour)
        << " text-anchor=\"" << anchor << "\"";
      if (t->vertical)
        o << " transform=\"rotate(-90 " << num(t->at.x) << " " << num(t->at.y) << ")\"";
      o << ">" << escape(t->text) << "</text>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace pushbench::draw
