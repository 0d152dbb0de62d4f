// sil/report/chart.hpp — static SVG building blocks for the mission report: a document with an
// id, plot areas with linear or log axes, ticks, clipped series and markers. Host-only; emits
// plain SVG text (no script, no external reference) to be inlined in the HTML page.
#pragma once
#include <sstream>
#include <string>
#include <vector>

namespace rdv::sil::report {

std::string num(double v, int decimals = 1);
std::string esc(const std::string& s);  // XML/HTML text and attribute escaping

// "Nice" tick values (1, 2, 5 x 10^k steps) covering [lo, hi] with about n ticks.
std::vector<double> nice_ticks(double lo, double hi, int n);
// A colour for item i of n: a sequential palette from orange (first) to deep purple (last).
std::string sequence_colour(std::size_t i, std::size_t n);

class SvgDoc {
 public:
  SvgDoc(std::string id, double width_px, double height_px, std::string label);
  std::ostringstream& out() { return body_; }
  const std::string& id() const { return id_; }
  std::string next_clip_id() { return id_ + "-clip" + std::to_string(clips_++); }
  std::string str() const;
  double width() const { return w_; }
  double height() const { return h_; }

 private:
  std::string id_;
  double w_, h_;
  std::string label_;
  std::ostringstream body_;
  int clips_ = 0;
};

// A plot area at (x, y) px in `doc`, w x h px, showing data x0..x1 and y0..y1. With ylog the y
// range is in data units (> 0) and drawn on log10; values <= 0 are drawn at y0 (the floor).
class Plot {
 public:
  Plot(SvgDoc& doc, double x, double y, double w, double h, double x0, double x1, double y0, double y1,
       bool ylog = false, bool yflip = false);
  double px(double x) const;
  double py(double y) const;
  // Frame, grid, tick labels, axis labels and the title above the area. y tick labels are
  // value * y_tick_scale; y_tick_scale 0 draws no y ticks.
  void axes(const std::string& xlabel, const std::string& ylabel, const std::string& title, double y_tick_scale = 1.0);
  // A series; NaN values break the line. `cls` marks data elements (the page's self-check).
  void line(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& style,
            const std::string& tooltip = "", const std::string& cls = "data");
  void hline(double y, const std::string& style, const std::string& label = "");
  void vline(double x, const std::string& style, const std::string& label = "");
  void band(double xa, double xb, const std::string& style, const std::string& tooltip = "");
  // shape: 'o' circle, 'x' cross, '^' triangle, 's' square, '|' tick.
  void marker(double x, double y, char shape, double size_px, const std::string& style, const std::string& tooltip = "",
              const std::string& cls = "data");
  void text(double x, double y, const std::string& s, const std::string& style);
  void begin_clip();  // following elements are clipped to the area, until end_clip()
  void end_clip();
  double x_px() const { return x_; }
  double y_px() const { return y_; }
  double w_px() const { return w_; }
  double h_px() const { return h_; }

 private:
  double ty(double y) const;
  SvgDoc& doc_;
  double x_, y_, w_, h_, x0_, x1_, y0_, y1_;
  bool ylog_, yflip_;
  std::string clip_id_;
};

}  // namespace rdv::sil::report
