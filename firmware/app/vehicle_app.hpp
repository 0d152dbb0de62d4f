// app/vehicle_app.hpp — the follower's firmware as one object: every component in static
// member storage, wired to the HAL by the task table (the vehicle's timing contract).
// Owns: the components, the task table and the scheduler, and moving plain structs between
// them in table order. Never: allocates after init, blocks, or knows which HAL backend (SIL or
// vehicle) it runs on. It is large (the map's distance field): make it static.
#pragma once
#include <array>
#include <cstdint>

#include "firmware/comms/link.hpp"
#include "firmware/core/capacity.hpp"
#include "firmware/core/status.hpp"
#include "firmware/mission/guidance.hpp"
#include "firmware/mission/mission.hpp"
#include "firmware/plan/planner.hpp"
#include "firmware/sched/scheduler.hpp"
#include "firmware/world/coast_map.hpp"
#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "hal/interfaces.hpp"

namespace rdv::app {

struct VehicleHal {
  const hal::Clock& clock;
  hal::Navigation& navigation;
  hal::Sonar& sonar;
  hal::Hadcp& hadcp;
  hal::Modem& modem;
  hal::Autopilot& autopilot;
  hal::LogSink& log;
  hal::MissionData& data;
};

struct AppConfig {
  plan::PlannerConfig planner{};
  mission::MissionConfig mission{};
  mission::GuidanceConfig guidance{};
  comms::LinkConfig link{};
  world::ObstacleTrackerConfig tracker{};
  float current_significance_mps = 0.05f;  // current change that counts as a re-plan trigger
  std::uint8_t leader_id = 2;
};

// Non-volatile record keys in hal::MissionData.
inline constexpr std::uint16_t kRecordLinkCounter = 1;

class VehicleApp {
 public:
  static constexpr std::uint32_t kLoopHz = 20;  // 50 ms frames

  explicit VehicleApp(const VehicleHal& hal);
  VehicleApp(const VehicleApp&) = delete;
  VehicleApp& operator=(const VehicleApp&) = delete;

  // Init from what MissionData hands over (map, forecast) and the configuration. On failure the
  // status says why and a log line names the component; the vehicle must not run the frame loop.
  Status init(const AppConfig& config);
  // One scheduler frame (the SIL calls this once per simulated frame).
  void run_frame();

  // Read-only views for telemetry, tests and the SIL's reports.
  const mission::Mission& mission() const { return mission_; }
  const plan::Planner& planner() const { return planner_; }
  const mission::Guidance& guidance() const { return guidance_; }
  const world::CoastMap& coast() const { return coast_; }
  const world::CurrentField& current() const { return current_; }
  // The current estimate (forecast plus HADCP corrections) at the app's own navigation position;
  // zero when the field is not ready or the nav not valid. The SIL grades it against the truth
  // (docs/sil.md "What HADCP earns"); the same value in process and over the wire.
  Vec3f current_at_nav() const;
  const world::ObstacleTracker& tracker() const { return tracker_; }
  const comms::Link& link() const { return link_; }
  const hal::NavEstimate& nav() const { return nav_; }
  const hal::AutopilotSetpoint& setpoint() const { return setpoint_; }
  static constexpr std::size_t task_count() { return kTaskTable.size(); }
  static const sched::Task<VehicleApp>& task(std::size_t i) { return kTaskTable[i]; }
  const sched::TaskStats& task_stats(std::size_t i) const;
  std::uint32_t frame_overruns() const { return scheduler_.frame_overruns(); }
  std::uint32_t sensor_rejections() const { return sensor_rejections_; }

  // The tasks of the table (static so the table can be constexpr).
  static void task_navigation(VehicleApp& a);
  static void task_sonar(VehicleApp& a);
  static void task_hadcp(VehicleApp& a);
  static void task_modem(VehicleApp& a);
  static void task_mission(VehicleApp& a);
  static void task_planner(VehicleApp& a);
  static void task_guidance(VehicleApp& a);
  static void task_telemetry(VehicleApp& a);

  // The vehicle's timing contract, in priority order (docs/app.md, checked against this table
  // by the app.doc_matches_code test). The budgets come from `bench_app` (sil/bench: scenario 4
  // through the SIL with a CPU-timed clock, the largest run of each task over 3 missions on the
  // 2-core host): about 4x the measured maximum, rounded up, at least 250 us; the mission task
  // keeps 1 ms for its path checks and plan starts, the planner 25 ms for a slice of 1000
  // evaluations (8x the measured 3.1 ms). A vehicle port re-measures them on its computer.
  // The row count sizes the scheduler (and task_count()).
  static constexpr auto kTaskTable = std::to_array<sched::Task<VehicleApp>>({
      {"navigation", &VehicleApp::task_navigation, 20, 250, 0},
      {"sonar", &VehicleApp::task_sonar, 5, 500, 1},
      {"hadcp", &VehicleApp::task_hadcp, 5, 250, 2},
      {"modem", &VehicleApp::task_modem, 5, 500, 3},
      {"mission", &VehicleApp::task_mission, 5, 1000, 4},
      {"guidance", &VehicleApp::task_guidance, 10, 250, 5},
      {"planner", &VehicleApp::task_planner, 20, 25000, 6},
      {"telemetry", &VehicleApp::task_telemetry, 1, 250, 7},
  });

 private:
  float now_s() const { return static_cast<float>(static_cast<double>(hal_.clock.now_us()) * 1e-6); }
  void log_event(const mission::MissionEvent& e);
  void log(hal::LogLevel level, const char* component, const char* text) { hal_.log.write(level, component, text); }

  VehicleHal hal_;
  AppConfig config_{};
  world::CoastMap coast_{};
  world::CurrentField current_{};
  world::ObstacleTracker tracker_{};
  plan::Planner planner_{};
  mission::Guidance guidance_{};
  mission::Mission mission_;
  comms::Link link_;
  hal::NavEstimate nav_{};
  hal::AutopilotSetpoint setpoint_{};
  std::uint32_t sensor_rejections_ = 0;
  bool ready_ = false;
  sched::Scheduler<VehicleApp, kTaskTable.size()> scheduler_;
};

}  // namespace rdv::app
