// comms/bit_stream.hpp — MSB-first bit writer and reader over a caller's fixed byte buffer.
// Owns: the cursor and the bounds check. Never: allocates, writes or reads past the buffer, or
// truncates a value silently (a value wider than its field is refused with OutOfRange).
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/status.hpp"

namespace rdv::comms {

class BitWriter {
 public:
  BitWriter(std::uint8_t* buffer, std::size_t bytes) : buf_(buffer), bits_cap_(bytes * 8) {}

  // Appends the low `bits` bits of `value` (1..64), most significant first.
  [[nodiscard]] Status put(std::uint64_t value, unsigned bits) {
    if (bits == 0 || bits > 64) return Status::InvalidArgument;
    if (bits < 64 && (value >> bits) != 0) return Status::OutOfRange;
    if (pos_ + bits > bits_cap_) return Status::Full;
    for (unsigned i = bits; i-- > 0;) {
      const std::size_t byte = pos_ >> 3;
      const auto mask = static_cast<std::uint8_t>(0x80u >> (pos_ & 7u));
      if ((value >> i) & 1u) {
        buf_[byte] = static_cast<std::uint8_t>(buf_[byte] | mask);
      } else {
        buf_[byte] = static_cast<std::uint8_t>(buf_[byte] & ~mask);
      }
      ++pos_;
    }
    return Status::Ok;
  }
  // Two's complement in `bits` bits; refuses values outside [-2^(bits-1), 2^(bits-1) - 1].
  [[nodiscard]] Status put_signed(std::int64_t value, unsigned bits) {
    if (bits == 0 || bits > 63) return Status::InvalidArgument;
    const std::int64_t lo = -(std::int64_t{1} << (bits - 1));
    const std::int64_t hi = (std::int64_t{1} << (bits - 1)) - 1;
    if (value < lo || value > hi) return Status::OutOfRange;
    const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
    return put(static_cast<std::uint64_t>(value) & mask, bits);
  }
  std::size_t bit_position() const { return pos_; }
  std::size_t bits_left() const { return bits_cap_ - pos_; }

 private:
  std::uint8_t* buf_;
  std::size_t bits_cap_;
  std::size_t pos_ = 0;
};

class BitReader {
 public:
  BitReader(const std::uint8_t* buffer, std::size_t bytes) : buf_(buffer), bits_cap_(bytes * 8) {}

  [[nodiscard]] Status get(unsigned bits, std::uint64_t& out) {
    if (bits == 0 || bits > 64) return Status::InvalidArgument;
    if (pos_ + bits > bits_cap_) return Status::Empty;
    std::uint64_t v = 0;
    for (unsigned i = 0; i < bits; ++i) {
      const std::size_t byte = pos_ >> 3;
      const unsigned bit = (buf_[byte] >> (7u - (pos_ & 7u))) & 1u;
      v = (v << 1) | bit;
      ++pos_;
    }
    out = v;
    return Status::Ok;
  }
  [[nodiscard]] Status get_signed(unsigned bits, std::int64_t& out) {
    if (bits == 0 || bits > 63) return Status::InvalidArgument;
    std::uint64_t raw = 0;
    const Status s = get(bits, raw);
    if (s != Status::Ok) return s;
    const std::uint64_t sign = std::uint64_t{1} << (bits - 1);
    // Sign extension without relying on implementation-defined narrowing of negative values.
    out = (raw & sign) ? static_cast<std::int64_t>(raw) - static_cast<std::int64_t>(sign << 1)
                       : static_cast<std::int64_t>(raw);
    return Status::Ok;
  }
  std::size_t bit_position() const { return pos_; }
  std::size_t bits_left() const { return bits_cap_ - pos_; }

 private:
  const std::uint8_t* buf_;
  std::size_t bits_cap_;
  std::size_t pos_ = 0;
};

}  // namespace rdv::comms
