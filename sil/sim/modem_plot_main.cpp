// sil/sim/modem_plot_main.cpp — picture of the acoustic channel for docs/sil.md: the DUNE
// delivery probability against range for several frame sizes (our defaults and DUNE's), and
// the delivery rate measured by pushing frames through ModemChannel (all loss terms on).
// Host tool: rdv-modemplot --out docs/img/modem_channel.svg [--seed N] [--frames N]
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sil/plot/svg.hpp"
#include "sil/sim/modem_channel.hpp"

namespace {

using rdv::sil::sim::Endpoint;
using rdv::sil::sim::ModemChannel;
using rdv::sil::sim::ModemChannelParams;

// Delivered fraction of `frames` 32-byte frames sent leader -> follower at range_m, one every
// 10 s (never busy), with every loss term of `p`.
double measured_delivery(const ModemChannelParams& p, std::uint64_t seed, double range_m, int frames) {
  ModemChannel ch(p, seed);
  ch.set_position(Endpoint::Leader, Eigen::Vector3d(0.0, 0.0, 50.0));
  ch.set_position(Endpoint::Follower, Eigen::Vector3d(range_m, 0.0, 50.0));
  rdv::hal::ModemFrame f;
  f.length = 32;
  for (int i = 0; i < frames; ++i) ch.transmit(Endpoint::Leader, f, static_cast<rdv::hal::TimeUs>(i) * 10000000u);
  ch.advance(static_cast<rdv::hal::TimeUs>(frames + 10) * 10000000u);
  return static_cast<double>(ch.stats().delivered) / frames;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Acoustic modem channel: delivery probability vs range and frame size"};
  std::string out = "docs/img/modem_channel.svg";
  std::uint64_t seed = 1;
  int frames = 5000;
  app.add_option("--out", out, "SVG file to write");
  app.add_option("--seed", seed, "channel seed for the measured points");
  app.add_option("--frames", frames, "frames per measured point")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  const ModemChannelParams ours;
  const ModemChannelParams dune = ModemChannelParams::dune_defaults();
  const ModemChannel model_ours(ours, seed), model_dune(dune, seed);
  const double r_max = 6500.0;

  rdv::plot::Viewport vp;
  vp.x0 = -900.0;
  vp.x1 = r_max + 300.0;
  vp.y0 = -0.16;
  vp.y1 = 1.08;
  vp.width_px = 760;
  vp.height_px = 440;
  rdv::plot::Svg svg(vp);
  svg.rect_px(0, 0, vp.width_px, vp.height_px + 110, "fill:white");
  // Axes, grid and ticks.
  for (int k = 0; k <= 10; ++k) {
    const double y = k * 0.1;
    svg.line(0.0, y, r_max, y, k == 0 ? "stroke:black;stroke-width:1" : "stroke:#ddd;stroke-width:0.5");
    if (k % 2 == 0) {
      char b[16];
      std::snprintf(b, sizeof b, "%.1f", y);
      svg.text(-420.0, y - 0.012, b, "font-size:11px");
    }
  }
  for (int r = 0; r <= 6500; r += 500) {
    svg.line(r, 0.0, r, 1.0, r == 0 ? "stroke:black;stroke-width:1" : "stroke:#eee;stroke-width:0.5");
    if (r % 1000 == 0) svg.text(r - 120.0, -0.06, std::to_string(r), "font-size:11px");
  }
  svg.text(2300.0, -0.13, "range between the modems (m)", "font-size:12px");
  svg.text_px(8, 14, "delivery probability", "font-size:12px");

  struct Curve {
    const ModemChannel* model;
    std::size_t bytes;
    std::string style, label;
  };
  const std::vector<Curve> curves = {
      {&model_ours, 32, "stroke:#1f77b4;stroke-width:2", "default, 32-byte frame (one rate-0 packet)"},
      {&model_ours, 256, "stroke:#1f77b4;stroke-width:2;stroke-dasharray:6,4", "default, 256 bytes (8 frames' worth)"},
      {&model_dune, 32, "stroke:#d62728;stroke-width:2", "DUNE defaults, 32 bytes"},
      {&model_dune, 256, "stroke:#d62728;stroke-width:2;stroke-dasharray:6,4", "DUNE defaults, 256 bytes"},
  };
  for (const Curve& c : curves) {
    std::vector<double> xs, ys;
    for (double r = 0.0; r <= r_max; r += 25.0) {
      xs.push_back(r);
      ys.push_back(c.model->delivery_probability(r, c.bytes));
    }
    svg.polyline(xs, ys, c.style);
  }
  // Expected total with burst and extra loss, and the measured points.
  {
    std::vector<double> xs, ys;
    const double keep = (1.0 - model_ours.burst_stationary_loss()) * (1.0 - ours.extra_loss_probability);
    for (double r = 0.0; r <= r_max; r += 25.0) {
      xs.push_back(r);
      ys.push_back(model_ours.delivery_probability(r, 32) * keep);
    }
    svg.polyline(xs, ys, "stroke:#2ca02c;stroke-width:1.5;stroke-dasharray:2,3");
  }
  std::printf("range_m,p_range_size_32B,p_expected_total_32B,measured_32B\n");
  const double keep = (1.0 - model_ours.burst_stationary_loss()) * (1.0 - ours.extra_loss_probability);
  std::uint64_t point = 0;
  for (double r = 0.0; r <= r_max; r += 500.0) {
    // A seed per point, so the Gilbert-Elliott realisations are independent between points.
    const double m = measured_delivery(ours, seed * 1000u + point++, r, frames);
    svg.circle(r, m, 45.0, "fill:#2ca02c;stroke:black;stroke-width:0.5");
    std::printf("%.0f,%.4f,%.4f,%.4f\n", r, model_ours.delivery_probability(r, 32),
                model_ours.delivery_probability(r, 32) * keep, m);
  }

  // Legend under the plot.
  double ly = vp.height_px + 20;
  auto legend = [&](const std::string& style, const std::string& label, bool dot) {
    if (dot)
      svg.raw("<circle cx=\"40\" cy=\"" + std::to_string(ly - 4) +
              "\" r=\"4\" style=\"fill:#2ca02c;stroke:black;stroke-width:0.5\"/>");
    else
      svg.raw("<line x1=\"20\" y1=\"" + std::to_string(ly - 4) + "\" x2=\"60\" y2=\"" + std::to_string(ly - 4) +
              "\" style=\"" + style + "\"/>");
    svg.text_px(70, ly, label, "font-size:11px");
    ly += 15;
  };
  for (const Curve& c : curves) legend(c.style, c.label, false);
  legend("stroke:#2ca02c;stroke-width:1.5;stroke-dasharray:2,3",
         "default, 32 bytes, times (1 - Gilbert-Elliott stationary loss) (1 - extra loss)", false);
  legend("",
         "measured through ModemChannel: " + std::to_string(frames) + " frames per point, seed " +
             std::to_string(seed) + " x 1000 + point (all loss terms)",
         true);
  if (!svg.write(out, 110)) {
    std::fprintf(stderr, "rdv-modemplot: cannot write %s\n", out.c_str());
    return 1;
  }
  std::fprintf(stderr, "wrote %s\n", out.c_str());
  return 0;
}
