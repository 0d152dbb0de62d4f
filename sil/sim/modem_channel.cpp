// sil/sim/modem_channel.cpp — the acoustic link model (docs/sil.md, "Acoustic modem channel").
#include "sil/sim/modem_channel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "firmware/core/fmath.hpp"

namespace rdv::sil::sim {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("sil::sim modem channel: ") + what);
}
bool probability(double p) { return p >= 0.0 && p <= 1.0; }  // false for NaN
hal::TimeUs to_us(double s) { return static_cast<hal::TimeUs>(std::llround(s * 1e6)); }

}  // namespace

const char* to_string(Endpoint e) { return e == Endpoint::Leader ? "leader" : "follower"; }

const char* to_string(LossReason r) {
  switch (r) {
    case LossReason::None: return "none";
    case LossReason::OutOfRange: return "out_of_range";
    case LossReason::RangeAndSize: return "range_and_size";
    case LossReason::Burst: return "burst";
    case LossReason::Extra: return "extra_loss";
    case LossReason::HalfDuplex: return "half_duplex";
  }
  return "?";
}

const char* to_string(FrameFate f) {
  switch (f) {
    case FrameFate::InFlight: return "in_flight";
    case FrameFate::Delivered: return "delivered";
    case FrameFate::Lost: return "lost";
  }
  return "?";
}

ModemChannelParams ModemChannelParams::dune_defaults() {
  ModemChannelParams p;
  p.range_sigma_m = 750.0;     // DUNE "Distance Standard Deviation" default
  p.size_sigma_bytes = 200.0;  // DUNE "Size Standard Deviation" default
  p.max_range_m = 3000.0;      // DUNE c_max_range
  p.extra_loss_probability = 0.0;
  p.p_good_to_bad = 0.0;  // DUNE has no burst loss and no bit errors
  p.loss_in_good = 0.0;
  p.bit_error_rate = 0.0;
  return p;
}

ModemChannelParams ModemChannelParams::ideal() {
  ModemChannelParams p;
  const double inf = std::numeric_limits<double>::infinity();
  p.range_sigma_m = inf;
  p.size_sigma_bytes = inf;
  p.max_range_m = inf;
  p.extra_loss_probability = 0.0;
  p.p_good_to_bad = 0.0;
  p.loss_in_good = 0.0;
  p.bit_error_rate = 0.0;
  return p;
}

ModemChannel::ModemChannel(const ModemChannelParams& p, std::uint64_t seed)
    : params_(p),
      rng_{derive_rng(seed, stream::kModemLeaderToFollower), derive_rng(seed, stream::kModemFollowerToLeader)} {
  require(std::isfinite(p.sound_speed_mps) && p.sound_speed_mps > 0.0, "sound_speed_mps must be finite and > 0");
  require(std::isfinite(p.bitrate_bps) && p.bitrate_bps > 0.0, "bitrate_bps must be finite and > 0");
  require(p.overhead_bits >= 0, "overhead_bits must be >= 0");
  require(p.range_sigma_m > 0.0 && p.size_sigma_bytes > 0.0 && p.max_range_m > 0.0,
          "range_sigma_m, size_sigma_bytes and max_range_m must be > 0 (infinity allowed)");
  require(probability(p.extra_loss_probability) && probability(p.p_good_to_bad) && probability(p.p_bad_to_good) &&
              probability(p.loss_in_good) && probability(p.loss_in_bad),
          "probabilities must be in [0, 1]");
  require(p.bit_error_rate >= 0.0 && p.bit_error_rate <= 0.5, "bit_error_rate must be in [0, 0.5]");
  records_.reserve(kReservedRecords);
  in_flight_.reserve(64);
  for (auto& list : tx_) list.reserve(64);
}

void ModemChannel::set_position(Endpoint e, const Eigen::Vector3d& p) {
  if (p.allFinite()) position_[index(e)] = p;
}

double ModemChannel::airtime_s(std::size_t length) const {
  return (8.0 * static_cast<double>(length) + params_.overhead_bits) / params_.bitrate_bps;
}

double ModemChannel::delivery_probability(double range_m, std::size_t length) const {
  if (!(range_m <= params_.max_range_m)) return 0.0;
  const double n = static_cast<double>(length);
  const double sd = params_.range_sigma_m, sn = params_.size_sigma_bytes;
  // DUNE: Gaussian profiles in distance and message size (infinite widths give exactly 1).
  return fm::exp(-(range_m * range_m) / (2.0 * sd * sd)) * fm::exp(-(n * n) / (2.0 * sn * sn));
}

double ModemChannel::burst_stationary_loss() const {
  const double s = params_.p_good_to_bad + params_.p_bad_to_good;
  const double pi_bad = (s > 0.0) ? params_.p_good_to_bad / s : 0.0;
  return pi_bad * params_.loss_in_bad + (1.0 - pi_bad) * params_.loss_in_good;
}

bool ModemChannel::overlaps_tx(Endpoint e, hal::TimeUs a, hal::TimeUs b) const {
  for (const Interval& iv : tx_[index(e)])
    if (iv.start_us < b && a < iv.end_us) return true;
  return false;
}

bool ModemChannel::transmitting(Endpoint e, hal::TimeUs now) const {
  for (const Interval& iv : tx_[index(e)])
    if (iv.start_us <= now && now < iv.end_us) return true;
  return false;
}

bool ModemChannel::receiving(Endpoint e, hal::TimeUs now) const {
  for (const InFlight& f : in_flight_) {
    const FrameRecord& r = records_[f.record];
    if (r.to != e || !f.hearable) continue;
    if (r.rx_start_us <= now && now < r.arrival_us && !overlaps_tx(e, r.rx_start_us, r.arrival_us)) return true;
  }
  return false;
}

bool ModemChannel::transmit(Endpoint from, const hal::ModemFrame& frame, hal::TimeUs now) {
  if (now < last_us_ || frame.length == 0 || frame.length > hal::kModemFrameBytes) {
    ++stats_.invalid_refusals;
    return false;
  }
  advance(now);
  if (busy(from, now)) {
    ++stats_.busy_refusals;
    return false;
  }
  const Endpoint to = other(from);
  const ModemChannelParams& p = params_;
  FrameRecord r;
  r.id = static_cast<std::uint32_t>(records_.size() + 1);
  r.from = from;
  r.to = to;
  r.send_us = now;
  r.length = frame.length;
  r.range_m = (position_[index(from)] - position_[index(to)]).norm();
  const hal::TimeUs air_us = to_us(airtime_s(frame.length));
  r.rx_start_us = now + to_us(r.range_m / p.sound_speed_mps);
  r.arrival_us = r.rx_start_us + air_us;
  r.p_delivery = delivery_probability(r.range_m, frame.length);
  r.burst_bad_state = burst_bad_[index(from)];

  // Every draw, always, in this order: burst loss, burst transition, DUNE delivery, extra loss,
  // then one per bit of the frame.
  Pcg32& g = rng_[index(from)];
  const double u_burst = g.uniform01();
  const double u_transition = g.uniform01();
  const double u_dune = g.uniform01();
  const double u_extra = g.uniform01();
  InFlight f;
  f.frame = frame;
  f.frame.time_us = r.arrival_us;
  std::uint16_t flips = 0;
  for (std::size_t bit = 0; bit < 8u * frame.length; ++bit) {
    if (g.uniform01() < p.bit_error_rate) {
      f.frame.bytes[bit / 8] = static_cast<std::uint8_t>(f.frame.bytes[bit / 8] ^ (1u << (bit % 8)));
      ++flips;
    }
  }
  for (std::size_t i = frame.length; i < hal::kModemFrameBytes; ++i) f.frame.bytes[i] = 0;

  const double burst_loss = r.burst_bad_state ? p.loss_in_bad : p.loss_in_good;
  if (!(r.range_m <= p.max_range_m)) {
    r.reason = LossReason::OutOfRange;
  } else if (!(u_dune < r.p_delivery)) {  // DUNE: delivered when uniform <= P
    r.reason = LossReason::RangeAndSize;
  } else if (u_burst < burst_loss) {
    r.reason = LossReason::Burst;
  } else if (u_extra < p.extra_loss_probability) {
    r.reason = LossReason::Extra;
  }
  // The chain steps once per frame sent in this direction.
  bool& bad = burst_bad_[index(from)];
  bad = bad ? !(u_transition < p.p_bad_to_good) : (u_transition < p.p_good_to_bad);

  f.hearable = r.reason == LossReason::None;
  r.bit_flips = f.hearable ? flips : 0;
  f.record = static_cast<std::uint32_t>(records_.size());
  records_.push_back(r);
  tx_[index(from)].push_back(Interval{now, now + air_us});
  const auto pos =
      std::upper_bound(in_flight_.begin(), in_flight_.end(), f, [this](const InFlight& a, const InFlight& b) {
        const FrameRecord& ra = records_[a.record];
        const FrameRecord& rb = records_[b.record];
        return ra.arrival_us != rb.arrival_us ? ra.arrival_us < rb.arrival_us : ra.id < rb.id;
      });
  in_flight_.insert(pos, f);
  ++stats_.sent;
  return true;
}

void ModemChannel::advance(hal::TimeUs now) {
  if (now < last_us_) return;
  last_us_ = now;
  std::size_t settled = 0;
  while (settled < in_flight_.size() && records_[in_flight_[settled].record].arrival_us <= now) {
    InFlight& f = in_flight_[settled++];
    FrameRecord& r = records_[f.record];
    if (f.hearable && overlaps_tx(r.to, r.rx_start_us, r.arrival_us)) {
      r.reason = LossReason::HalfDuplex;
      r.bit_flips = 0;
    }
    if (r.reason == LossReason::None) {
      r.fate = FrameFate::Delivered;
      ++stats_.delivered;
      if (r.bit_flips > 0) ++stats_.frames_with_bit_errors;
      stats_.bit_flips += r.bit_flips;
      auto& q = rx_[index(r.to)];
      if (q.full()) ++stats_.rx_queue_dropped;
      q.push_overwrite(f.frame);
    } else {
      r.fate = FrameFate::Lost;
      ++stats_.lost;
      ++stats_.lost_by_reason[static_cast<int>(r.reason)];
    }
    if (events_.full()) ++stats_.events_dropped;
    events_.push_overwrite(r);
  }
  in_flight_.erase(in_flight_.begin(), in_flight_.begin() + static_cast<std::ptrdiff_t>(settled));
  prune_tx_history();
}

void ModemChannel::prune_tx_history() {
  // A transmission matters while it may still be on (transmitting()) or may overlap a frame in
  // flight (half duplex at settlement).
  hal::TimeUs keep_after = last_us_;
  for (const InFlight& f : in_flight_) keep_after = std::min(keep_after, records_[f.record].rx_start_us);
  for (auto& list : tx_)
    list.erase(std::remove_if(list.begin(), list.end(), [&](const Interval& iv) { return iv.end_us <= keep_after; }),
               list.end());
}

bool ModemChannel::receive(Endpoint to, hal::TimeUs now, hal::ModemFrame& out) {
  advance(now);
  return rx_[index(to)].pop(out) == Status::Ok;
}

bool ModemChannel::pop_event(FrameRecord& out) { return events_.pop(out) == Status::Ok; }

}  // namespace rdv::sil::sim
