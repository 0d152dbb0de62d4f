// port/linux/wire_hal.cpp — the vehicle program's HAL backend (wire_hal.hpp).
#include "firmware/port/linux/wire_hal.hpp"

#include <cstring>

namespace rdv::port::linux_wire {
namespace {

void copy_text(char* out, std::size_t capacity, const char* in) {
  std::size_t n = 0;
  if (in != nullptr)
    while (n + 1 < capacity && in[n] != '\0') {
      out[n] = in[n];
      ++n;
    }
  out[n] = '\0';
}

float le_float(const std::uint8_t* p) {
  const std::uint32_t b = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                          (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  float v;
  std::memcpy(&v, &b, 4);
  return v;
}

}  // namespace

bool WireModem::transmit(const hal::ModemFrame& frame) {
  if (frame.length == 0 || frame.length > hal::kModemFrameBytes || busy_) return false;
  if (out_ == nullptr || out_->tx >= wire::kMaxTxPerFrame) {
    ++tx_dropped_;
    return false;
  }
  out_->tx_frame[out_->tx++] = frame;
  busy_ = true;  // transmitting now, for at least the frame's airtime
  return true;
}

void WireModem::begin_frame(const wire::FrameIn& in, wire::FrameOut& out) {
  out_ = &out;
  busy_ = in.modem_busy;
  for (std::size_t i = 0; i < in.rx; ++i) deliver(in.rx_frame[i]);
}

void WireAutopilot::command(const hal::AutopilotSetpoint& setpoint) {
  if (out_ == nullptr) return;
  out_->command = setpoint;
  ++out_->commands;
}

void WireLog::write(hal::LogLevel level, const char* component, const char* text) {
  if (lines_ == nullptr) return;
  if (*count_ >= capacity_) {
    if (dropped_ != nullptr) ++*dropped_;
    return;
  }
  wire::LogLine& l = lines_[(*count_)++];
  l.level = level;
  copy_text(l.component, sizeof(l.component), component);
  copy_text(l.text, sizeof(l.text), text);
}

void WireLog::collect_into(wire::LogLine* lines, std::uint16_t* count, std::uint32_t* dropped, std::size_t capacity) {
  lines_ = lines;
  count_ = count;
  dropped_ = dropped;
  capacity_ = capacity;
}

Status WireMissionData::load(const wire::MissionStartView& s) {
  const std::size_t cells = static_cast<std::size_t>(s.map.rows) * s.map.cols;
  const std::size_t nodes = static_cast<std::size_t>(s.forecast.nx) * s.forecast.ny * s.forecast.nz;
  if (cells > cap::kMapMaxCells || nodes > kNodes) return Status::OutOfRange;
  if ((cells > 0 && s.map.water == nullptr) ||
      (nodes > 0 && (s.forecast_u == nullptr || s.forecast_v == nullptr || s.forecast_w == nullptr)))
    return Status::InvalidArgument;
  if (cells > 0) std::memcpy(water_, s.map.water, cells);
  map_ = s.map;
  map_.water = water_;
  for (std::size_t i = 0; i < nodes; ++i) {
    u_[i] = le_float(s.forecast_u + 4 * i);
    v_[i] = le_float(s.forecast_v + 4 * i);
    w_[i] = le_float(s.forecast_w + 4 * i);
  }
  forecast_ = s.forecast;
  forecast_.u_mps = u_;
  forecast_.v_mps = v_;
  forecast_.w_mps = w_;
  return Status::Ok;
}

std::size_t WireMissionData::load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) {
  for (const Record& r : records_) {
    if (!r.used || r.key != key || out == nullptr) continue;
    const std::size_t n = capacity < r.length ? capacity : r.length;
    if (n > 0) std::memcpy(out, r.bytes, n);
    return n;
  }
  return 0;
}

bool WireMissionData::store(std::uint16_t key, const std::uint8_t* data, std::size_t length) {
  if ((data == nullptr && length > 0) || length > kMaxRecordBytes) return false;
  Record* slot = nullptr;
  for (Record& r : records_)
    if (r.used && r.key == key) slot = &r;
  for (Record& r : records_)
    if (slot == nullptr && !r.used) slot = &r;
  if (slot == nullptr) return false;
  slot->used = true;
  slot->key = key;
  slot->length = static_cast<std::uint16_t>(length);
  if (length > 0) std::memcpy(slot->bytes, data, length);
  return true;
}

void WireHal::begin_frame(const wire::FrameIn& in, wire::FrameOut& out) {
  clock.set(in.time_us);
  if (in.have_nav) navigation.deliver(in.nav);
  for (std::size_t i = 0; i < in.scans; ++i) sonar.deliver(in.scan[i]);
  for (std::size_t i = 0; i < in.profiles; ++i) hadcp.deliver(in.profile[i]);
  modem.begin_frame(in, out);
  autopilot.begin_frame(out);
  log.collect_into(out.log, &out.logs, &out.logs_dropped, wire::kMaxLogLinesPerFrame);
}

}  // namespace rdv::port::linux_wire
