// sil/maps/map_render.hpp — pictures of a coast map and its signed distance field (host-only).
// Owns: the colour scheme and layout of the map pictures in docs/img/. Never: computes the field
// itself (it samples the firmware's CoastMap, so the picture shows what the planner sees).
#pragma once
#include <string>

#include "firmware/world/coast_map.hpp"
#include "sil/maps/png_io.hpp"

namespace rdv::sil::maps {

struct RenderOptions {
  int scale = 2;        // output pixels per map cell
  bool field = false;   // shade the signed distance field in bands instead of the plain mask
  double band_m = 0.0;  // field band width; 0 = automatic (about 1/40 of the map side)
  std::string title;    // SVG only
};

// The map (or its field) as an RGB image, north up, sampled with CoastMap::clearance_m at each
// output pixel centre; pixels where the field changes sign are drawn as the coast line.
RgbImage render_image(const world::CoastMap& map, const RenderOptions& opt);
// An SVG: the image embedded as PNG, axes in km of the local frame, title and legend.
std::string render_svg(const world::CoastMap& map, const RenderOptions& opt, std::string& svg_out);

}  // namespace rdv::sil::maps
