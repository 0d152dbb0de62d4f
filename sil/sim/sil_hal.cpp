// sil/sim/sil_hal.cpp — SIL backends of the hal/ drivers.
#include "sil/sim/sil_hal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace rdv::sil::sim {

// ---- PeriodicTrigger -------------------------------------------------------------------------

PeriodicTrigger::PeriodicTrigger(double period_s, hal::TimeUs start_us) : next_us_(start_us) {
  if (!(period_s > 0.0) || !std::isfinite(period_s) || period_s > 1e6)
    throw std::invalid_argument("sil::sim PeriodicTrigger: period must be in (0, 1e6] s");
  period_us_ = static_cast<hal::TimeUs>(std::llround(period_s * 1e6));
  if (period_us_ == 0) period_us_ = 1;
}

bool PeriodicTrigger::fire(hal::TimeUs now_us) {
  if (now_us < next_us_) return false;
  next_us_ += period_us_ * (1 + (now_us - next_us_) / period_us_);
  return true;
}

// ---- Navigation, sonar, HADCP ----------------------------------------------------------------

SilNavigation::SilNavigation(const NavigationParams& params, std::uint64_t seed)
    : sim_(params, seed), trigger_(1.0 / params.rate_hz) {}

void SilNavigation::update(hal::TimeUs now_us, const VehiclePose& truth) {
  if (!trigger_.fire(now_us)) return;
  latest_ = sim_.sample(now_us, truth);
  have_ = true;
}

bool SilNavigation::latest(hal::NavEstimate& out) {
  if (!have_) return false;
  out = latest_;
  return true;
}

SilSonar::SilSonar(const SonarParams& params, std::uint64_t seed)
    : sim_(params, seed), trigger_(1.0 / params.rate_hz) {}

bool SilSonar::update(hal::TimeUs now_us, const VehiclePose& truth, const std::vector<TruthObstacle>& obstacles) {
  if (!trigger_.fire(now_us)) return false;
  queue_.push_overwrite(sim_.ping(now_us, truth, obstacles));
  return true;
}

SilHadcp::SilHadcp(const HadcpParams& params, std::uint64_t seed)
    : sim_(params, seed), trigger_(params.ping_period_s) {}

bool SilHadcp::update(hal::TimeUs now_us, const VehiclePose& truth, const CurrentFn& current) {
  if (!trigger_.fire(now_us)) return false;
  queue_.push_overwrite(sim_.ping(now_us, truth, current));
  return true;
}

// ---- Mission data ----------------------------------------------------------------------------

void SilMissionData::set_map(const hal::MapView& m) {
  map_ = m;
  const std::size_t n = static_cast<std::size_t>(m.rows) * m.cols;
  if (m.water != nullptr)
    water_.assign(m.water, m.water + n);
  else
    water_.clear();
  map_.water = water_.empty() ? nullptr : water_.data();
}

void SilMissionData::set_forecast(const hal::CurrentForecastView& f) {
  forecast_ = f;
  const std::size_t n = static_cast<std::size_t>(f.nx) * f.ny * f.nz;
  auto copy = [n](const float* src, std::vector<float>& dst) {
    if (src != nullptr)
      dst.assign(src, src + n);
    else
      dst.clear();
    return dst.empty() ? nullptr : dst.data();
  };
  forecast_.u_mps = copy(f.u_mps, u_);
  forecast_.v_mps = copy(f.v_mps, v_);
  forecast_.w_mps = copy(f.w_mps, w_);
}

hal::MapView SilMissionData::map() const { return map_; }
hal::CurrentForecastView SilMissionData::current_forecast() const { return forecast_; }

SilMissionData::SilMissionData() : slots_(kMaxRecords) {}

SilMissionData::Slot* SilMissionData::find(std::uint16_t key) {
  for (Slot& s : slots_)
    if (s.used && s.key == key) return &s;
  return nullptr;
}

std::size_t SilMissionData::record_count() const {
  std::size_t n = 0;
  for (const Slot& s : slots_) n += s.used ? 1u : 0u;
  return n;
}

void SilMissionData::clear_records() {
  for (Slot& s : slots_) s.used = false;
}

std::size_t SilMissionData::load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) {
  const Slot* s = find(key);
  if (s == nullptr || out == nullptr) return 0;
  const std::size_t n = std::min<std::size_t>(capacity, s->length);
  if (n > 0) std::memcpy(out, s->bytes.data(), n);
  return n;
}

bool SilMissionData::store(std::uint16_t key, const std::uint8_t* data, std::size_t length) {
  if ((data == nullptr && length > 0) || length > kMaxRecordBytes) return false;
  Slot* s = find(key);
  if (s == nullptr) {
    for (Slot& free_slot : slots_) {
      if (!free_slot.used) {
        s = &free_slot;
        break;
      }
    }
  }
  if (s == nullptr) return false;  // store full
  s->used = true;
  s->key = key;
  s->length = static_cast<std::uint16_t>(length);
  if (length > 0) std::memcpy(s->bytes.data(), data, length);
  return true;
}

namespace {

constexpr char kMagic[] = "RDVNV1\n";
constexpr std::size_t kMagicLen = sizeof(kMagic) - 1;

std::uint32_t fnv1a(const std::vector<std::uint8_t>& b) {
  std::uint32_t h = 2166136261u;
  for (std::uint8_t c : b) {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}
void put_le(std::vector<std::uint8_t>& b, std::uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint32_t get_le(const std::vector<std::uint8_t>& b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(b[at + i]) << (8 * i);
  return v;
}

}  // namespace

bool SilMissionData::save_file(const std::string& path) const {
  // Records in key order, so the same store always writes the same file.
  std::vector<const Slot*> order;
  for (const Slot& s : slots_)
    if (s.used) order.push_back(&s);
  std::sort(order.begin(), order.end(), [](const Slot* a, const Slot* b) { return a->key < b->key; });
  std::vector<std::uint8_t> b(kMagic, kMagic + kMagicLen);
  put_le(b, static_cast<std::uint32_t>(order.size()), 4);
  for (const Slot* s : order) {
    put_le(b, s->key, 2);
    put_le(b, s->length, 2);
    b.insert(b.end(), s->bytes.begin(), s->bytes.begin() + s->length);
  }
  put_le(b, fnv1a(b), 4);
  // Write to a temporary and rename, so a crash mid-write keeps the previous file.
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(b.data(), 1, b.size(), f) == b.size();
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

bool SilMissionData::load_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  std::vector<std::uint8_t> b;
  std::uint8_t chunk[4096];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof(chunk), f);
    b.insert(b.end(), chunk, chunk + n);
    if (n < sizeof(chunk)) break;
  }
  std::fclose(f);
  if (b.size() < kMagicLen + 8 || std::memcmp(b.data(), kMagic, kMagicLen) != 0) return false;
  const std::vector<std::uint8_t> body(b.begin(), b.end() - 4);
  if (fnv1a(body) != get_le(b, b.size() - 4, 4)) return false;
  std::vector<Slot> loaded(kMaxRecords);
  std::size_t at = kMagicLen;
  const std::uint32_t count = get_le(body, at, 4);
  at += 4;
  if (count > kMaxRecords) return false;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (at + 4 > body.size()) return false;
    Slot& s = loaded[i];
    s.key = static_cast<std::uint16_t>(get_le(body, at, 2));
    const std::size_t len = get_le(body, at + 2, 2);
    at += 4;
    if (at + len > body.size() || len > kMaxRecordBytes) return false;
    for (std::uint32_t j = 0; j < i; ++j)
      if (loaded[j].key == s.key) return false;  // a key twice: not a file we wrote
    s.used = true;
    s.length = static_cast<std::uint16_t>(len);
    std::memcpy(s.bytes.data(), body.data() + at, len);
    at += len;
  }
  if (at != body.size()) return false;
  slots_ = std::move(loaded);
  return true;
}

}  // namespace rdv::sil::sim
