// port/store_check/power_loss.cpp — see power_loss.hpp.
#include "firmware/port/store_check/power_loss.hpp"

#include <cstring>

namespace rdv::store_check {

namespace {

constexpr std::uint32_t kNone = 0xdeadbeefu;
constexpr std::uint16_t kKey = 9, kOther = 4;
constexpr std::uint32_t kOtherValue = 4444, kNew = 777, kAfter = 888;

std::uint32_t value_of(const store::RecordStore& s, std::uint16_t key) {
  std::uint8_t b[4] = {};
  if (s.load(key, b, sizeof b) != 4) return kNone;
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}
bool put(store::RecordStore& s, std::uint16_t key, std::uint32_t v) {
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                             static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)};
  return s.store(key, b, 4);
}

// The state before the store that is cut: `history` commits of kKey, then kOther.
bool prepare(CutMedium& m, std::uint8_t* region, std::size_t slot, int history, store::RecordStore& s) {
  std::memset(region, 0xff, 2 * slot);
  m.power_on();
  (void)s.mount();
  for (int h = 0; h < history; ++h)
    if (!put(s, kKey, 100u + static_cast<std::uint32_t>(h))) return false;
  return put(s, kOther, kOtherValue);
}

// One cut: true when the restart found an allowed state; counts which.
bool one_cut(std::uint8_t* region, std::size_t slot, int history, long cut, long total, std::uint8_t pattern,
             SweepResult& r) {
  CutMedium m(region, slot);
  {
    store::RecordStore s(m);
    if (!prepare(m, region, slot, history, s)) return false;
    m.cut_after(cut, pattern);
    if (put(s, kKey, kNew) != (cut == total)) return false;  // commits exactly when not cut
  }
  m.power_on();
  store::RecordStore s(m);
  if (!s.mount().ok || value_of(s, kOther) != kOtherValue) return false;
  const std::uint32_t old_value = history == 0 ? kNone : 100u + static_cast<std::uint32_t>(history - 1);
  const std::uint32_t v = value_of(s, kKey);
  if (cut == total) {  // not cut: the new value, nothing else
    if (v != kNew) return false;
    ++r.got_new;
  } else if (v == old_value) {
    ++r.kept_old;
  } else if (v == kNew && cut == total - 1) {  // a half-programmed last byte may come out right
    ++r.got_new;
  } else {
    return false;
  }
  if (!put(s, kKey, kAfter)) return false;
  store::RecordStore after(m);
  return after.mount().ok && value_of(after, kKey) == kAfter && value_of(after, kOther) == kOtherValue;
}

}  // namespace

void CutMedium::read(std::uint8_t slot, std::size_t offset, std::uint8_t* out, std::size_t n) const {
  std::memcpy(out, bytes_ + slot * slot_ + offset, n);
}

bool CutMedium::tick() {
  ++ops_;
  if (budget_ < 0) return true;
  if (budget_ == 0) return false;
  --budget_;
  return true;
}

bool CutMedium::erase(std::uint8_t slot) {
  for (std::size_t i = 0; i < slot_; ++i) {
    if (!tick()) return false;
    bytes_[slot * slot_ + i] = 0xff;
  }
  return true;
}

bool CutMedium::program(std::uint8_t slot, std::size_t offset, const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t& b = bytes_[slot * slot_ + offset + i];
    if (!tick()) {
      if (!cut_) b = static_cast<std::uint8_t>(b & data[i] & pattern_);  // half-programmed
      cut_ = true;
      return false;
    }
    b = static_cast<std::uint8_t>(b & data[i]);
  }
  return true;
}

SweepResult sweep(std::uint8_t* region, std::size_t slot_bytes) {
  SweepResult r;
  const std::uint8_t patterns[] = {0x00, 0xa5, 0xff};
  for (int history = 0; history < 3; ++history) {
    long total = 0;
    {  // the byte operations of one uncut store from this state
      CutMedium m(region, slot_bytes);
      store::RecordStore s(m);
      if (!prepare(m, region, slot_bytes, history, s)) {
        ++r.failures;
        continue;
      }
      const long before = m.ops();
      if (!put(s, kKey, kNew)) ++r.failures;
      total = m.ops() - before;
    }
    for (long cut = 0; cut <= total; ++cut) {
      for (std::uint8_t pattern : patterns) {
        ++r.cuts;
        if (one_cut(region, slot_bytes, history, cut, total, pattern, r)) continue;
        if (r.failures++ == 0) {
          r.first_failure_cut = cut;
          r.first_failure_history = history;
        }
      }
    }
  }
  return r;
}

}  // namespace rdv::store_check
