// comms/frame_codec.hpp — one mission message <-> one 32-byte acoustic-modem frame: versioned
// header, 32-bit counter, bit-packed payload, 64-bit tag slot (the MAC of issue 7), CRC-16.
// Owns: the byte layout (docs/mission-messages.md) and every validity check of a received frame.
// Never: allocates, keeps state, or accepts a frame it cannot fully check; never wraps a value.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/comms/messages.hpp"
#include "firmware/core/status.hpp"
#include "hal/types.hpp"

namespace rdv::comms {

// --- byte layout (big-endian multi-byte fields) -----------------------------------------------
//  0        version (high nibble) | type (low nibble)
//  1        source id
//  2        destination id (0xFF = broadcast)
//  3..6     counter: per-sender, strictly increasing; issue 7 authenticates it (anti-replay)
//  7..21    payload, 120 bits, MSB first; unused bits are reserved and must be zero
//  22..29   tag: MAC over bytes 0..21 (issue 7); all zero when no authenticator is configured
//  30..31   CRC-16/CCITT-FALSE over bytes 0..29 (so a corrupted tag is a channel error, not a
//           forgery: the CRC is checked before the MAC)
inline constexpr std::size_t kFrameBytes = hal::kModemFrameBytes;
inline constexpr std::uint8_t kFrameVersion = 1;
inline constexpr std::uint8_t kBroadcastId = 0xFF;
inline constexpr std::size_t kOffsetVersionType = 0;
inline constexpr std::size_t kOffsetSource = 1;
inline constexpr std::size_t kOffsetDestination = 2;
inline constexpr std::size_t kOffsetCounter = 3;
inline constexpr std::size_t kOffsetPayload = 7;
inline constexpr std::size_t kPayloadBytes = 15;
inline constexpr std::size_t kPayloadBits = kPayloadBytes * 8;
inline constexpr std::size_t kOffsetTag = 22;
inline constexpr std::size_t kTagBytes = 8;
inline constexpr std::size_t kOffsetCrc = 30;
inline constexpr std::size_t kMacCoveredBytes = kOffsetTag;  // bytes 0..21
static_assert(kOffsetPayload + kPayloadBytes == kOffsetTag, "payload runs up to the tag");
static_assert(kOffsetTag + kTagBytes == kOffsetCrc, "tag runs up to the CRC");
static_assert(kOffsetCrc + 2 == kFrameBytes, "the frame is exactly one modem frame");

struct FrameHeader {
  std::uint8_t version = kFrameVersion;
  MessageType type = MessageType::Ack;
  std::uint8_t source_id = 0;
  std::uint8_t destination_id = 0;
  std::uint32_t counter = 0;
  std::uint64_t tag = 0;
};

struct DecodedFrame {
  FrameHeader header{};
  Message message{};
};

// Why a received frame was refused, in the order decode() checks. Each is counted by the link.
enum class FrameError : std::uint8_t {
  None = 0,
  BadLength,        // not exactly kFrameBytes (truncated or oversized)
  UnknownVersion,   // version nibble is not kFrameVersion
  BadCrc,           // CRC-16 mismatch: the channel corrupted the frame
  UnknownType,      // type nibble not in MessageType
  FieldOutOfRange,  // a payload code outside its field's range (e.g. depth > 1000 m)
  ReservedBitsSet,  // a reserved payload bit is one
  BadTag,           // the MAC does not verify (or is non-zero with no authenticator); link-level
  Count,
};
inline constexpr std::size_t kFrameErrorCount = static_cast<std::size_t>(FrameError::Count);

const char* to_string(FrameError e);

// Encodes `message` (its `type` picks the payload) into `out` (length = kFrameBytes, tag zero).
// Every field is validated: NaN/inf -> NotFinite, outside its documented range -> OutOfRange,
// an unassigned enum value -> OutOfRange, unknown type -> InvalidArgument. On failure `out` is
// left with length 0.
[[nodiscard]] Status encode_frame(const Message& message, std::uint8_t source_id, std::uint8_t destination_id,
                                  std::uint32_t counter, hal::ModemFrame& out);

// Writes the 64-bit tag into an encoded frame and recomputes the CRC (issue 7: compute the MAC
// over bytes [0, kMacCoveredBytes) of the encoded frame, then call this).
void write_tag(hal::ModemFrame& frame, std::uint64_t tag);

// The checks that need no parsing, in decode_frame's order: length, version, CRC. The link
// runs these, then verifies the tag, and only then parses the payload (docs/security.md: a
// forged frame is counted BadTag whatever garbage its payload holds, and is never parsed).
[[nodiscard]] FrameError check_envelope(const hal::ModemFrame& frame);
// The tag bytes of a frame that passed check_envelope.
std::uint64_t read_tag(const hal::ModemFrame& frame);

// Decodes and checks one received frame. `out` is meaningful only when the result is None.
[[nodiscard]] FrameError decode_frame(const std::uint8_t* bytes, std::size_t length, DecodedFrame& out);
[[nodiscard]] FrameError decode_frame(const hal::ModemFrame& frame, DecodedFrame& out);

// Quantisation helpers, exposed for tests and for callers that want to pre-check a value.
[[nodiscard]] Status quantise(double value, const Quantity& q, std::int64_t& code);
double dequantise(std::int64_t code, const Quantity& q);
[[nodiscard]] Status quantise_angle(float angle_rad, std::uint32_t& code);
float dequantise_angle(std::uint32_t code);

}  // namespace rdv::comms
