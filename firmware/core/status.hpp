// core/status.hpp — error values for the whole firmware.
// Owns: the Status codes, their names, and Result<T> (a value or the reason there is none).
// Never: exceptions, heap, or silent defaults — a failed call always says why.
#pragma once
#include <cstdint>
#include <utility>

namespace rdv {

enum class [[nodiscard]] Status : std::uint8_t{
    Ok = 0,
    Full,             // a fixed-capacity container or table has no room
    Empty,            // nothing to pop or read
    OutOfRange,       // an index or coordinate outside the valid domain
    InvalidArgument,  // a parameter that breaks a documented precondition
    NotFinite,        // NaN or infinity where a finite number was required
    Corrupt,          // bytes that fail a length, version or integrity check
    Stale,            // old or duplicate data
    Infeasible,       // no admissible answer exists (e.g. no feasible path)
    NotReady,         // a component used before its init succeeded
    Unsupported,      // a format or version this build does not handle
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::Full: return "full";
    case Status::Empty: return "empty";
    case Status::OutOfRange: return "out of range";
    case Status::InvalidArgument: return "invalid argument";
    case Status::NotFinite: return "not finite";
    case Status::Corrupt: return "corrupt";
    case Status::Stale: return "stale";
    case Status::Infeasible: return "infeasible";
    case Status::NotReady: return "not ready";
    case Status::Unsupported: return "unsupported";
  }
  return "unknown";
}

// A value, or a Status saying why there is none. T must be default-constructible (the firmware's
// plain structs all are), which keeps this a trivial aggregate with no placement tricks.
template <typename T>
class Result {
 public:
  constexpr Result(T value) : value_(std::move(value)), status_(Status::Ok) {}  // NOLINT: implicit by design
  constexpr Result(Status failure) : value_(), status_(failure) {}              // NOLINT
  [[nodiscard]] constexpr bool ok() const { return status_ == Status::Ok; }
  [[nodiscard]] constexpr Status status() const { return status_; }
  [[nodiscard]] constexpr const T& value() const { return value_; }
  [[nodiscard]] constexpr T& value() { return value_; }
  [[nodiscard]] constexpr T value_or(T fallback) const { return ok() ? value_ : fallback; }

 private:
  T value_;
  Status status_;
};

}  // namespace rdv
