// core/ring_buffer.hpp — a FIFO queue with a compile-time capacity.
// Owns: up to N elements in member storage and a count of what it had to refuse or drop.
// Never: allocates or overwrites silently; push on a full queue either fails (push) or drops the
// oldest element (push_overwrite), and either way the event is counted.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/status.hpp"

namespace rdv {

template <typename T, std::size_t N>
class RingBuffer {
  static_assert(N > 0, "RingBuffer needs a positive capacity");

 public:
  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == N; }
  std::uint32_t rejected() const { return rejected_; }  // pushes refused because full
  std::uint32_t dropped() const { return dropped_; }    // oldest elements overwritten

  [[nodiscard]] Status push(const T& v) {
    if (count_ == N) {
      ++rejected_;
      return Status::Full;
    }
    items_[(head_ + count_) % N] = v;
    ++count_;
    return Status::Ok;
  }
  // Keeps the newest data (sensor streams): drops the oldest element when full, and counts it.
  void push_overwrite(const T& v) {
    if (count_ == N) {
      head_ = (head_ + 1) % N;
      --count_;
      ++dropped_;
    }
    items_[(head_ + count_) % N] = v;
    ++count_;
  }
  [[nodiscard]] Status pop(T& out) {
    if (count_ == 0) return Status::Empty;
    out = items_[head_];
    head_ = (head_ + 1) % N;
    --count_;
    return Status::Ok;
  }
  // i = 0 is the oldest element.
  Result<T> peek(std::size_t i = 0) const {
    if (i >= count_) return Status::OutOfRange;
    return items_[(head_ + i) % N];
  }
  void clear() {
    head_ = 0;
    count_ = 0;
  }

 private:
  T items_[N] = {};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint32_t rejected_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace rdv
