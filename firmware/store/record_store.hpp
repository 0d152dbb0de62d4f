// store/record_store.hpp — the vehicle's non-volatile record store (hal::MissionData::load /
// store) on a flash-like medium of two equal slots: every store() writes the whole set of
// records, with a sequence number and a CRC-32, into the slot that does not hold the newest good
// copy, and only then takes it as the newest. A write cut at any byte (power loss) leaves the
// other slot intact, so mount() after any interruption finds the last committed set or the new
// one, never a mix (docs/vehicle.md "The persistent store").
// Owns: the slot format, the RAM copy of the newest set and the choice of the slot to write.
// Never: allocates, overwrites the slot holding the newest good copy, or returns bytes that did
// not pass the CRC.
#pragma once
#include <cstddef>
#include <cstdint>

namespace rdv::store {

// What the store needs of the medium: two slots of slot_bytes() bytes, readable at any time,
// erased (to 0xff) and programmed as on NOR flash. A cut write leaves any bytes in the slot being
// written. erase/program return false when the medium refuses (the store then reports failure).
class StoreMedium {
 public:
  virtual std::size_t slot_bytes() const = 0;
  virtual void read(std::uint8_t slot, std::size_t offset, std::uint8_t* out, std::size_t n) const = 0;
  virtual bool erase(std::uint8_t slot) = 0;
  virtual bool program(std::uint8_t slot, std::size_t offset, const std::uint8_t* data, std::size_t n) = 0;

 protected:
  ~StoreMedium() = default;
};

// A medium in memory the processor can write directly (the QEMU board's SSRAM; a RAM-backed
// store in a test): two consecutive slots of `slot_bytes` from `base`.
class MappedMedium final : public StoreMedium {
 public:
  MappedMedium(std::uint8_t* base, std::size_t slot_bytes) : base_(base), slot_bytes_(slot_bytes) {}
  std::size_t slot_bytes() const override { return slot_bytes_; }
  void read(std::uint8_t slot, std::size_t offset, std::uint8_t* out, std::size_t n) const override;
  bool erase(std::uint8_t slot) override;
  bool program(std::uint8_t slot, std::size_t offset, const std::uint8_t* data, std::size_t n) override;

 private:
  std::uint8_t* base_;
  std::size_t slot_bytes_;
};

// CRC-32 (IEEE 802.3, reflected 0xedb88320, init and final xor 0xffffffff): "123456789" ->
// 0xcbf43926.
std::uint32_t crc32(const std::uint8_t* data, std::size_t n);

class RecordStore {
 public:
  // Slot layout (little-endian): 'R' 'S', format 1, 0, sequence (u32), payload length (u16),
  // then the payload: records as key (u16), length (u16), bytes; then CRC-32 of all before it.
  static constexpr std::size_t kHeaderBytes = 10;
  static constexpr std::size_t kCrcBytes = 4;
  // The largest payload: the link's record (comms/link.hpp, 49 bytes) and room for a few more.
  static constexpr std::size_t kMaxPayloadBytes = 512;
  static constexpr std::size_t kMaxRecordBytes = 255;
  static constexpr std::uint8_t kFormat = 1;

  explicit RecordStore(StoreMedium& medium) : medium_(medium) {}

  struct MountResult {
    bool ok = false;             // a good slot was found (false: no records, a fresh store)
    std::uint8_t slot = 0;       // the slot it came from
    std::uint32_t sequence = 0;  // its sequence number
    std::uint8_t bad_slots = 0;  // slots that are neither erased nor good (cut writes, corruption)
  };
  // Reads both slots and takes the good one with the newer sequence (serial-number order, so the
  // counter may wrap); none good: no records. Call once at start, before load/store.
  MountResult mount();

  // hal::MissionData semantics: load copies min(capacity, length) bytes of record `key` and
  // returns how many (0: no such record); store replaces or adds it and returns true once the
  // new set is committed (programmed and read back). false: too long, no room, the medium
  // refused or read back different bytes; the previous set stays the newest.
  std::size_t load(std::uint16_t key, std::uint8_t* out, std::size_t capacity) const;
  bool store(std::uint16_t key, const std::uint8_t* data, std::size_t length);

  std::uint32_t sequence() const { return sequence_; }
  std::uint32_t commits() const { return commits_; }
  std::uint32_t failed_commits() const { return failed_; }  // every store() that returned false

 private:
  // Checks slot `s` into buf; returns its payload length, or -1 (not good).
  int read_slot(std::uint8_t s, std::uint8_t* buf, std::uint32_t& sequence) const;
  // Offset of record `key` in payload_, or -1.
  int find(std::uint16_t key) const;
  bool commit(const std::uint8_t* image, std::size_t n, std::uint8_t slot);

  StoreMedium& medium_;
  std::uint8_t payload_[kMaxPayloadBytes] = {};
  std::size_t payload_bytes_ = 0;
  std::uint32_t sequence_ = 0;
  bool have_slot_ = false;   // a good slot holds payload_
  std::uint8_t newest_ = 0;  // that slot
  std::uint32_t commits_ = 0;
  std::uint32_t failed_ = 0;
  // One slot image being built or read (header + payload + CRC).
  std::uint8_t image_[kHeaderBytes + kMaxPayloadBytes + kCrcBytes] = {};
};

}  // namespace rdv::store
