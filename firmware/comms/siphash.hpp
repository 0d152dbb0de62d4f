// comms/siphash.hpp — SipHash-2-4 (Aumasson & Bernstein, 2012): a keyed pseudo-random function
// with a 128-bit key and a 64-bit output, the MAC of every modem frame (docs/security.md).
// Owns: the algorithm and the key's byte order. Never: allocates, reads past `length`, branches
// on key or message bytes, or depends on the host's endianness (every load is explicit LE).
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/status.hpp"

namespace rdv::comms {

inline constexpr std::size_t kSipHashKeyBytes = 16;

// The 128-bit key as 16 bytes, exactly as the reference implementation takes it:
// k0 = little-endian bytes 0..7, k1 = little-endian bytes 8..15.
struct SipHashKey {
  std::uint8_t bytes[kSipHashKeyBytes] = {};
};

// SipHash-2-4 of `length` bytes (`message` may be null only when length is 0). The result is
// the reference's 64-bit output as an integer (the reference writes it out little-endian).
std::uint64_t siphash24(const SipHashKey& key, const std::uint8_t* message, std::size_t length);

// Parses exactly 32 hex digits (either case, no separators or prefix) into a key: how keys come
// from configuration (the SIL scenario). InvalidArgument for a null pointer, a wrong length or a
// non-hex character; `out` is untouched on failure.
[[nodiscard]] Status siphash_key_from_hex(const char* hex, std::size_t length, SipHashKey& out);

}  // namespace rdv::comms
