#include "sil/run/leader_script.hpp"

#include <utility>

#include "sil/run/world.hpp"

namespace rdv::sil::run {

LeaderScript leader_script(const Scenario& s, const std::array<double, 3>& point, double tr_abs_s) {
  LeaderScript script;
  script.requests.push_back({s.rendezvous.request_time_s, point, tr_abs_s});
  if (s.rendezvous.new_request_time_s >= 0.0)  // the leader moves the rendezvous (scenario.cpp: not before the first)
    script.requests.push_back({s.rendezvous.new_request_time_s, s.rendezvous.new_point,
                               s.rendezvous.new_request_time_s + s.rendezvous.new_tr_s});
  script.silent_from_s = s.faults.leader_silent_s;
  script.status_period_s = s.rendezvous.status_period_s;
  script.eps_s = s.rendezvous.eps_s;
  return script;
}

ScriptedLeader::ScriptedLeader(LeaderScript script, comms::Link& link, const sim::Leader& truth,
                               const hal::Clock& clock, RunLog& log, sim::FaultCounters& faults)
    : script_(std::move(script)), link_(link), truth_(truth), clock_(clock), log_(log), faults_(faults) {
  if (!script_.requests.empty()) {
    point_ = script_.requests.front().point;
    tr_abs_s_ = script_.requests.front().tr_abs_s;
    next_status_s_ = script_.requests.front().at_s;
  }
}

void ScriptedLeader::step(double t, hal::TimeUs t_us, const sim::LeaderState& now) {
  if (!silent_ && script_.silent_from_s >= 0.0 && t >= script_.silent_from_s) {
    silent_ = true;
    log_.event("fault", {{"type", "leader_silent"}});
  }
  const std::size_t n = script_.requests.size();
  if (next_ == 0 && n > 0 && t >= script_.requests[0].at_s) make_request(0);
  // The leader keeps broadcasting the rendezvous until the follower answers (paper Sec. 2).
  if (!silent_ && resend_at_s_ >= 0.0 && t >= resend_at_s_ && !reply_received_) {
    resend_at_s_ = -1.0;
    send_request();
  }
  while (!silent_ && next_ > 0 && next_ < n && t >= script_.requests[next_].at_s) make_request(next_);
  if (next_ > 0 && t >= next_status_s_) {
    next_status_s_ += script_.status_period_s;
    if (silent_)
      ++faults_.leader_frames_suppressed;
    else
      send_status(t, t_us, now);
  }
  if (!silent_) link_.poll(t_us);
  read_answers(t);
}

void ScriptedLeader::make_request(std::size_t i) {
  ++next_;
  if (silent_) {  // only the first request can fall due in silence: a silent leader moves nothing
    ++faults_.leader_frames_suppressed;
    return;
  }
  const LeaderRequest& r = script_.requests[i];
  ++request_id_;
  point_ = r.point;
  tr_abs_s_ = r.tr_abs_s;
  reply_received_ = false;
  send_request();
}

void ScriptedLeader::send_request() {
  comms::RendezvousRequest r;
  r.request_id = request_id_;
  r.north_m = point_[0];
  r.east_m = point_[1];
  r.depth_m = point_[2];
  const sim::LeaderState ls = truth_.state_at(clock_.now_us() * 1e-6);
  r.leader_course_rad = static_cast<float>(ls.course_rad);
  r.leader_speed_mps = static_cast<float>(ls.speed_mps);
  r.rendezvous_time_s = tr_abs_s_;
  r.tolerance_s = script_.eps_s;
  const Result<std::uint32_t> sent = link_.send(comms::Message::of(r), kFollowerId, clock_.now_us());
  log_.event("leader", {{"type", sent.ok() ? "request_sent" : "request_refused"},
                        {"request", request_id_},
                        {"north_m", point_[0]},
                        {"east_m", point_[1]},
                        {"depth_m", point_[2]},
                        {"tr_s", tr_abs_s_},
                        {"eps_s", script_.eps_s}});
}

void ScriptedLeader::send_status(double t, hal::TimeUs t_us, const sim::LeaderState& now) {
  comms::LeaderStatus st;
  st.north_m = now.position_m.x();
  st.east_m = now.position_m.y();
  st.depth_m = now.position_m.z();
  st.course_rad = static_cast<float>(now.course_rad);
  st.speed_mps = static_cast<float>(now.speed_mps);
  st.fix_time_s = t;
  (void)link_.send(comms::Message::of(st), kFollowerId, t_us);
}

void ScriptedLeader::read_answers(double t) {
  comms::ReceivedMessage rx;
  while (link_.receive(rx)) {
    if (rx.message.type == comms::MessageType::Proceed || rx.message.type == comms::MessageType::Cancel)
      reply_received_ = true;
    if (rx.message.type == comms::MessageType::Proceed)
      log_.event("leader", {{"type", "proceed_received"},
                            {"request", rx.message.proceed.request_id},
                            {"eta_s", rx.message.proceed.eta_s}});
    else if (rx.message.type == comms::MessageType::Cancel)
      log_.event("leader", {{"type", "cancel_received"},
                            {"request", rx.message.cancel.request_id},
                            {"reason", comms::to_string(rx.message.cancel.reason)}});
  }
  comms::SendOutcome outcome;
  while (link_.pop_outcome(outcome)) {
    if (outcome.delivered) continue;
    log_.event("leader", {{"type", "message_given_up"}, {"message", comms::to_string(outcome.type)}});
    if (outcome.type == comms::MessageType::RendezvousRequest) resend_at_s_ = t + script_.resend_after_s;
  }
}

}  // namespace rdv::sil::run
