// port/cortex_m7/link_check_main.cpp — the bare-metal image that proves the whole vehicle
// firmware (scheduler, world model, planner with its route front-end and four optimizers, comms,
// mission, guidance: firmware/app's VehicleApp) links for the vehicle's MCU without the heap. The
// build fails if any heap symbol is in the final image (see cmake/CheckNoHeap.cmake).
#include <cstdint>

#include "firmware/app/vehicle_app.hpp"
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

}  // namespace

#if defined(RDV_HEAP_CANARY)
void heap_canary_allocate();  // heap_canary.cpp: the canary image must fail the heap check
#endif

extern "C" int rdv_vehicle_main() {
#if defined(RDV_HEAP_CANARY)
  heap_canary_allocate();
#endif
  g_clock.start();
  (void)g_data.mount();  // no good slot: a fresh vehicle, the link starts from its first counter
  rdv::app::AppConfig config;
  config.mission.volume_max_m = rdv::Vec3f(3600.0f, 3600.0f, 1000.0f);
  if (g_app.init(config) != rdv::Status::Ok) {
    for (;;) {}  // no valid mission data: stay safe, do not run the frame loop
  }
  const std::uint32_t frame_us = 1000000u / rdv::app::VehicleApp::kLoopHz;
  rdv::hal::TimeUs next = g_clock.now_us();
  for (;;) {
    while (g_clock.now_us() < next) {}
    g_app.run_frame();
    next += frame_us;
  }
}
