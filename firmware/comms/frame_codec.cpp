#include "firmware/comms/frame_codec.hpp"

#include <cmath>

#include "firmware/comms/bit_stream.hpp"
#include "firmware/comms/crc16.hpp"
#include "firmware/core/fmath.hpp"

namespace rdv::comms {

namespace {

constexpr std::uint32_t kAngleCodes = 1u << kAngleBits;

// --- encoding ---------------------------------------------------------------------------------
// Each put_* validates, quantises and appends; the first failure is kept and later puts are
// skipped, so an encoder reads as a flat list of fields.
class PayloadWriter {
 public:
  explicit PayloadWriter(std::uint8_t* payload) : w_(payload, kPayloadBytes) {}
  void put_quantity(double value, const Quantity& q) {
    if (status_ != Status::Ok) return;
    std::int64_t code = 0;
    status_ = quantise(value, q, code);
    if (status_ != Status::Ok) return;
    status_ = q.is_signed ? w_.put_signed(code, q.bits) : w_.put(static_cast<std::uint64_t>(code), q.bits);
  }
  void put_angle(float angle_rad) {
    if (status_ != Status::Ok) return;
    std::uint32_t code = 0;
    status_ = quantise_angle(angle_rad, code);
    if (status_ == Status::Ok) status_ = w_.put(code, kAngleBits);
  }
  void put_uint(std::uint64_t value, unsigned bits, std::uint64_t min, std::uint64_t max) {
    if (status_ != Status::Ok) return;
    status_ = (value < min || value > max) ? Status::OutOfRange : w_.put(value, bits);
  }
  // Reserved bits up to the end of the payload are zero.
  Status finish() {
    while (status_ == Status::Ok && w_.bits_left() > 0) {
      const auto n = static_cast<unsigned>(w_.bits_left() > 32 ? 32 : w_.bits_left());
      status_ = w_.put(0, n);
    }
    return status_;
  }

 private:
  BitWriter w_;
  Status status_ = Status::Ok;
};

Status encode_payload(const Message& m, std::uint8_t* payload) {
  PayloadWriter w(payload);
  switch (m.type) {
    case MessageType::RendezvousRequest: {
      const RendezvousRequest& r = m.request;
      w.put_uint(r.request_id, kRequestIdBits, 0, kMaxRequestId);
      w.put_quantity(r.north_m, kPositionQ);
      w.put_quantity(r.east_m, kPositionQ);
      w.put_quantity(r.depth_m, kDepthQ);
      w.put_angle(r.leader_course_rad);
      w.put_quantity(static_cast<double>(r.leader_speed_mps), kSpeedQ);
      w.put_quantity(r.rendezvous_time_s, kMissionTimeQ);
      w.put_quantity(r.tolerance_s, kToleranceQ);
      break;
    }
    case MessageType::Proceed: {
      const Proceed& p = m.proceed;
      w.put_uint(p.request_id, kRequestIdBits, 0, kMaxRequestId);
      w.put_quantity(p.eta_s, kMissionTimeQ);
      w.put_quantity(p.planned_tf_s, kDurationQ);
      w.put_quantity(p.follower_north_m, kPositionQ);
      w.put_quantity(p.follower_east_m, kPositionQ);
      w.put_quantity(p.follower_depth_m, kDepthQ);
      break;
    }
    case MessageType::Cancel: {
      const Cancel& c = m.cancel;
      w.put_uint(c.request_id, kRequestIdBits, 0, kMaxRequestId);
      w.put_uint(static_cast<std::uint8_t>(c.reason), kCancelReasonBits, 1, kMaxCancelReason);
      w.put_quantity(c.follower_north_m, kPositionQ);
      w.put_quantity(c.follower_east_m, kPositionQ);
      w.put_quantity(c.follower_depth_m, kDepthQ);
      break;
    }
    case MessageType::Ack: w.put_uint(m.ack.acked_counter, kAckCounterBits, 0, 0xFFFFFFFFu); break;
    case MessageType::LeaderStatus: {
      const LeaderStatus& s = m.leader_status;
      w.put_quantity(s.north_m, kPositionQ);
      w.put_quantity(s.east_m, kPositionQ);
      w.put_quantity(s.depth_m, kDepthQ);
      w.put_angle(s.course_rad);
      w.put_quantity(static_cast<double>(s.speed_mps), kSpeedQ);
      w.put_quantity(s.fix_time_s, kMissionTimeQ);
      break;
    }
    default: return Status::InvalidArgument;
  }
  return w.finish();
}

// --- decoding ---------------------------------------------------------------------------------
class PayloadReader {
 public:
  explicit PayloadReader(const std::uint8_t* payload) : r_(payload, kPayloadBytes) {}
  double get_quantity(const Quantity& q) {
    if (error_ != FrameError::None) return 0.0;
    std::int64_t code = 0;
    if (q.is_signed) {
      if (r_.get_signed(q.bits, code) != Status::Ok) return fail(FrameError::BadLength);
    } else {
      std::uint64_t raw = 0;
      if (r_.get(q.bits, raw) != Status::Ok) return fail(FrameError::BadLength);
      code = static_cast<std::int64_t>(raw);
    }
    if (code < q.min_code || code > q.max_code) return fail(FrameError::FieldOutOfRange);
    return dequantise(code, q);
  }
  float get_angle() {
    std::uint64_t raw = 0;
    if (error_ != FrameError::None) return 0.0f;
    if (r_.get(kAngleBits, raw) != Status::Ok) {
      error_ = FrameError::BadLength;
      return 0.0f;
    }
    return dequantise_angle(static_cast<std::uint32_t>(raw));
  }
  std::uint64_t get_uint(unsigned bits, std::uint64_t min, std::uint64_t max) {
    std::uint64_t raw = 0;
    if (error_ != FrameError::None) return 0;
    if (r_.get(bits, raw) != Status::Ok) {
      error_ = FrameError::BadLength;
      return 0;
    }
    if (raw < min || raw > max) {
      error_ = FrameError::FieldOutOfRange;
      return 0;
    }
    return raw;
  }
  FrameError finish() {
    while (error_ == FrameError::None && r_.bits_left() > 0) {
      const auto n = static_cast<unsigned>(r_.bits_left() > 32 ? 32 : r_.bits_left());
      std::uint64_t raw = 0;
      if (r_.get(n, raw) != Status::Ok)
        error_ = FrameError::BadLength;
      else if (raw != 0)
        error_ = FrameError::ReservedBitsSet;
    }
    return error_;
  }

 private:
  double fail(FrameError e) {
    error_ = e;
    return 0.0;
  }
  BitReader r_;
  FrameError error_ = FrameError::None;
};

FrameError decode_payload(const std::uint8_t* payload, Message& m) {
  PayloadReader r(payload);
  switch (m.type) {
    case MessageType::RendezvousRequest: {
      RendezvousRequest& q = m.request;
      q.request_id = static_cast<std::uint16_t>(r.get_uint(kRequestIdBits, 0, kMaxRequestId));
      q.north_m = r.get_quantity(kPositionQ);
      q.east_m = r.get_quantity(kPositionQ);
      q.depth_m = r.get_quantity(kDepthQ);
      q.leader_course_rad = r.get_angle();
      q.leader_speed_mps = static_cast<float>(r.get_quantity(kSpeedQ));
      q.rendezvous_time_s = r.get_quantity(kMissionTimeQ);
      q.tolerance_s = r.get_quantity(kToleranceQ);
      break;
    }
    case MessageType::Proceed: {
      Proceed& p = m.proceed;
      p.request_id = static_cast<std::uint16_t>(r.get_uint(kRequestIdBits, 0, kMaxRequestId));
      p.eta_s = r.get_quantity(kMissionTimeQ);
      p.planned_tf_s = r.get_quantity(kDurationQ);
      p.follower_north_m = r.get_quantity(kPositionQ);
      p.follower_east_m = r.get_quantity(kPositionQ);
      p.follower_depth_m = r.get_quantity(kDepthQ);
      break;
    }
    case MessageType::Cancel: {
      Cancel& c = m.cancel;
      c.request_id = static_cast<std::uint16_t>(r.get_uint(kRequestIdBits, 0, kMaxRequestId));
      c.reason = static_cast<CancelReason>(r.get_uint(kCancelReasonBits, 1, kMaxCancelReason));
      c.follower_north_m = r.get_quantity(kPositionQ);
      c.follower_east_m = r.get_quantity(kPositionQ);
      c.follower_depth_m = r.get_quantity(kDepthQ);
      break;
    }
    case MessageType::Ack:
      m.ack.acked_counter = static_cast<std::uint32_t>(r.get_uint(kAckCounterBits, 0, 0xFFFFFFFFu));
      break;
    case MessageType::LeaderStatus: {
      LeaderStatus& s = m.leader_status;
      s.north_m = r.get_quantity(kPositionQ);
      s.east_m = r.get_quantity(kPositionQ);
      s.depth_m = r.get_quantity(kDepthQ);
      s.course_rad = r.get_angle();
      s.speed_mps = static_cast<float>(r.get_quantity(kSpeedQ));
      s.fix_time_s = r.get_quantity(kMissionTimeQ);
      break;
    }
    default: return FrameError::UnknownType;
  }
  return r.finish();
}

void put_be(std::uint8_t* p, std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) {
    p[i] = static_cast<std::uint8_t>(v >> (8 * (bytes - 1 - i)));
  }
}
std::uint64_t get_be(const std::uint8_t* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

void seal_crc(std::uint8_t* bytes) { put_be(bytes + kOffsetCrc, crc16_ccitt(bytes, kOffsetCrc), 2); }

}  // namespace

const char* to_string(FrameError e) {
  switch (e) {
    case FrameError::None: return "none";
    case FrameError::BadLength: return "bad_length";
    case FrameError::UnknownVersion: return "unknown_version";
    case FrameError::BadCrc: return "bad_crc";
    case FrameError::UnknownType: return "unknown_type";
    case FrameError::FieldOutOfRange: return "field_out_of_range";
    case FrameError::ReservedBitsSet: return "reserved_bits_set";
    case FrameError::BadTag: return "bad_tag";
    case FrameError::Count: break;
  }
  return "unknown";
}

Status quantise(double value, const Quantity& q, std::int64_t& code) {
  if (!std::isfinite(value)) return Status::NotFinite;
  // The value itself must lie in the documented range; min/max are exact multiples of the
  // resolution, so the rounded code then cannot leave [min_code, max_code] (rounding is monotone).
  if (value < q.min_value() || value > q.max_value()) return Status::OutOfRange;
  const auto c = static_cast<std::int64_t>(std::floor(value * q.scale + 0.5));
  if (c < q.min_code || c > q.max_code) return Status::OutOfRange;  // defensive, unreachable
  code = c;
  return Status::Ok;
}

double dequantise(std::int64_t code, const Quantity& q) { return static_cast<double>(code) / q.scale; }

Status quantise_angle(float angle_rad, std::uint32_t& code) {
  const auto a = static_cast<double>(angle_rad);
  if (!std::isfinite(a)) return Status::NotFinite;
  // One turn either way, with the bound rounded to float so that a float 2 pi passes; the
  // bound also keeps the rounded code far inside int64 (a huge value must not reach the cast).
  constexpr double kLimit = static_cast<double>(static_cast<float>(fm::kTwoPi));
  if (a < -kLimit || a > kLimit) return Status::OutOfRange;
  constexpr double kCodesPerRad = static_cast<double>(kAngleCodes) / fm::kTwoPi;
  const auto c = static_cast<std::int64_t>(std::floor(a * kCodesPerRad + 0.5));
  // A direction: reducing modulo one turn is exact, not a wrap of a magnitude.
  const std::int64_t n = static_cast<std::int64_t>(kAngleCodes);
  code = static_cast<std::uint32_t>(((c % n) + n) % n);
  return Status::Ok;
}

float dequantise_angle(std::uint32_t code) {
  constexpr double kRadPerCode = fm::kTwoPi / static_cast<double>(kAngleCodes);
  const std::int64_t c =
      code <= kAngleCodes / 2 ? static_cast<std::int64_t>(code) : static_cast<std::int64_t>(code) - kAngleCodes;
  return static_cast<float>(static_cast<double>(c) * kRadPerCode);
}

Status encode_frame(const Message& message, std::uint8_t source_id, std::uint8_t destination_id, std::uint32_t counter,
                    hal::ModemFrame& out) {
  out.length = 0;
  std::uint8_t bytes[kFrameBytes] = {};
  const auto type = static_cast<std::uint8_t>(message.type);
  if (type == 0 || type > kMaxMessageType) return Status::InvalidArgument;
  const Status s = encode_payload(message, bytes + kOffsetPayload);
  if (s != Status::Ok) return s;
  bytes[kOffsetVersionType] = static_cast<std::uint8_t>((kFrameVersion << 4) | type);
  bytes[kOffsetSource] = source_id;
  bytes[kOffsetDestination] = destination_id;
  put_be(bytes + kOffsetCounter, counter, 4);
  // Tag bytes stay zero until an authenticator seals the frame (write_tag).
  seal_crc(bytes);
  for (std::size_t i = 0; i < kFrameBytes; ++i) out.bytes[i] = bytes[i];
  out.length = static_cast<std::uint8_t>(kFrameBytes);
  return Status::Ok;
}

void write_tag(hal::ModemFrame& frame, std::uint64_t tag) {
  put_be(frame.bytes + kOffsetTag, tag, kTagBytes);
  seal_crc(frame.bytes);
}

namespace {
FrameError check_envelope(const std::uint8_t* bytes, std::size_t length) {
  if (bytes == nullptr || length != kFrameBytes) return FrameError::BadLength;
  // Version before CRC: a later version may place its CRC elsewhere.
  const std::uint8_t version = bytes[kOffsetVersionType] >> 4;
  if (version != kFrameVersion) return FrameError::UnknownVersion;
  if (crc16_ccitt(bytes, kOffsetCrc) != get_be(bytes + kOffsetCrc, 2)) return FrameError::BadCrc;
  return FrameError::None;
}
}  // namespace

FrameError check_envelope(const hal::ModemFrame& frame) {
  if (frame.length > kFrameBytes) return FrameError::BadLength;  // never read past bytes[]
  return check_envelope(frame.bytes, frame.length);
}

std::uint64_t read_tag(const hal::ModemFrame& frame) { return get_be(frame.bytes + kOffsetTag, kTagBytes); }

FrameError decode_frame(const std::uint8_t* bytes, std::size_t length, DecodedFrame& out) {
  const FrameError envelope = check_envelope(bytes, length);
  if (envelope != FrameError::None) return envelope;
  const std::uint8_t version = bytes[kOffsetVersionType] >> 4;
  const std::uint8_t type = bytes[kOffsetVersionType] & 0x0Fu;
  if (type == 0 || type > kMaxMessageType) return FrameError::UnknownType;

  DecodedFrame f;
  f.header.version = version;
  f.header.type = static_cast<MessageType>(type);
  f.header.source_id = bytes[kOffsetSource];
  f.header.destination_id = bytes[kOffsetDestination];
  f.header.counter = static_cast<std::uint32_t>(get_be(bytes + kOffsetCounter, 4));
  f.header.tag = get_be(bytes + kOffsetTag, kTagBytes);
  f.message.type = f.header.type;
  const FrameError e = decode_payload(bytes + kOffsetPayload, f.message);
  if (e != FrameError::None) return e;
  out = f;
  return FrameError::None;
}

FrameError decode_frame(const hal::ModemFrame& frame, DecodedFrame& out) {
  if (frame.length > kFrameBytes) return FrameError::BadLength;  // never read past bytes[]
  return decode_frame(frame.bytes, frame.length, out);
}

}  // namespace rdv::comms
