// rdv-oceanplot — pictures of the ocean model for docs/, and forecast files.
//   rdv-oceanplot currents --seed 1 --time 0 --out docs/img/currents_t0.svg
//   rdv-oceanplot currents --forecast f.csv --out f.svg   (a gridded field read from a file,
//                                                          drawn through the firmware's CurrentField)
//   rdv-oceanplot forecast --seed 1 --time 0 --out f.csv  (the truth sampled on the forecast grid)
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "firmware/world/current_field.hpp"
#include "sil/ocean/currents_grid.hpp"
#include "sil/ocean/currents_truth.hpp"
#include "sil/plot/svg.hpp"

namespace {

struct FieldOptions {
  rdv::sil::VortexFieldParams params;
  double time_s = 0.0;
};

void add_field_options(CLI::App* cmd, FieldOptions& o) {
  cmd->add_option("--seed", o.params.seed, "scenario seed of the vortex field");
  cmd->add_option("--time", o.time_s, "simulated time, s (Eq. 22 steps every update period)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--vortices", o.params.vortex_count, "number of Lamb vortices")->check(CLI::Range(1, 10000));
  cmd->add_option("--peak", o.params.peak_speed_mps, "peak current speed at t = 0, m/s")
      ->check(CLI::Range(0.001, 100.0));
  cmd->add_option("--radius-min", o.params.radius_min_m, "smallest vortex radius l, m");
  cmd->add_option("--radius-max", o.params.radius_max_m, "largest vortex radius l, m");
  cmd->add_option("--time-noise", o.params.time_noise, "relative Eq. 22 noise (paper 0.1-0.8)");
  cmd->add_option("--update-rate", o.params.update_rate, "U_R^C of Eq. 22");
  cmd->add_option("--layer-noise", o.params.layer_noise, "relative plane-to-plane noise");
}

// A perceptually ordered ramp (viridis stops) for speed in [0, 1].
std::string ramp(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int a = std::min(3, static_cast<int>(t));
  const double f = t - a;
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(stops[a][0] + f * (stops[a + 1][0] - stops[a][0])),
                static_cast<int>(stops[a][1] + f * (stops[a + 1][1] - stops[a][1])),
                static_cast<int>(stops[a][2] + f * (stops[a + 1][2] - stops[a][2])));
  return b;
}

struct Area {
  double n0, e0, n_size, e_size;
};

// Speed as colour cells, velocity as arrows (subsampled to keep the file small), a legend.
bool draw(const std::string& out, const Area& a, double depth_m, int cells, int arrows, double scale_mps,
          const std::function<rdv::sil::CurrentVelocity(double, double)>& vel, const std::string& title,
          const std::vector<rdv::sil::Vortex>* centres) {
  rdv::plot::Viewport vp;
  vp.x0 = a.e0;
  vp.x1 = a.e0 + a.e_size;
  vp.y0 = a.n0;
  vp.y1 = a.n0 + a.n_size;
  vp.width_px = 640;
  vp.height_px = 640 * a.n_size / a.e_size;
  rdv::plot::Svg svg(vp);
  const double ce = a.e_size / cells, cn = a.n_size / cells;
  double vmax = 0.0;
  for (int r = 0; r < cells; ++r)
    for (int c = 0; c < cells; ++c) {
      const auto v = vel(a.n0 + (r + 0.5) * cn, a.e0 + (c + 0.5) * ce);
      const double s = std::hypot(v.u_mps, v.v_mps);
      vmax = std::max(vmax, s);
      svg.rect(a.e0 + c * ce, a.n0 + r * cn, ce * 1.02, cn * 1.02, "fill:" + ramp(s / scale_mps) + ";stroke:none");
    }
  const double ae = a.e_size / arrows, an = a.n_size / arrows;
  const double len = 0.9 * std::min(ae, an) / scale_mps;  // world metres per m/s
  for (int r = 0; r < arrows; ++r)
    for (int c = 0; c < arrows; ++c) {
      const double n = a.n0 + (r + 0.5) * an, e = a.e0 + (c + 0.5) * ae;
      const auto v = vel(n, e);
      // Arrow centred on its point; x = east (v), y = north (u).
      svg.arrow(e - 0.5 * len * v.v_mps, n - 0.5 * len * v.u_mps, len * v.v_mps, len * v.u_mps,
                "stroke:#ffffff;stroke-width:1.1;fill:none");
    }
  if (centres != nullptr)
    for (const auto& vx : *centres)
      if (vx.north_m >= a.n0 && vx.north_m <= a.n0 + a.n_size && vx.east_m >= a.e0 && vx.east_m <= a.e0 + a.e_size)
        svg.circle(vx.east_m, vx.north_m, 12.0,
                   vx.strength_m2ps > 0 ? "fill:#ff5050;stroke:none" : "fill:#50a0ff;stroke:none");
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s, depth %.0f m: max %.2f m/s on this sampling; colour 0..%.2f m/s", title.c_str(),
                depth_m, vmax, scale_mps);
  svg.text_px(6, vp.height_px + 16, rdv::plot::escape_xml(buf), "font-size:12px;font-family:sans-serif");
  svg.text_px(
      6, vp.height_px + 32,
      centres != nullptr
          ? "north up, east right; arrows: (u north, v east); dots: vortex centres (red G > 0 clockwise, blue G < 0)"
          : "north up, east right; arrows: (u north, v east)",
      "font-size:11px;font-family:sans-serif");
  for (int i = 0; i < 20; ++i)
    svg.rect_px(420 + i * 10, vp.height_px + 38, 10, 8, "fill:" + ramp(i / 19.0) + ";stroke:none");
  if (!svg.write(out, 52)) {
    std::fprintf(stderr, "rdv-oceanplot: cannot write %s\n", out.c_str());
    return false;
  }
  std::printf("wrote %s\n", out.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rdv-oceanplot: pictures of the SIL ocean model and forecast files"};
  app.require_subcommand(1);

  FieldOptions cur;
  std::string cur_out = "currents.svg", cur_forecast;
  double depth_m = 0.0, scale_mps = 0.0;
  int cells = 32, arrows = 20;
  bool centres = true;
  auto* c = app.add_subcommand("currents", "draw the current field (speed colours, velocity arrows)");
  add_field_options(c, cur);
  c->add_option("--out", cur_out, "SVG file to write");
  c->add_option("--depth", depth_m, "depth of the drawn slice, m")->check(CLI::Range(0.0, 1e4));
  c->add_option("--cells", cells, "colour cells per side")->check(CLI::Range(4, 100));
  c->add_option("--arrows", arrows, "arrows per side")->check(CLI::Range(2, 60));
  c->add_option("--scale", scale_mps, "speed at the top of the colour ramp (default: --peak)");
  c->add_option("--forecast", cur_forecast, "draw a gridded forecast file instead of the truth");
  c->add_flag("!--no-centres", centres, "do not mark the vortex centres");

  FieldOptions fc;
  std::string fc_out = "forecast.csv";
  auto* f = app.add_subcommand("forecast", "write the truth sampled on the default forecast grid as a CSV file");
  add_field_options(f, fc);
  f->add_option("--out", fc_out, "CSV file to write");

  CLI11_PARSE(app, argc, argv);
  try {
    if (c->parsed()) {
      if (scale_mps <= 0.0) scale_mps = cur.params.peak_speed_mps;
      if (!cur_forecast.empty()) {
        rdv::sil::ForecastGrid g;
        std::string err;
        if (!rdv::sil::load_forecast_csv(cur_forecast, g, err)) {
          std::fprintf(stderr, "rdv-oceanplot: %s\n", err.c_str());
          return 1;
        }
        static rdv::world::CurrentField field;  // large: static, as in the firmware
        const rdv::Status st = field.init(g.view());
        if (st != rdv::Status::Ok) {
          std::fprintf(stderr, "rdv-oceanplot: %s: forecast refused by CurrentField::init: %s\n", cur_forecast.c_str(),
                       rdv::to_string(st));
          return 1;
        }
        const Area a{g.spec.origin_north_m, g.spec.origin_east_m, (g.spec.nx - 1) * g.spec.spacing_xy_m,
                     (g.spec.ny - 1) * g.spec.spacing_xy_m};
        auto vel = [&](double n, double e) {
          const rdv::Vec3f s = field.sample(static_cast<float>(n), static_cast<float>(e), static_cast<float>(depth_m));
          return rdv::sil::CurrentVelocity{s.x(), s.y(), s.z()};
        };
        return draw(cur_out, a, depth_m, cells, arrows, scale_mps, vel, "forecast " + cur_forecast, nullptr) ? 0 : 1;
      }
      rdv::sil::LambVortexField field(cur.params);
      field.advance_to(cur.time_s);
      const auto& p = field.params();
      const Area a{p.north_min_m, p.east_min_m, p.north_size_m, p.east_size_m};
      auto vel = [&](double n, double e) { return field.velocity(n, e, depth_m); };
      char title[128];
      std::snprintf(title, sizeof title, "%d Lamb vortices, seed %llu, t = %.0f s", p.vortex_count,
                    static_cast<unsigned long long>(p.seed), cur.time_s);
      // Centres of the plane at or above the drawn depth.
      const int k = p.layers == 0 ? 0 : std::min(p.layers, static_cast<int>(depth_m / (p.depth_m / p.layers)));
      return draw(cur_out, a, depth_m, cells, arrows, scale_mps, vel, title, centres ? &field.plane(k) : nullptr) ? 0
                                                                                                                  : 1;
    }
    if (f->parsed()) {
      rdv::sil::LambVortexField field(fc.params);
      field.advance_to(fc.time_s);
      const rdv::sil::ForecastGrid g = rdv::sil::sample_forecast(field, rdv::sil::default_forecast_grid(fc.params));
      std::string err;
      if (!rdv::sil::write_forecast_csv(fc_out, g, err)) {
        std::fprintf(stderr, "rdv-oceanplot: %s\n", err.c_str());
        return 1;
      }
      std::printf("wrote %s (%d x %d x %d nodes, %.1f m spacing)\n", fc_out.c_str(), g.spec.nx, g.spec.ny, g.spec.nz,
                  g.spec.spacing_xy_m);
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rdv-oceanplot: %s\n", e.what());
    return 1;
  }
  return 2;
}
