#include "sil/report/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sil/common/format.hpp"

namespace rdv::sil::report {

std::string num(double v, int decimals) { return std::isfinite(v) ? fixed(v, decimals) : "0"; }

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::vector<double> nice_ticks(double lo, double hi, int n) {
  std::vector<double> t;
  if (!(hi > lo) || n < 1) return t;
  const double raw = (hi - lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    t.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  return t;
}

std::string sequence_colour(std::size_t i, std::size_t n) {
  // Orange (first plan) through red and magenta to deep purple (last plan).
  const double f = n <= 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
  const double a[3] = {230, 120, 0}, m[3] = {200, 40, 110}, b[3] = {70, 40, 150};
  double c[3];
  for (int k = 0; k < 3; ++k) c[k] = f < 0.5 ? a[k] + (m[k] - a[k]) * f * 2.0 : m[k] + (b[k] - m[k]) * (f - 0.5) * 2.0;
  char s[16];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2]));
  return s;
}

SvgDoc::SvgDoc(std::string id, double width_px, double height_px, std::string label)
    : id_(std::move(id)), w_(width_px), h_(height_px), label_(std::move(label)) {}

std::string SvgDoc::str() const {
  std::ostringstream o;
  o << "<svg id=\"" << esc(id_) << "\" class=\"fig\" width=\"" << num(w_, 0) << "\" height=\"" << num(h_, 0)
    << "\" viewBox=\"0 0 " << num(w_, 0) << ' ' << num(h_, 0) << "\" role=\"img\" aria-label=\"" << esc(label_)
    << "\">\n"
    << body_.str() << "</svg>\n";
  return o.str();
}

Plot::Plot(SvgDoc& doc, double x, double y, double w, double h, double x0, double x1, double y0, double y1, bool ylog,
           bool yflip)
    : doc_(doc), x_(x), y_(y), w_(w), h_(h), x0_(x0), x1_(x1), y0_(y0), y1_(y1), ylog_(ylog), yflip_(yflip) {
  if (!(x1_ > x0_)) x1_ = x0_ + 1.0;
  if (ylog_) {
    y0_ = std::log10(std::max(y0_, 1e-30));
    y1_ = std::log10(std::max(y1_, 1e-30));
  }
  if (!(y1_ > y0_)) y1_ = y0_ + 1.0;
  clip_id_ = doc_.next_clip_id();
  doc_.out() << "<clipPath id=\"" << clip_id_ << "\"><rect x=\"" << num(x_) << "\" y=\"" << num(y_) << "\" width=\""
             << num(w_) << "\" height=\"" << num(h_) << "\"/></clipPath>\n";
}

double Plot::ty(double y) const {
  if (!ylog_) return y;
  return y > 0.0 ? std::log10(y) : y0_;
}
double Plot::px(double x) const { return x_ + (x - x0_) / (x1_ - x0_) * w_; }
double Plot::py(double y) const {
  const double f = (ty(y) - y0_) / (y1_ - y0_);
  return yflip_ ? y_ + f * h_ : y_ + h_ - f * h_;
}

void Plot::axes(const std::string& xlabel, const std::string& ylabel, const std::string& title, double y_tick_scale) {
  std::ostringstream& o = doc_.out();
  o << "<rect x=\"" << num(x_) << "\" y=\"" << num(y_) << "\" width=\"" << num(w_) << "\" height=\"" << num(h_)
    << "\" class=\"plotbg\"/>\n";
  for (double t : nice_ticks(x0_, x1_, std::max(2, static_cast<int>(w_ / 90.0)))) {
    const double X = px(t);
    o << "<line x1=\"" << num(X) << "\" y1=\"" << num(y_) << "\" x2=\"" << num(X) << "\" y2=\"" << num(y_ + h_)
      << "\" class=\"grid\"/>\n<text x=\"" << num(X) << "\" y=\"" << num(y_ + h_ + 13) << "\" class=\"tick\" "
      << "text-anchor=\"middle\">" << esc(num(t, std::fabs(t) < 10 && t != std::floor(t) ? 1 : 0)) << "</text>\n";
  }
  if (ylog_) {
    const int d0 = static_cast<int>(std::ceil(y0_ - 1e-9)), d1 = static_cast<int>(std::floor(y1_ + 1e-9));
    const int every = std::max(1, static_cast<int>(std::ceil((d1 - d0 + 1) / std::max(1.0, h_ / 20.0))));
    for (int d = d0; d <= d1; ++d) {
      if ((d - d0) % every != 0) continue;
      const double Y = py(std::pow(10.0, d));
      o << "<line x1=\"" << num(x_) << "\" y1=\"" << num(Y) << "\" x2=\"" << num(x_ + w_) << "\" y2=\"" << num(Y)
        << "\" class=\"grid\"/>\n<text x=\"" << num(x_ - 4) << "\" y=\"" << num(Y + 4) << "\" class=\"tick\" "
        << "text-anchor=\"end\">1e" << d << "</text>\n";
    }
  } else if (y_tick_scale != 0.0) {  // 0: no y ticks (categorical lanes label themselves)
    const double lo = y0_, hi = y1_;
    for (double t : nice_ticks(lo, hi, std::max(2, static_cast<int>(h_ / 35.0)))) {
      const double Y = py(t);
      const double shown = t * y_tick_scale;
      const std::string b = general(std::fabs(shown) < 1e-12 ? 0.0 : shown, 6);
      o << "<line x1=\"" << num(x_) << "\" y1=\"" << num(Y) << "\" x2=\"" << num(x_ + w_) << "\" y2=\"" << num(Y)
        << "\" class=\"grid\"/>\n<text x=\"" << num(x_ - 4) << "\" y=\"" << num(Y + 4) << "\" class=\"tick\" "
        << "text-anchor=\"end\">" << esc(b) << "</text>\n";
    }
  }
  o << "<rect x=\"" << num(x_) << "\" y=\"" << num(y_) << "\" width=\"" << num(w_) << "\" height=\"" << num(h_)
    << "\" class=\"frame\"/>\n";
  if (!xlabel.empty())
    o << "<text x=\"" << num(x_ + w_ / 2) << "\" y=\"" << num(y_ + h_ + 28) << "\" class=\"axlabel\" "
      << "text-anchor=\"middle\">" << esc(xlabel) << "</text>\n";
  if (!ylabel.empty())
    o << "<text transform=\"translate(" << num(x_ - 42) << ',' << num(y_ + h_ / 2) << ") rotate(-90)\" "
      << "class=\"axlabel\" text-anchor=\"middle\">" << esc(ylabel) << "</text>\n";
  if (!title.empty())
    o << "<text x=\"" << num(x_) << "\" y=\"" << num(y_ - 6) << "\" class=\"ptitle\">" << esc(title) << "</text>\n";
}

void Plot::begin_clip() { doc_.out() << "<g clip-path=\"url(#" << clip_id_ << ")\">\n"; }
void Plot::end_clip() { doc_.out() << "</g>\n"; }

void Plot::line(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& style,
                const std::string& tooltip, const std::string& cls) {
  std::ostringstream& o = doc_.out();
  std::string pts;
  std::size_t count = 0;
  auto flush = [&]() {
    if (count >= 1) {
      o << "<polyline class=\"" << cls << "\" fill=\"none\" style=\"" << style << "\" points=\"" << pts << "\">";
      if (!tooltip.empty()) o << "<title>" << esc(tooltip) << "</title>";
      o << "</polyline>\n";
    }
    pts.clear();
    count = 0;
  };
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      flush();
      continue;
    }
    pts += num(px(xs[i])) + ',' + num(py(ys[i])) + ' ';
    ++count;
  }
  flush();
}

void Plot::hline(double y, const std::string& style, const std::string& label) {
  const double Y = py(y);
  doc_.out() << "<line x1=\"" << num(x_) << "\" y1=\"" << num(Y) << "\" x2=\"" << num(x_ + w_) << "\" y2=\"" << num(Y)
             << "\" style=\"" << style << "\"/>\n";
  if (!label.empty())
    doc_.out() << "<text x=\"" << num(x_ + w_ - 4) << "\" y=\"" << num(Y - 3) << "\" class=\"limlabel\" "
               << "text-anchor=\"end\">" << esc(label) << "</text>\n";
}

void Plot::vline(double x, const std::string& style, const std::string& label) {
  const double X = px(x);
  doc_.out() << "<line x1=\"" << num(X) << "\" y1=\"" << num(y_) << "\" x2=\"" << num(X) << "\" y2=\"" << num(y_ + h_)
             << "\" style=\"" << style << "\"/>\n";
  if (!label.empty())
    doc_.out() << "<text x=\"" << num(X + 3) << "\" y=\"" << num(y_ + 11) << "\" class=\"limlabel\">" << esc(label)
               << "</text>\n";
}

void Plot::band(double xa, double xb, const std::string& style, const std::string& tooltip) {
  const double a = std::max(px(xa), x_), b = std::min(px(xb), x_ + w_);
  if (!(b > a)) return;
  doc_.out() << "<rect x=\"" << num(a) << "\" y=\"" << num(y_) << "\" width=\"" << num(b - a) << "\" height=\""
             << num(h_) << "\" style=\"" << style << "\">";
  if (!tooltip.empty()) doc_.out() << "<title>" << esc(tooltip) << "</title>";
  doc_.out() << "</rect>\n";
}

void Plot::marker(double x, double y, char shape, double s, const std::string& style, const std::string& tooltip,
                  const std::string& cls) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  const double X = px(x), Y = py(y);
  std::ostringstream& o = doc_.out();
  const std::string tip = tooltip.empty() ? std::string() : "<title>" + esc(tooltip) + "</title>";
  switch (shape) {
    case 'o':
      o << "<circle class=\"" << cls << "\" cx=\"" << num(X) << "\" cy=\"" << num(Y) << "\" r=\"" << num(s / 2)
        << "\" style=\"" << style << "\">" << tip << "</circle>\n";
      break;
    case 's':
      o << "<rect class=\"" << cls << "\" x=\"" << num(X - s / 2) << "\" y=\"" << num(Y - s / 2) << "\" width=\""
        << num(s) << "\" height=\"" << num(s) << "\" style=\"" << style << "\">" << tip << "</rect>\n";
      break;
    case '^':
      o << "<path class=\"" << cls << "\" d=\"M" << num(X) << ',' << num(Y - s * 0.6) << " L" << num(X + s / 2) << ','
        << num(Y + s * 0.4) << " L" << num(X - s / 2) << ',' << num(Y + s * 0.4) << " Z\" style=\"" << style << "\">"
        << tip << "</path>\n";
      break;
    case 'x':
      o << "<path class=\"" << cls << "\" d=\"M" << num(X - s / 2) << ',' << num(Y - s / 2) << " L" << num(X + s / 2)
        << ',' << num(Y + s / 2) << " M" << num(X - s / 2) << ',' << num(Y + s / 2) << " L" << num(X + s / 2) << ','
        << num(Y - s / 2) << "\" style=\"" << style << "\">" << tip << "</path>\n";
      break;
    default:  // '|'
      o << "<path class=\"" << cls << "\" d=\"M" << num(X) << ',' << num(Y - s / 2) << " L" << num(X) << ','
        << num(Y + s / 2) << "\" style=\"" << style << "\">" << tip << "</path>\n";
  }
}

void Plot::text(double x, double y, const std::string& s, const std::string& style) {
  doc_.out() << "<text x=\"" << num(px(x)) << "\" y=\"" << num(py(y)) << "\" style=\"" << style << "\">" << esc(s)
             << "</text>\n";
}

}  // namespace rdv::sil::report
