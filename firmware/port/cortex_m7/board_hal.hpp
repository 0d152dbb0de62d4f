// port/cortex_m7/board_hal.hpp — the smallest HAL backend for the link-check image: a clock
// from the DWT cycle counter and a log kept in a RAM ring. A vehicle port replaces this with its
// real drivers. Never: allocates or blocks.
#pragma once
#include <cstdint>

#include "hal/interfaces.hpp"

namespace rdv::port {

class DwtClock final : public hal::Clock {
 public:
  explicit DwtClock(std::uint32_t cpu_hz) : cycles_per_us_(cpu_hz / 1000000u) {}
  void start() {
    *reinterpret_cast<volatile std::uint32_t*>(0xE000EDFCu) |= (1u << 24);  // DEMCR.TRCENA
    *reinterpret_cast<volatile std::uint32_t*>(0xE0001000u) |= 1u;         // DWT_CTRL.CYCCNTENA
  }
  hal::TimeUs now_us() const override {
    // Extends the 32-bit counter; valid when called at least once per wrap (~9 s at 480 MHz).
    const std::uint32_t c = *reinterpret_cast<volatile std::uint32_t*>(0xE0001004u);
    if (c < last_) high_ += 1ull << 32;
    last_ = c;
    return (high_ | c) / cycles_per_us_;
  }

 private:
  std::uint32_t cycles_per_us_;
  mutable std::uint32_t last_ = 0;
  mutable std::uint64_t high_ = 0;
};

class RamLog final : public hal::LogSink {
 public:
  void write(hal::LogLevel, const char*, const char* text) override {
    for (const char* p = text; *p != '\0'; ++p) ring_[head_++ % sizeof ring_] = *p;
    ring_[head_++ % sizeof ring_] = '\n';
  }

 private:
  char ring_[4096] = {};
  std::uint32_t head_ = 0;
};

}  // namespace rdv::port
