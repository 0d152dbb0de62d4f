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

// Why a key text is not a usable key, for an error message that says what to fix: the length
// (32 hex digits), the first character that is not a hex digit (its position in `position`), or
// the all-zero key (what an unset configuration field holds; the authenticator refuses it).
enum class KeyTextProblem : std::uint8_t { None, Missing, WrongLength, NotHex, AllZero };
KeyTextProblem check_key_text(const char* hex, std::size_t length, std::size_t& position);
// "ok", "missing", "wrong length", "not hexadecimal", "all zero".
const char* to_string(KeyTextProblem p);
// A key file's text: the key with surrounding whitespace (a final newline, CR LF) removed.
// Returns the start and sets `length`; the problem is then check_key_text's of that span.
const char* trim_key_text(const char* text, std::size_t size, std::size_t& length);

}  // namespace rdv::comms
