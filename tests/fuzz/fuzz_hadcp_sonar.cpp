// tests/fuzz/fuzz_hadcp_sonar.cpp — libFuzzer target for the sensor input validation of the world
// model: HADCP profiles into world::CurrentField::assimilate and forward-looking sonar scans into
// world::ObstacleTracker::update (firmware/world/), each with the navigation pose it comes with.
//
// Input (fuzz_support.hpp ByteReader; floats are in-range, special (NaN, inf, max, ...) or raw):
//   header: flags (bit 0: forecast grid from the input, else the fixed 12 x 12 x 5 grid) and, if
//           set, nx ny nz (raw bytes), spacing_xy spacing_z origin_n origin_e origin_d u v w
//   then up to 64 records: kind (bit 0: sonar, else HADCP; bit 1: advance_to before it), the
//           NavEstimate (time, n, e, d, heading, pitch, 3 velocities, sigma, valid), then either
//           a HadcpProfile (time, beam heading, depth, count (raw, may exceed 32), cells) or a
//           SonarScan (time, count (raw), contacts). Times are "previous + int16 ms" unless the
//           time's mode byte is >= 0xF0 (then a raw int64, negative and huge values included).
// Properties (FUZZ_CHECK), after every call: every grid node and every sample is finite; every
// track's state, covariance and radius, and every forecast, is finite; each profile/scan is
// counted once (used or rejected), and no cell or contact of an accepted one goes uncounted.
#include <cstddef>
#include <cstdint>

#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_forecast.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "hal/types.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using namespace rdv;
using rdv::fuzz::ByteReader;

namespace {

constexpr std::size_t kMaxRecords = 64;
constexpr std::size_t kGridNodes = cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers;

// Large objects: static (CurrentField is ~171 KB).
world::CurrentField g_field;
world::ObstacleTracker g_tracker;
float g_u[kGridNodes], g_v[kGridNodes], g_w[kGridNodes];
world::ObstacleForecast g_forecasts[cap::kMaxTracks];

hal::TimeUs read_time(ByteReader& in, hal::TimeUs previous) {
  const std::uint8_t mode = in.u8();
  if (mode >= 0xF0) return in.i64();
  const auto delta_ms = static_cast<std::int16_t>(static_cast<std::uint16_t>(in.be(2)));
  // Wrapping add in unsigned: the fuzzer may have put `previous` anywhere in int64.
  return static_cast<hal::TimeUs>(static_cast<std::uint64_t>(previous) +
                                  static_cast<std::uint64_t>(static_cast<std::int64_t>(delta_ms) * 1000));
}

hal::NavEstimate read_nav(ByteReader& in, hal::TimeUs previous) {
  hal::NavEstimate nav;
  nav.time_us = read_time(in, previous);
  nav.north_m = in.f64(-500.0, 4000.0);
  nav.east_m = in.f64(-500.0, 4000.0);
  nav.depth_m = in.f64(-10.0, 1010.0);
  nav.heading_rad = in.f32(-7.0f, 7.0f);
  nav.pitch_rad = in.f32(-1.6f, 1.6f);
  nav.vel_north_mps = in.f32(-3.0f, 3.0f);
  nav.vel_east_mps = in.f32(-3.0f, 3.0f);
  nav.vel_down_mps = in.f32(-3.0f, 3.0f);
  nav.position_sigma_m = in.f32(0.0f, 50.0f);
  nav.valid = in.flag();  // a bool is set from a bit, never memcpy'd (any other byte is UB)
  return nav;
}

void init_field(ByteReader& in, bool from_input) {
  hal::CurrentForecastView f;
  std::uint16_t nx = 12, ny = 12, nz = 5;
  float sxy = 300.0f, sz = 25.0f, on = 0.0f, oe = 0.0f, od = 0.0f, u = 0.2f, v = -0.1f, w = 0.0f;
  if (from_input) {
    nx = in.u8();
    ny = in.u8();
    nz = in.u8();
    sxy = in.f32(0.0f, 1000.0f);
    sz = in.f32(0.0f, 200.0f);
    on = in.f32(-1000.0f, 1000.0f);
    oe = in.f32(-1000.0f, 1000.0f);
    od = in.f32(-10.0f, 100.0f);
    u = in.f32(-25.0f, 25.0f);
    v = in.f32(-25.0f, 25.0f);
    w = in.f32(-1.0f, 1.0f);
  }
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  const std::size_t fill = n < kGridNodes ? n : kGridNodes;  // init must refuse more than capacity
  for (std::size_t i = 0; i < fill; ++i) {
    const float s = 0.001f * static_cast<float>(i % 97);
    g_u[i] = u + s;
    g_v[i] = v - s;
    g_w[i] = w;
  }
  f.u_mps = g_u;
  f.v_mps = g_v;
  f.w_mps = g_w;
  f.nx = nx;
  f.ny = ny;
  f.nz = nz;
  f.spacing_xy_m = sxy;
  f.spacing_z_m = sz;
  f.origin_north_m = on;
  f.origin_east_m = oe;
  f.origin_depth_m = od;
  // A grid larger than capacity is refused before any node is read (n > kGridNodes never reads
  // past g_u: init checks the sizes first; ASan would report it otherwise).
  (void)g_field.init(f);
}

void check_field(const hal::HadcpProfile& p, const hal::NavEstimate& nav) {
  if (!g_field.ready()) return;
  for (std::uint16_t k = 0; k < g_field.nz(); ++k)
    for (std::uint16_t j = 0; j < g_field.ny(); ++j)
      for (std::uint16_t i = 0; i < g_field.nx(); ++i) {
        const Vec3f x = g_field.node(i, j, k);
        FUZZ_CHECK(fuzz::finite(x.x()) && fuzz::finite(x.y()) && fuzz::finite(x.z()));
      }
  const float pts[3][3] = {{static_cast<float>(nav.north_m), static_cast<float>(nav.east_m), p.depth_m},
                           {p.cells[0].range_m, p.beam_heading_rad, p.depth_m},
                           {1000.0f, 1000.0f, 30.0f}};
  for (const auto& q : pts) {
    const Vec3f s = g_field.sample(q[0], q[1], q[2]);
    FUZZ_CHECK(fuzz::finite(s.x()) && fuzz::finite(s.y()) && fuzz::finite(s.z()));
  }
}

void check_tracker() {
  FUZZ_CHECK(g_tracker.track_count() <= cap::kMaxTracks);
  for (std::size_t i = 0; i < g_tracker.track_count(); ++i) {
    const world::ObstacleTrack& t = g_tracker.track(i);
    FUZZ_CHECK(t.x.allFinite());
    FUZZ_CHECK(t.P.allFinite());
    FUZZ_CHECK(fuzz::finite(t.radius_m) && t.radius_m >= 0.0f);
  }
  const std::size_t n = g_tracker.forecasts(g_forecasts, cap::kMaxTracks);
  FUZZ_CHECK(n == g_tracker.confirmed_count());
  for (std::size_t i = 0; i < n; ++i) {
    const world::ObstacleForecast& f = g_forecasts[i];
    for (float t : {0.0f, 60.0f, 600.0f}) {
      const Vec3f c = f.centre_at(t);
      FUZZ_CHECK(c.allFinite());
      FUZZ_CHECK(fuzz::finite(f.boundary_at(t)));
    }
  }
}

void hadcp_record(ByteReader& in, const hal::NavEstimate& nav) {
  hal::HadcpProfile p;
  p.time_us = read_time(in, nav.time_us);
  p.beam_heading_rad = in.f32(-7.0f, 7.0f);
  p.depth_m = in.f32(-10.0f, 1010.0f);
  p.count = in.u8();
  const std::size_t cells = p.count < hal::kHadcpMaxCells ? p.count : hal::kHadcpMaxCells;
  for (std::size_t c = 0; c < cells; ++c) {
    p.cells[c].range_m = in.f32(-10.0f, 200.0f);
    p.cells[c].vel_north_mps = in.f32(-6.0f, 6.0f);
    p.cells[c].vel_east_mps = in.f32(-6.0f, 6.0f);
    p.cells[c].correlation = in.f32(-0.2f, 1.2f);
  }
  const world::CurrentFieldStats before = g_field.stats();
  const Status s = g_field.assimilate(p, nav);
  const world::CurrentFieldStats& after = g_field.stats();
  FUZZ_CHECK((after.profiles_used - before.profiles_used) + (after.profiles_rejected - before.profiles_rejected) <= 1);
  if (s == Status::Ok || s == Status::Empty) {
    FUZZ_CHECK(p.count <= hal::kHadcpMaxCells);
    FUZZ_CHECK((after.cells_used - before.cells_used) + (after.cells_rejected - before.cells_rejected) == p.count);
  } else {
    FUZZ_CHECK(after.profiles_rejected == before.profiles_rejected + 1);
    FUZZ_CHECK(after.cells_used == before.cells_used);
  }
  check_field(p, nav);
}

void sonar_record(ByteReader& in, const hal::NavEstimate& nav) {
  hal::SonarScan scan;
  scan.time_us = read_time(in, nav.time_us);
  scan.count = in.u8();
  const std::size_t n = scan.count < hal::kSonarMaxContacts ? scan.count : hal::kSonarMaxContacts;
  for (std::size_t c = 0; c < n; ++c) {
    scan.contacts[c].range_m = in.f32(-10.0f, 250.0f);
    scan.contacts[c].bearing_rad = in.f32(-4.0f, 4.0f);
    scan.contacts[c].elevation_rad = in.f32(-2.0f, 2.0f);
    scan.contacts[c].radius_m = in.f32(-5.0f, 300.0f);
  }
  const world::ObstacleTrackerStats b = g_tracker.stats();
  const Status s = g_tracker.update(scan, nav);
  const world::ObstacleTrackerStats& a = g_tracker.stats();
  FUZZ_CHECK((a.scans_used - b.scans_used) + (a.scans_rejected - b.scans_rejected) == 1);
  if (s == Status::Ok) {
    FUZZ_CHECK(scan.count <= hal::kSonarMaxContacts);
    const std::uint64_t counted =
        std::uint64_t{a.contacts_used - b.contacts_used} + (a.rejected_not_finite - b.rejected_not_finite) +
        (a.rejected_range - b.rejected_range) + (a.rejected_radius - b.rejected_radius) +
        (a.rejected_volume - b.rejected_volume) + (a.rejected_full - b.rejected_full) +
        (a.rejected_numeric - b.rejected_numeric);
    FUZZ_CHECK(counted >= scan.count);  // a contact may be counted twice (a failed merge), never zero times
  }
  check_tracker();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  const std::uint8_t flags = in.u8();
  init_field(in, (flags & 1u) != 0);
  FUZZ_CHECK(g_tracker.init(world::ObstacleTrackerConfig{}, world::OperatingVolume{}) == Status::Ok);

  hal::TimeUs t = 10'000'000;
  for (std::size_t r = 0; r < kMaxRecords && !in.empty(); ++r) {
    const std::uint8_t kind = in.u8();
    const hal::NavEstimate nav = read_nav(in, t);
    t = nav.time_us;
    if ((kind & 2u) != 0) {
      (void)g_tracker.advance_to(nav.time_us);
      check_tracker();
    }
    if ((kind & 1u) != 0) {
      sonar_record(in, nav);
    } else {
      hadcp_record(in, nav);
    }
  }
  return 0;
}
