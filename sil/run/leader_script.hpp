// sil/run/leader_script.hpp — what the leader does in a run, as data built from the scenario
// (LeaderScript: its requests in time order — the first broadcast, then each moved rendezvous —,
// when it falls silent, its heartbeat period, when it sends a request again), and the player
// that performs the script on the leader's end of the link, one frame at a time. The attacker's
// frames (forged, replayed) are not the leader's: sil/sim/faults.hpp injects them.
// Rules of the script (paper Sec. 2, docs/reliability.md):
// - a request goes out when due, with a new id; a moved rendezvous replaces the point and Tr;
// - heartbeats (LeaderStatus) every status period from the first request on;
// - a request the link gave up on goes again resend_after_s later, unless the follower answered;
// - once silent, the leader transmits and hears nothing: the first request and the heartbeats it
//   would have sent are counted as suppressed (FaultCounters), a moved rendezvous never happens.
// Owns: the leader's request ids, the current rendezvous, what it heard back, its heartbeat and
// resend times. Never: moves the leader (sim::Leader is the truth), reaches the follower but
// through the leader's link, or draws a random number.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "firmware/comms/link.hpp"
#include "hal/interfaces.hpp"
#include "sil/run/run_log.hpp"
#include "sil/run/scenario.hpp"
#include "sil/sim/faults.hpp"
#include "sil/sim/vehicles.hpp"

namespace rdv::sil::run {

struct LeaderRequest {
  double at_s = 0.0;  // mission time the leader sends it
  std::array<double, 3> point{};
  double tr_abs_s = 0.0;  // the rendezvous time (mission time)
};

struct LeaderScript {
  std::vector<LeaderRequest> requests;  // in time order: the first broadcast, then each moved rendezvous
  double silent_from_s = -1.0;          // >= 0: the leader falls silent then (fault)
  double status_period_s = 120.0;
  double resend_after_s = 30.0;
  double eps_s = 300.0;  // the tolerance every request carries
};

// The script of scenario `s`, whose first request is for `point` at `tr_abs_s`.
LeaderScript leader_script(const Scenario& s, const std::array<double, 3>& point, double tr_abs_s);

class ScriptedLeader {
 public:
  ScriptedLeader(LeaderScript script, comms::Link& link, const sim::Leader& truth, const hal::Clock& clock, RunLog& log,
                 sim::FaultCounters& faults);
  // One frame at mission time t (t_us): falls silent, sends what is due, polls the link and reads
  // the follower's answers. `now` is the leader's truth state at t.
  void step(double t, hal::TimeUs t_us, const sim::LeaderState& now);
  // Every request of the script has been made (sent, or suppressed by the silence).
  bool all_requests_made() const { return next_ == script_.requests.size(); }
  bool link_idle() const { return link_.frames_pending() == 0; }
  // The rendezvous point of the last request made (the first one's before any).
  const std::array<double, 3>& point() const { return point_; }
  double tr_abs_s() const { return tr_abs_s_; }  // the rendezvous time of that request

 private:
  void make_request(std::size_t i);
  void send_request();
  void send_status(double t, hal::TimeUs t_us, const sim::LeaderState& now);
  void read_answers(double t);

  LeaderScript script_;
  comms::Link& link_;
  const sim::Leader& truth_;
  const hal::Clock& clock_;
  RunLog& log_;
  sim::FaultCounters& faults_;
  std::size_t next_ = 0;  // the next request of the script
  std::uint16_t request_id_ = 0;
  std::array<double, 3> point_{};
  double tr_abs_s_ = 0.0;
  bool silent_ = false;
  bool reply_received_ = false;
  double resend_at_s_ = -1.0;
  double next_status_s_ = 0.0;
};

}  // namespace rdv::sil::run
