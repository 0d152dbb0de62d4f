// core/text.hpp — building log lines without printf.
// Owns: a fixed buffer and appenders for text, integers and fixed-point decimals. Never:
// allocates, calls printf (newlib's float formatting allocates), or overflows: text past the
// capacity is cut and `truncated()` says so.
#pragma once
#include <cstddef>
#include <cstdint>

namespace rdv {

template <std::size_t N>
class LineBuilder {
  static_assert(N >= 2, "LineBuilder needs room for at least one character and the NUL");

 public:
  LineBuilder() { buf_[0] = '\0'; }
  const char* c_str() const { return buf_; }
  std::size_t size() const { return len_; }
  bool truncated() const { return truncated_; }
  void clear() {
    len_ = 0;
    truncated_ = false;
    buf_[0] = '\0';
  }
  LineBuilder& put(char c) {
    if (len_ + 1 < N) {
      buf_[len_++] = c;
      buf_[len_] = '\0';
    } else {
      truncated_ = true;
    }
    return *this;
  }
  LineBuilder& put(const char* s) {
    while (s != nullptr && *s != '\0') put(*s++);
    return *this;
  }
  LineBuilder& put_u64(std::uint64_t v) {
    char tmp[20];
    int n = 0;
    do {
      tmp[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0);
    while (n > 0) put(tmp[--n]);
    return *this;
  }
  LineBuilder& put_i64(std::int64_t v) {
    if (v < 0) {
      put('-');
      return put_u64(static_cast<std::uint64_t>(-(v + 1)) + 1u);
    }
    return put_u64(static_cast<std::uint64_t>(v));
  }
  // Fixed-point decimal with `decimals` digits, rounded half away from zero; NaN and infinities
  // are written as "nan", "inf", "-inf".
  LineBuilder& put_fixed(double v, int decimals) {
    if (v != v) return put("nan");
    if (v > 9.2e18) return put("inf");
    if (v < -9.2e18) return put("-inf");
    if (v < 0) {
      put('-');
      v = -v;
    }
    double scale = 1.0;
    for (int i = 0; i < decimals; ++i) scale *= 10.0;
    const double scaled = v * scale + 0.5;
    if (scaled > 1.8e19) return put("inf");
    const auto q = static_cast<std::uint64_t>(scaled);
    const auto s = static_cast<std::uint64_t>(scale);
    put_u64(q / s);
    if (decimals > 0) {
      put('.');
      std::uint64_t frac = q % s;
      for (std::uint64_t d = s / 10; d > 0; d /= 10) {
        put(static_cast<char>('0' + (frac / d) % 10));
      }
    }
    return *this;
  }

 private:
  char buf_[N];
  std::size_t len_ = 0;
  bool truncated_ = false;
};

}  // namespace rdv
