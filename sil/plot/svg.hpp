// sil/plot/svg.hpp — a small SVG writer for the SIL's pictures (maps, fields, paths, charts).
// Host-only. Coordinates are given in the caller's world units and mapped into the viewport by
// a linear transform, y flipped so that north is up.
#pragma once
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace rdv::plot {

struct Viewport {
  double x0 = 0, x1 = 1;  // world range shown left..right (east, metres, or any x)
  double y0 = 0, y1 = 1;  // world range shown bottom..top (north)
  double width_px = 800, height_px = 800;
  double px(double x) const { return (x - x0) / (x1 - x0) * width_px; }
  double py(double y) const { return height_px - (y - y0) / (y1 - y0) * height_px; }
};

class Svg {
 public:
  explicit Svg(Viewport vp) : vp_(vp) {}
  const Viewport& viewport() const { return vp_; }
  void rect_px(double x, double y, double w, double h, const std::string& style);
  void rect(double x, double y, double w, double h, const std::string& style);  // world; (x,y) = lower-left
  void line(double xa, double ya, double xb, double yb, const std::string& style);
  void polyline(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& style);
  void circle(double x, double y, double r_world, const std::string& style);
  void arrow(double x, double y, double dx, double dy, const std::string& style);  // world units
  void text(double x, double y, const std::string& s, const std::string& style = "font-size:12px");
  void text_px(double x, double y, const std::string& s, const std::string& style = "font-size:12px");
  void raw(const std::string& element) { body_ << element << '\n'; }
  // The SVG document; `extra_height_px` leaves room under the plot for a legend.
  std::string str(double extra_height_px = 0) const;
  bool write(const std::string& path, double extra_height_px = 0) const;

 private:
  Viewport vp_;
  std::ostringstream body_;
};

std::string escape_xml(const std::string& s);

}  // namespace rdv::plot
