#include "sil/sim/faults.hpp"

#include <cmath>
#include <limits>

#include "firmware/comms/frame_codec.hpp"

namespace rdv::sil::sim {
namespace {
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

bool FaultParams::any() const {
  return modem_loss > 0.0 || burst_rate > 0.0 || corrupt_probability > 0.0 || forged_period_s > 0.0 ||
         replay_period_s > 0.0 || leader_silent_s >= 0.0 || hadcp_dropout.configured() || sonar_dropout.configured() ||
         nan_probability > 0.0 || nav_jump_time_s >= 0.0 || planner_budget_scale != 1.0 || host_stall_s >= 0.0;
}

// ---- modem ------------------------------------------------------------------------------------

void FaultyModem::settle_previous() {
  if (last_origin_ == Origin::None || link_ == nullptr) {
    last_origin_ = Origin::None;
    return;
  }
  const bool accepted = link_->counters().received != received_before_;
  // The attacker's recording: frames the follower accepted, as they were on the water. A replay
  // is then always of a frame already accepted once, so accepting it again is a real failure
  // (a first delivery of a frame the channel had corrupted would not be a replay).
  if (accepted && last_origin_ == Origin::Channel && last_intact_) {
    heard_[heard_next_] = last_frame_;
    heard_next_ = (heard_next_ + 1) % kHeard;
    if (heard_count_ < kHeard) ++heard_count_;
  }
  if (accepted && last_origin_ == Origin::Forged) ++ctx_.counters().forged_accepted;
  if (accepted && last_origin_ == Origin::Replayed) ++ctx_.counters().replayed_accepted;
  last_origin_ = Origin::None;
}

bool FaultyModem::make_forgery(hal::ModemFrame& out) {
  // The attacker knows the format and the vehicle ids but not the key: a request to its own
  // point, with a fresh-looking counter, tagged with a random key (mode 0), untagged (mode 1),
  // or an intact leader frame with its counter raised and its old tag kept (mode 2).
  const std::uint32_t mode = forge_count_++ % 3u;
  if (mode == 2u && heard_count_ > 0) {
    out = heard_[(heard_next_ + kHeard - 1) % kHeard];
    const std::uint32_t counter = 0x00F00000u + forge_count_;
    for (std::size_t i = 0; i < 4; ++i)  // big-endian, as the codec writes it
      out.bytes[comms::kOffsetCounter + i] = static_cast<std::uint8_t>(counter >> (8 * (3 - i)));
    comms::write_tag(out, comms::read_tag(out));  // recomputes the CRC: only the MAC can tell
    out.time_us = ctx_.time_us();
    return true;
  }
  comms::RendezvousRequest r;
  r.request_id = static_cast<std::uint16_t>(4000u + forge_count_ % 90u);
  r.north_m = 200.0 + 50.0 * static_cast<double>(forge_count_ % 7u);
  r.east_m = 200.0;
  r.depth_m = 20.0;
  r.rendezvous_time_s = ctx_.time_s() + 1200.0;
  r.tolerance_s = 300.0;
  if (comms::encode_frame(comms::Message::of(r), leader_id_, follower_id_, 0x00F00000u + forge_count_, out) !=
      Status::Ok)
    return false;
  if (mode == 0u) {
    const std::uint64_t tag = (static_cast<std::uint64_t>(ctx_.rng().next_u32()) << 32) | ctx_.rng().next_u32();
    comms::write_tag(out, tag);
  }
  out.time_us = ctx_.time_us();
  return true;
}

bool FaultyModem::receive(hal::ModemFrame& out) {
  settle_previous();
  received_before_ = link_ != nullptr ? link_->counters().received : 0;
  const FaultParams& p = ctx_.params();
  if (inner_.receive(out)) {
    last_frame_ = out;
    last_intact_ = comms::check_envelope(out) == comms::FrameError::None;
    if (p.corrupt_probability > 0.0 && ctx_.rng().uniform01() < p.corrupt_probability) {
      const std::uint32_t n = 1u + ctx_.rng().bounded(4u);
      for (std::uint32_t i = 0; i < n && out.length > 0; ++i)
        out.bytes[ctx_.rng().bounded(out.length)] = static_cast<std::uint8_t>(ctx_.rng().next_u32());
      ++ctx_.counters().corrupted;
    }
    last_origin_ = Origin::Channel;
    return true;
  }
  if (forge_pending_) {
    forge_pending_ = false;
    if (make_forgery(out)) {
      ++ctx_.counters().forged_injected;
      last_origin_ = Origin::Forged;
      return true;
    }
  }
  if (replay_pending_ && heard_count_ > 0) {
    replay_pending_ = false;
    out = heard_[ctx_.rng().bounded(static_cast<std::uint32_t>(heard_count_))];
    out.time_us = ctx_.time_us();
    ++ctx_.counters().replayed_injected;
    last_origin_ = Origin::Replayed;
    return true;
  }
  return false;
}

void FaultyModem::end_of_frame() {
  settle_previous();
  const FaultParams& p = ctx_.params();
  const double t = ctx_.time_s();
  if (t < p.attack_start_s) return;
  if (p.forged_period_s > 0.0) {
    if (next_forge_s_ < 0.0) next_forge_s_ = p.attack_start_s;
    if (t >= next_forge_s_) {
      forge_pending_ = true;
      next_forge_s_ += p.forged_period_s;
    }
  }
  if (p.replay_period_s > 0.0) {
    if (next_replay_s_ < 0.0) next_replay_s_ = p.attack_start_s;
    if (t >= next_replay_s_) {
      replay_pending_ = true;
      next_replay_s_ += p.replay_period_s;
    }
  }
}

// ---- sensors ----------------------------------------------------------------------------------

bool FaultyNavigation::latest(hal::NavEstimate& out) {
  if (!inner_.latest(out)) return false;
  if (out.time_us == last_time_us_) {  // the same estimate again: the same faults (not a new draw)
    out = last_;
    return true;
  }
  last_time_us_ = out.time_us;
  const FaultParams& p = ctx_.params();
  const double t = static_cast<double>(out.time_us) * 1e-6;
  if (p.nav_jump_time_s >= 0.0 && t >= p.nav_jump_time_s &&
      (p.nav_jump_duration_s < 0.0 || t < p.nav_jump_time_s + p.nav_jump_duration_s)) {
    out.north_m += p.nav_jump_m[0];
    out.east_m += p.nav_jump_m[1];
  }
  if (p.nan_probability > 0.0 && ctx_.rng().uniform01() < p.nan_probability) {
    switch (ctx_.rng().bounded(5u)) {
      case 0: out.north_m = kNaN; break;
      case 1: out.east_m = kNaN; break;
      case 2: out.depth_m = kNaN; break;
      case 3: out.heading_rad = kNaNf; break;
      default: out.vel_north_mps = kNaNf; break;
    }
    ++ctx_.counters().nan_values;
  }
  last_ = out;
  return true;
}

bool FaultySonar::poll(hal::SonarScan& out) {
  const FaultParams& p = ctx_.params();
  while (inner_.poll(out)) {
    if (p.sonar_dropout.active(ctx_.time_s())) {  // the scan never reaches the firmware
      ++ctx_.counters().sonar_dropped;
      continue;
    }
    if (p.nan_probability > 0.0 && out.count > 0 && ctx_.rng().uniform01() < p.nan_probability) {
      hal::SonarContact& c = out.contacts[ctx_.rng().bounded(out.count)];
      switch (ctx_.rng().bounded(4u)) {
        case 0: c.range_m = kNaNf; break;
        case 1: c.bearing_rad = kNaNf; break;
        case 2: c.elevation_rad = kNaNf; break;
        default: c.radius_m = kNaNf; break;
      }
      ++ctx_.counters().nan_values;
    }
    return true;
  }
  return false;
}

bool FaultyHadcp::poll(hal::HadcpProfile& out) {
  const FaultParams& p = ctx_.params();
  while (inner_.poll(out)) {
    if (p.hadcp_dropout.active(ctx_.time_s())) {
      ++ctx_.counters().hadcp_dropped;
      continue;
    }
    if (p.nan_probability > 0.0 && ctx_.rng().uniform01() < p.nan_probability) {
      const std::uint32_t which = ctx_.rng().bounded(out.count + 2u);
      if (which == out.count)
        out.beam_heading_rad = kNaNf;
      else if (which == out.count + 1u)
        out.depth_m = kNaNf;
      else if (ctx_.rng().bounded(2u) == 0u)
        out.cells[which].vel_north_mps = kNaNf;
      else
        out.cells[which].vel_east_mps = kNaNf;
      ++ctx_.counters().nan_values;
    }
    return true;
  }
  return false;
}

}  // namespace rdv::sil::sim
