// core/static_vector.hpp — a vector with a compile-time capacity and inline storage.
// Owns: up to N elements of T in member storage. Never: allocates; overflow returns Status::Full
// and leaves the vector unchanged (no undefined behaviour, no truncation without a report).
#pragma once
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

#include "firmware/core/status.hpp"

namespace rdv {

template <typename T, std::size_t N>
class StaticVector {
  static_assert(N > 0, "StaticVector needs a positive capacity");

 public:
  using value_type = T;
  StaticVector() = default;
  StaticVector(const StaticVector& other) { copy_from(other); }
  StaticVector& operator=(const StaticVector& other) {
    if (this != &other) {
      clear();
      copy_from(other);
    }
    return *this;
  }
  ~StaticVector() { clear(); }

  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  [[nodiscard]] Status push_back(const T& v) {
    if (size_ == N) return Status::Full;
    ::new (static_cast<void*>(slot(size_))) T(v);
    ++size_;
    return Status::Ok;
  }
  template <typename... Args>
  [[nodiscard]] Status emplace_back(Args&&... args) {
    if (size_ == N) return Status::Full;
    ::new (static_cast<void*>(slot(size_))) T(std::forward<Args>(args)...);
    ++size_;
    return Status::Ok;
  }
  [[nodiscard]] Status pop_back() {
    if (size_ == 0) return Status::Empty;
    --size_;
    slot(size_)->~T();
    return Status::Ok;
  }
  // Removes element i by moving the last one into its place (order not kept; O(1)).
  [[nodiscard]] Status swap_remove(std::size_t i) {
    if (i >= size_) return Status::OutOfRange;
    if (i != size_ - 1) *slot(i) = std::move(*slot(size_ - 1));
    return pop_back();
  }
  void clear() {
    while (size_ > 0) {
      --size_;
      slot(size_)->~T();
    }
  }
  // Checked access: a Result naming OutOfRange instead of reading past the end.
  Result<T> at(std::size_t i) const {
    if (i >= size_) return Status::OutOfRange;
    return *slot(i);
  }
  // Unchecked access for hot loops whose bounds are already established.
  T& operator[](std::size_t i) { return *slot(i); }
  const T& operator[](std::size_t i) const { return *slot(i); }
  T* begin() { return slot(0); }
  T* end() { return slot(size_); }
  const T* begin() const { return slot(0); }
  const T* end() const { return slot(size_); }

 private:
  // storage_ is alignas(T); going through void* states that (and keeps -Wcast-align quiet).
  T* slot(std::size_t i) { return std::launder(static_cast<T*>(static_cast<void*>(storage_)) + i); }
  const T* slot(std::size_t i) const {
    return std::launder(static_cast<const T*>(static_cast<const void*>(storage_)) + i);
  }
  void copy_from(const StaticVector& other) {
    for (std::size_t i = 0; i < other.size_; ++i) ::new (static_cast<void*>(slot(i))) T(other[i]);
    size_ = other.size_;
  }

  alignas(T) unsigned char storage_[N * sizeof(T)];
  std::size_t size_ = 0;
};

}  // namespace rdv
