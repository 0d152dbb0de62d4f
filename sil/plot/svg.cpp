#include "sil/plot/svg.hpp"

#include <cmath>
#include <fstream>

namespace rdv::plot {
namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}
}  // namespace

std::string escape_xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void Svg::rect_px(double x, double y, double w, double h, const std::string& style) {
  body_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w) << "\" height=\"" << num(h)
        << "\" style=\"" << style << "\"/>\n";
}
void Svg::rect(double x, double y, double w, double h, const std::string& style) {
  const double xa = vp_.px(x), xb = vp_.px(x + w), ya = vp_.py(y + h), yb = vp_.py(y);
  rect_px(xa, ya, xb - xa, yb - ya, style);
}
void Svg::line(double xa, double ya, double xb, double yb, const std::string& style) {
  body_ << "<line x1=\"" << num(vp_.px(xa)) << "\" y1=\"" << num(vp_.py(ya)) << "\" x2=\"" << num(vp_.px(xb))
        << "\" y2=\"" << num(vp_.py(yb)) << "\" style=\"" << style << "\"/>\n";
}
void Svg::polyline(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& style) {
  body_ << "<polyline fill=\"none\" style=\"" << style << "\" points=\"";
  for (size_t i = 0; i < xs.size() && i < ys.size(); ++i)
    body_ << num(vp_.px(xs[i])) << ',' << num(vp_.py(ys[i])) << ' ';
  body_ << "\"/>\n";
}
void Svg::circle(double x, double y, double r_world, const std::string& style) {
  const double r = std::fabs(vp_.px(x + r_world) - vp_.px(x));
  body_ << "<circle cx=\"" << num(vp_.px(x)) << "\" cy=\"" << num(vp_.py(y)) << "\" r=\"" << num(r) << "\" style=\""
        << style << "\"/>\n";
}
void Svg::arrow(double x, double y, double dx, double dy, const std::string& style) {
  const double xa = vp_.px(x), ya = vp_.py(y), xb = vp_.px(x + dx), yb = vp_.py(y + dy);
  const double ang = std::atan2(yb - ya, xb - xa), len = std::hypot(xb - xa, yb - ya), head = std::fmin(4.0, 0.4 * len);
  body_ << "<path style=\"" << style << "\" d=\"M" << num(xa) << ',' << num(ya) << " L" << num(xb) << ',' << num(yb)
        << " M" << num(xb - head * std::cos(ang - 0.5)) << ',' << num(yb - head * std::sin(ang - 0.5)) << " L"
        << num(xb) << ',' << num(yb) << " L" << num(xb - head * std::cos(ang + 0.5)) << ','
        << num(yb - head * std::sin(ang + 0.5)) << "\"/>\n";
}
void Svg::text(double x, double y, const std::string& s, const std::string& style) {
  text_px(vp_.px(x), vp_.py(y), s, style);
}
void Svg::text_px(double x, double y, const std::string& s, const std::string& style) {
  body_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" style=\"" << style << "\">" << escape_xml(s)
        << "</text>\n";
}
std::string Svg::str(double extra_height_px) const {
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(vp_.width_px) << "\" height=\""
    << num(vp_.height_px + extra_height_px) << "\" viewBox=\"0 0 " << num(vp_.width_px) << ' '
    << num(vp_.height_px + extra_height_px) << "\" font-family=\"sans-serif\">\n"
    << body_.str() << "</svg>\n";
  return o.str();
}
bool Svg::write(const std::string& path, double extra_height_px) const {
  std::ofstream f(path);
  if (!f) return false;
  f << str(extra_height_px);
  return static_cast<bool>(f);
}

}  // namespace rdv::plot
