// store/record_store.cpp — see record_store.hpp.
#include "firmware/store/record_store.hpp"

#include <cstring>

namespace rdv::store {

namespace {

void put16(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  put16(p, v);
  put16(p + 2, v >> 16);
}
std::uint32_t get16(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8);
}
std::uint32_t get32(const std::uint8_t* p) { return get16(p) | (get16(p + 2) << 16); }

// a is newer than b in serial-number order (RFC 1982): the sequence may wrap.
bool newer(std::uint32_t a, std::uint32_t b) { return a != b && (a - b) < 0x80000000u; }

}  // namespace

void MappedMedium::read(std::uint8_t slot, std::size_t offset, std::uint8_t* out, std::size_t n) const {
  if (slot > 1 || offset > slot_bytes_ || n > slot_bytes_ - offset) {
    std::memset(out, 0xff, n);  // outside the medium reads as erased: never as a good slot
    return;
  }
  const volatile std::uint8_t* p = base_ + slot * slot_bytes_ + offset;
  for (std::size_t i = 0; i < n; ++i) out[i] = p[i];
}

bool MappedMedium::erase(std::uint8_t slot) {
  if (slot > 1) return false;
  volatile std::uint8_t* p = base_ + slot * slot_bytes_;
  for (std::size_t i = 0; i < slot_bytes_; ++i) p[i] = 0xff;
  return true;
}

bool MappedMedium::program(std::uint8_t slot, std::size_t offset, const std::uint8_t* data, std::size_t n) {
  if (slot > 1 || offset > slot_bytes_ || n > slot_bytes_ - offset) return false;
  // Byte by byte through a volatile pointer: the order of the writes is the order of the bytes,
  // as the power-loss test assumes.
  volatile std::uint8_t* p = base_ + slot * slot_bytes_ + offset;
  for (std::size_t i = 0; i < n; ++i) p[i] = data[i];
  return true;
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    for (int b = 0; b < 8; ++b) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

int RecordStore::read_slot(std::uint8_t s, std::uint8_t* buf, std::uint32_t& sequence) const {
  const std::size_t slot = medium_.slot_bytes();
  if (slot < kHeaderBytes + kCrcBytes) return -1;
  medium_.read(s, 0, buf, kHeaderBytes);
  if (buf[0] != 'R' || buf[1] != 'S' || buf[2] != kFormat || buf[3] != 0) return -1;
  const std::size_t n = get16(buf + 8);
  if (n > kMaxPayloadBytes || kHeaderBytes + n + kCrcBytes > slot) return -1;
  medium_.read(s, kHeaderBytes, buf + kHeaderBytes, n + kCrcBytes);
  if (crc32(buf, kHeaderBytes + n) != get32(buf + kHeaderBytes + n)) return -1;
  // The records must tile the payload exactly: a CRC that matches by chance over bytes that do
  // not parse is still refused.
  std::size_t at = 0;
  while (at + 4 <= n) at += 4 + get16(buf + kHeaderBytes + at + 2);
  if (at != n) return -1;
  sequence = get32(buf + 4);
  return static_cast<int>(n);
}

RecordStore::MountResult RecordStore::mount() {
  MountResult r;
  payload_bytes_ = 0;
  sequence_ = 0;
  have_slot_ = false;
  for (std::uint8_t s = 0; s < 2; ++s) {
    std::uint32_t seq = 0;
    const int n = read_slot(s, image_, seq);
    if (n < 0) {
      std::uint8_t first = 0xff;
      medium_.read(s, 0, &first, 1);
      if (first != 0xff) ++r.bad_slots;  // an erased slot is not a bad one
      continue;
    }
    if (have_slot_ && !newer(seq, sequence_)) continue;
    std::memcpy(payload_, image_ + kHeaderBytes, static_cast<std::size_t>(n));
    payload_bytes_ = static_cast<std::size_t>(n);
    sequence_ = seq;
    newest_ = s;
    have_slot_ = true;
  }
  r.ok = have_slot_;
  r.slot = newest_;
  r.sequence = sequence_;
  return r;
}

int RecordStore::find(std::uint16_t key) const {
  std::size_t at = 0;
  while (at + 4 <= payload_bytes_) {
    if (get16(payload_ + at) == key) return static_cast<int>(at);
    at += 4 + get16(payload_ + at + 2);
  }
  return -1;
}

std::size_t RecordStore::load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) const {
  const int at = find(key);
  if (at < 0 || out == nullptr) return 0;
  const std::size_t len = get16(payload_ + at + 2);
  const std::size_t n = len < capacity ? len : capacity;
  std::memcpy(out, payload_ + at + 4, n);
  return n;
}

bool RecordStore::store(std::uint16_t key, const std::uint8_t* data, std::size_t length) {
  if ((data == nullptr && length > 0) || length > kMaxRecordBytes) {
    ++failed_;
    return false;
  }
  // The new set in image_: the other records unchanged and in order, then this one.
  std::uint8_t* payload = image_ + kHeaderBytes;
  std::size_t n = 0;
  for (std::size_t at = 0; at + 4 <= payload_bytes_;) {
    const std::size_t len = 4 + get16(payload_ + at + 2);
    if (get16(payload_ + at) != key) {
      std::memcpy(payload + n, payload_ + at, len);
      n += len;
    }
    at += len;
  }
  if (n + 4 + length > kMaxPayloadBytes || kHeaderBytes + n + 4 + length + kCrcBytes > medium_.slot_bytes()) {
    ++failed_;
    return false;  // no room
  }
  put16(payload + n, key);
  put16(payload + n + 2, static_cast<std::uint32_t>(length));
  if (length > 0) std::memcpy(payload + n + 4, data, length);
  n += 4 + length;
  const std::uint32_t seq = sequence_ + 1u;
  image_[0] = 'R';
  image_[1] = 'S';
  image_[2] = kFormat;
  image_[3] = 0;
  put32(image_ + 4, seq);
  put16(image_ + 8, static_cast<std::uint32_t>(n));
  put32(image_ + kHeaderBytes + n, crc32(image_, kHeaderBytes + n));
  // Never the slot holding the newest good copy: a cut write there could lose both sets.
  const std::uint8_t target = have_slot_ ? static_cast<std::uint8_t>(1u - newest_) : 0u;
  if (!commit(image_, kHeaderBytes + n + kCrcBytes, target)) {
    ++failed_;
    return false;
  }
  std::memcpy(payload_, payload, n);
  payload_bytes_ = n;
  sequence_ = seq;
  newest_ = target;
  have_slot_ = true;
  ++commits_;
  return true;
}

// Erase, program in byte order, read back. The set is committed once the last CRC byte is in.
bool RecordStore::commit(const std::uint8_t* image, std::size_t n, std::uint8_t slot) {
  if (!medium_.erase(slot) || !medium_.program(slot, 0, image, n)) return false;
  std::uint8_t chunk[32];
  for (std::size_t at = 0; at < n; at += sizeof chunk) {
    const std::size_t k = n - at < sizeof chunk ? n - at : sizeof chunk;
    medium_.read(slot, at, chunk, k);
    if (std::memcmp(chunk, image + at, k) != 0) return false;
  }
  return true;
}

}  // namespace rdv::store
