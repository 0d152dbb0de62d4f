// tests/fuzz/fuzz_support.hpp — shared pieces of the libFuzzer targets: a byte reader that turns
// the fuzzer's bytes into typed values (and its mirror writer, which makes the seed corpus), and
// FUZZ_CHECK, the property assertion (a failed property aborts: libFuzzer saves the input).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

// A broken property is a crash for libFuzzer: print what and where, then abort.
#define FUZZ_CHECK(cond)                                                                  \
  do {                                                                                    \
    if (!(cond)) {                                                                        \
      std::fprintf(stderr, "FUZZ_CHECK failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                       \
    }                                                                                     \
  } while (0)

namespace rdv::fuzz {

// Reads from the front; past the end every read yields zero bytes (so any input is usable).
//
// Floating-point values use a one-byte mode, so both plausible and hostile values are common:
//   mode < 0xE0 : a value inside [lo, hi]: lo + (hi - lo) * u16 / 65535 (u16 big-endian)
//   0xE0..0xEF  : a special value, picked by the next byte (NaN, +-inf, +-max, denormal, ...)
//   0xF0..0xFF  : the raw IEEE bit pattern (4 bytes float / 8 bytes double, big-endian)
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return pos_ < size_ ? size_ - pos_ : 0; }

  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint64_t be(unsigned bytes) {
    std::uint64_t v = 0;
    for (unsigned i = 0; i < bytes; ++i) v = (v << 8) | u8();
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(be(8)); }
  std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(be(4))); }
  bool flag() { return (u8() & 1u) != 0; }

  double f64(double lo, double hi) {
    const std::uint8_t mode = u8();
    if (mode < 0xE0) return lo + (hi - lo) * static_cast<double>(be(2)) / 65535.0;
    if (mode < 0xF0) return special(u8());
    const std::uint64_t bits = be(8);
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  float f32(float lo, float hi) {
    const std::uint8_t mode = u8();
    if (mode < 0xE0) {
      return static_cast<float>(static_cast<double>(lo) +
                                static_cast<double>(hi - lo) * static_cast<double>(be(2)) / 65535.0);
    }
    if (mode < 0xF0) return static_cast<float>(special(u8()));
    const auto bits = static_cast<std::uint32_t>(be(4));
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }

  static double special(std::uint8_t which) {
    constexpr double kSpecials[] = {
        std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::max(),
        -std::numeric_limits<double>::max(),
        static_cast<double>(std::numeric_limits<float>::max()),
        -static_cast<double>(std::numeric_limits<float>::max()),
        std::numeric_limits<double>::denorm_min(),
        static_cast<double>(std::numeric_limits<float>::denorm_min()),
        -0.0,
        0.0,
        1e30,
        -1e30,
        1e-30,
        4294967296.0,
        -9.3e18,
    };
    return kSpecials[which % (sizeof kSpecials / sizeof kSpecials[0])];
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// The mirror of ByteReader, for writing seed inputs with plausible values.
class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void be(std::uint64_t v, unsigned n) {
    for (unsigned i = n; i-- > 0;) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i64(std::int64_t v) { be(static_cast<std::uint64_t>(v), 8); }
  void i32(std::int32_t v) { be(static_cast<std::uint32_t>(v), 4); }
  void flag(bool v) { u8(v ? 1 : 0); }
  // In-range value (mode 0), quantised to the 16-bit grid of [lo, hi].
  void f64(double v, double lo, double hi) {
    u8(0);
    double t = (v - lo) / (hi - lo) * 65535.0;
    t = t < 0.0 ? 0.0 : t > 65535.0 ? 65535.0 : t;
    be(static_cast<std::uint64_t>(std::lround(t)), 2);
  }
  void f32(float v, float lo, float hi) {
    f64(static_cast<double>(v), static_cast<double>(lo), static_cast<double>(hi));
  }
  void special(std::uint8_t which) {
    u8(0xE0);
    u8(which);
  }
  std::vector<std::uint8_t> bytes;
};

inline bool finite(float v) { return std::isfinite(v); }
inline bool finite(double v) { return std::isfinite(v); }

}  // namespace rdv::fuzz
