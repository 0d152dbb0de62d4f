// sil/maps/map_render.cpp — map and distance-field pictures.
#include "sil/maps/map_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sil/plot/svg.hpp"

namespace rdv::sil::maps {
namespace {

struct Rgb {
  double r, g, b;
};
Rgb mix(Rgb a, Rgb b, double t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }

constexpr Rgb kWaterNear{222, 235, 247}, kWaterFar{33, 102, 172};
constexpr Rgb kLandNear{246, 232, 195}, kLandFar{140, 81, 10};
constexpr Rgb kWaterPlain{190, 220, 245}, kLandPlain{150, 135, 105}, kCoast{20, 20, 20};

double auto_band(const world::CoastMap& map) {
  const double side = std::max(map.rows(), map.cols()) * static_cast<double>(map.cell_m());
  const double raw = side / 40.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

// Colour of a field value: banded (constant within a band) so the picture compresses well and
// the bands read as contour lines; 8 bands from the coast to the darkest shade.
Rgb field_colour(double d, double band) {
  const double bands = 8.0;
  if (d > 0.0) {
    const double t = std::min(std::floor(d / band), bands) / bands;
    return mix(kWaterNear, kWaterFar, t);
  }
  const double t = std::min(std::floor(-d / band), bands) / bands;
  return mix(kLandNear, kLandFar, t);
}

std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned v = (in[i] << 16) | ((i + 1 < in.size() ? in[i + 1] : 0) << 8) | (i + 2 < in.size() ? in[i + 2] : 0);
    o += k[(v >> 18) & 63];
    o += k[(v >> 12) & 63];
    o += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    o += i + 2 < in.size() ? k[v & 63] : '=';
  }
  return o;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

RgbImage render_image(const world::CoastMap& map, const RenderOptions& opt) {
  const int s = std::max(1, opt.scale);
  RgbImage img;
  img.width = static_cast<std::uint32_t>(map.cols()) * s;
  img.height = static_cast<std::uint32_t>(map.rows()) * s;
  img.rgb.assign(static_cast<std::size_t>(img.width) * img.height * 3u, 0);
  const double band = opt.band_m > 0.0 ? opt.band_m : auto_band(map);
  const double px_m = map.cell_m() / static_cast<double>(s);
  std::vector<float> d(static_cast<std::size_t>(img.width) * img.height);
  for (std::uint32_t y = 0; y < img.height; ++y) {
    const float north = static_cast<float>(map.north_m() - (y + 0.5) * px_m);
    for (std::uint32_t x = 0; x < img.width; ++x) {
      const float east = static_cast<float>(map.west_m() + (x + 0.5) * px_m);
      d[static_cast<std::size_t>(y) * img.width + x] = map.clearance_m(north, east);
    }
  }
  for (std::uint32_t y = 0; y < img.height; ++y) {
    for (std::uint32_t x = 0; x < img.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * img.width + x;
      const bool wet = d[i] > 0.0f;
      bool coast = false;
      if (x + 1 < img.width && (d[i + 1] > 0.0f) != wet) coast = true;
      if (y + 1 < img.height && (d[i + img.width] > 0.0f) != wet) coast = true;
      Rgb c = opt.field ? field_colour(d[i], band) : (wet ? kWaterPlain : kLandPlain);
      if (coast && (opt.field || s > 1)) c = kCoast;
      img.rgb[3 * i + 0] = static_cast<std::uint8_t>(std::lround(c.r));
      img.rgb[3 * i + 1] = static_cast<std::uint8_t>(std::lround(c.g));
      img.rgb[3 * i + 2] = static_cast<std::uint8_t>(std::lround(c.b));
    }
  }
  return img;
}

std::string render_svg(const world::CoastMap& map, const RenderOptions& opt, std::string& svg_out) {
  const RgbImage img = render_image(map, opt);
  std::vector<std::uint8_t> png;
  if (std::string e = encode_png(img, png); !e.empty()) return e;
  const double w_km = (map.east_m() - map.west_m()) / 1000.0;
  const double h_km = (map.north_m() - map.south_m()) / 1000.0;
  const double w0 = map.west_m() / 1000.0, s0 = map.south_m() / 1000.0;
  plot::Viewport vp;
  const double mx = 0.13 * w_km, my = 0.08 * h_km;
  vp.x0 = w0 - mx;
  vp.x1 = w0 + w_km + 0.04 * w_km;
  vp.y0 = s0 - my;
  vp.y1 = s0 + h_km + 0.07 * h_km;
  vp.width_px = std::min(900.0, img.width * 1.2);
  vp.height_px = vp.width_px * (vp.y1 - vp.y0) / (vp.x1 - vp.x0);
  plot::Svg svg(vp);
  svg.rect_px(0, 0, vp.width_px, vp.height_px + 60, "fill:white");
  const double ix = vp.px(w0), iy = vp.py(s0 + h_km), iw = vp.px(w0 + w_km) - ix, ih = vp.py(s0) - iy;
  svg.raw("<image x=\"" + fmt("%.2f", ix) + "\" y=\"" + fmt("%.2f", iy) + "\" width=\"" + fmt("%.2f", iw) +
          "\" height=\"" + fmt("%.2f", ih) + "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" " +
          "href=\"data:image/png;base64," + base64(png) + "\"/>");
  svg.rect(w0, s0, w_km, h_km, "fill:none;stroke:black;stroke-width:1");
  // Ticks: a "nice" step giving 4-8 ticks per axis.
  double step = 0.5;
  for (double m : {0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0})
    if (w_km / m <= 8.0) {
      step = m;
      break;
    }
  const char* tf = step < 1.0 ? "%.1f" : "%.0f";
  for (double t = std::ceil(w0 / step) * step; t <= w0 + w_km + 1e-9; t += step) {
    svg.line(t, s0, t, s0 - 0.012 * h_km, "stroke:black;stroke-width:1");
    svg.text_px(vp.px(t) - 8, vp.py(s0) + 16, fmt(tf, t), "font-size:11px");
  }
  for (double t = std::ceil(s0 / step) * step; t <= s0 + h_km + 1e-9; t += step) {
    svg.line(w0, t, w0 - 0.012 * w_km, t, "stroke:black;stroke-width:1");
    svg.text_px(vp.px(w0) - 34, vp.py(t) + 4, fmt(tf, t), "font-size:11px");
  }
  svg.text_px(vp.px(w0 + 0.5 * w_km) - 40, vp.py(s0) + 32, "east (km, local)", "font-size:12px");
  svg.text_px(6, vp.py(s0 + 0.5 * h_km), "north (km)", "font-size:12px");
  if (!opt.title.empty()) svg.text_px(vp.px(w0), 16, opt.title, "font-size:14px;font-weight:bold");
  // Legend under the plot.
  const double ly = vp.height_px + 14;
  if (opt.field) {
    const double band = opt.band_m > 0.0 ? opt.band_m : auto_band(map);
    double x = 10;
    for (int b = 8; b >= 0; --b) {
      const Rgb c = field_colour(-(b + 0.5) * band, band);
      svg.rect_px(x, ly, 22, 14,
                  "fill:rgb(" + fmt("%.0f", c.r) + "," + fmt("%.0f", c.g) + "," + fmt("%.0f", c.b) + ")");
      x += 22;
    }
    for (int b = 0; b <= 8; ++b) {
      const Rgb c = field_colour((b + 0.5) * band, band);
      svg.rect_px(x, ly, 22, 14,
                  "fill:rgb(" + fmt("%.0f", c.r) + "," + fmt("%.0f", c.g) + "," + fmt("%.0f", c.b) + ")");
      x += 22;
    }
    svg.text_px(10, ly + 30, "-" + fmt("%g", 8 * band) + " m (land)", "font-size:11px");
    svg.text_px(10 + 9 * 22 - 4, ly + 30, "0", "font-size:11px");
    svg.text_px(10 + 18 * 22 - 70, ly + 30, "+" + fmt("%g", 8 * band) + " m (water)", "font-size:11px");
    svg.text_px(10 + 18 * 22 + 14, ly + 11,
                "signed clearance, bands of " + fmt("%g", band) + " m; black = zero level (coast)", "font-size:11px");
  } else {
    svg.rect_px(10, ly, 22, 14, "fill:rgb(190,220,245);stroke:black;stroke-width:0.5");
    svg.text_px(38, ly + 11, "water", "font-size:11px");
    svg.rect_px(90, ly, 22, 14, "fill:rgb(150,135,105);stroke:black;stroke-width:0.5");
    svg.text_px(118, ly + 11, "land (and outside the raster)", "font-size:11px");
    svg.text_px(10, ly + 30,
                std::to_string(map.rows()) + " x " + std::to_string(map.cols()) + " cells of " +
                    fmt("%g", map.cell_m()) + " m; coast drawn where the field changes sign",
                "font-size:11px");
  }
  svg_out = svg.str(50);
  return {};
}

}  // namespace rdv::sil::maps
