// port/cortex_m7/link_check_main.cpp — the bare-metal image that proves the whole vehicle
// firmware (scheduler, world model, planner with its four optimizers, comms, mission, guidance:
// firmware/app's VehicleApp) links for the vehicle's MCU without the heap. The build fails if
// any heap symbol is in the final image (see cmake/CheckNoHeap.cmake).
#include <cstdint>

#include "firmware/app/vehicle_app.hpp"
#include "firmware/plan/route.hpp"
#include "firmware/port/cortex_m7/board_hal.hpp"

namespace {

rdv::port::DwtClock g_clock(480000000u);
rdv::port::RamLog g_log;
rdv::port::BoardNavigation g_nav;
rdv::port::BoardSonar g_sonar;
rdv::port::BoardHadcp g_hadcp;
rdv::port::BoardModem g_modem;
rdv::port::BoardAutopilot g_autopilot;
rdv::port::FlashMissionData g_data;
rdv::app::VehicleApp g_app(rdv::app::VehicleHal{g_clock, g_nav, g_sonar, g_hadcp, g_modem, g_autopilot, g_log, g_data});
// The route front-end (issue 15), linked and sized here until the planner owns it: its storage
// (cap::kRouteMaxNodes nodes) is part of the RAM budget this image proves.
rdv::plan::RouteSearch g_route;
rdv::plan::Route g_route_path;

}  // namespace

#if defined(RDV_HEAP_CANARY)
void heap_canary_allocate();  // heap_canary.cpp: the canary image must fail the heap check
#endif

extern "C" int rdv_vehicle_main() {
#if defined(RDV_HEAP_CANARY)
  heap_canary_allocate();
#endif
  g_clock.start();
  rdv::app::AppConfig config;
  config.mission.volume_max_m = rdv::Vec3f(3600.0f, 3600.0f, 1000.0f);
  if (g_app.init(config) != rdv::Status::Ok) {
    for (;;) {}  // no valid mission data: stay safe, do not run the frame loop
  }
  // A search towards the centre of the volume, one bounded slice per frame (not part of the
  // mission: it only keeps the route front-end's code and storage in the image).
  constexpr std::uint32_t kRouteSlice = 64;
  if (g_route.configure(rdv::plan::RouteConfig{}) == rdv::Status::Ok)
    (void)g_route.begin(0.5f * config.mission.volume_max_m, 100.0f, g_app.coast(), &g_app.current());
  const std::uint32_t frame_us = 1000000u / rdv::app::VehicleApp::kLoopHz;
  rdv::hal::TimeUs next = g_clock.now_us();
  for (;;) {
    while (g_clock.now_us() < next) {}
    g_app.run_frame();
    if (g_route.step(kRouteSlice) > 0 && g_route.finished())
      (void)g_route.trace(rdv::Vec3f(static_cast<float>(g_app.nav().north_m), static_cast<float>(g_app.nav().east_m),
                                     static_cast<float>(g_app.nav().depth_m)),
                          g_route_path);
    next += frame_us;
  }
}
