#include "firmware/comms/siphash.hpp"

namespace rdv::comms {
namespace {

constexpr std::uint64_t rotl(std::uint64_t x, unsigned b) { return (x << b) | (x >> (64u - b)); }

// Little-endian load of 8 bytes, whatever the host's byte order.
std::uint64_t load_le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8u * i);
  return v;
}

struct SipState {
  std::uint64_t v0, v1, v2, v3;
  void round() {
    v0 += v1;
    v1 = rotl(v1, 13);
    v1 ^= v0;
    v0 = rotl(v0, 32);
    v2 += v3;
    v3 = rotl(v3, 16);
    v3 ^= v2;
    v0 += v3;
    v3 = rotl(v3, 21);
    v3 ^= v0;
    v2 += v1;
    v1 = rotl(v1, 17);
    v1 ^= v2;
    v2 = rotl(v2, 32);
  }
  // c = 2 compression rounds per 8-byte word.
  void compress(std::uint64_t m) {
    v3 ^= m;
    round();
    round();
    v0 ^= m;
  }
};

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::uint64_t siphash24(const SipHashKey& key, const std::uint8_t* message, std::size_t length) {
  const std::uint64_t k0 = load_le64(key.bytes);
  const std::uint64_t k1 = load_le64(key.bytes + 8);
  // Initialisation constants: "somepseudorandomlygeneratedbytes" (the SipHash paper, Sec. 2).
  SipState s{0x736f6d6570736575ull ^ k0, 0x646f72616e646f6dull ^ k1, 0x6c7967656e657261ull ^ k0,
             0x7465646279746573ull ^ k1};
  const std::size_t whole = length - (length % 8u);
  for (std::size_t i = 0; i < whole; i += 8) s.compress(load_le64(message + i));
  // Last word: the remaining 0..7 bytes little-endian, and the length mod 256 in the top byte.
  std::uint64_t last = static_cast<std::uint64_t>(length & 0xFFu) << 56;
  for (std::size_t i = 0; i < length % 8u; ++i) {
    last |= static_cast<std::uint64_t>(message[whole + i]) << (8u * i);
  }
  s.compress(last);
  // Finalisation: d = 4 rounds.
  s.v2 ^= 0xFFu;
  s.round();
  s.round();
  s.round();
  s.round();
  return s.v0 ^ s.v1 ^ s.v2 ^ s.v3;
}

Status siphash_key_from_hex(const char* hex, std::size_t length, SipHashKey& out) {
  if (hex == nullptr || length != 2 * kSipHashKeyBytes) return Status::InvalidArgument;
  SipHashKey k;
  for (std::size_t i = 0; i < kSipHashKeyBytes; ++i) {
    const int hi = hex_value(hex[2 * i]);
    const int lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return Status::InvalidArgument;
    k.bytes[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  out = k;
  return Status::Ok;
}

KeyTextProblem check_key_text(const char* hex, std::size_t length, std::size_t& position) {
  position = 0;
  if (hex == nullptr || length == 0) return KeyTextProblem::Missing;
  for (std::size_t i = 0; i < length; ++i) {
    if (hex_value(hex[i]) < 0) {
      position = i;
      return KeyTextProblem::NotHex;
    }
  }
  if (length != 2 * kSipHashKeyBytes) return KeyTextProblem::WrongLength;
  for (std::size_t i = 0; i < length; ++i)
    if (hex[i] != '0') return KeyTextProblem::None;
  return KeyTextProblem::AllZero;
}

const char* to_string(KeyTextProblem p) {
  switch (p) {
    case KeyTextProblem::None: return "ok";
    case KeyTextProblem::Missing: return "missing";
    case KeyTextProblem::WrongLength: return "wrong length";
    case KeyTextProblem::NotHex: return "not hexadecimal";
    case KeyTextProblem::AllZero: return "all zero";
  }
  return "unknown";
}

const char* trim_key_text(const char* text, std::size_t size, std::size_t& length) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  std::size_t a = 0, b = size;
  while (a < b && space(text[a])) ++a;
  while (b > a && space(text[b - 1])) --b;
  length = b - a;
  return text + a;
}

}  // namespace rdv::comms
