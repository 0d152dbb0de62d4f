// The record store (firmware/store/record_store.hpp) on a medium in RAM: records round-trip
// through a restart (a new RecordStore mounting the same bytes), a corrupt slot is refused and
// the other one used, and a write cut by power loss at every byte of its erase and its program
// leaves, after a restart, the last committed value or the new one, never anything else.
#include <cstdint>
#include <cstring>

#include "firmware/port/store_check/power_loss.hpp"
#include "firmware/store/record_store.hpp"

#include <CppUTest/TestHarness.h>

using rdv::store::crc32;
using rdv::store::RecordStore;
using rdv::store::StoreMedium;

namespace {

constexpr std::size_t kSlot = 256;

// Two slots in RAM that lose power after `budget` byte operations (an erased or programmed byte
// each): the byte being programmed at the cut keeps only some of its new bits (NOR programming
// clears bits: old & new & a pattern), and nothing happens after it.
class CutMedium final : public StoreMedium {
 public:
  CutMedium() { std::memset(bytes_, 0xff, sizeof bytes_); }
  std::size_t slot_bytes() const override { return kSlot; }
  void read(std::uint8_t slot, std::size_t offset, std::uint8_t* out, std::size_t n) const override {
    std::memcpy(out, bytes_ + slot * kSlot + offset, n);
  }
  bool erase(std::uint8_t slot) override {
    for (std::size_t i = 0; i < kSlot; ++i) {
      if (!tick()) return false;
      bytes_[slot * kSlot + i] = 0xff;
    }
    return true;
  }
  bool program(std::uint8_t slot, std::size_t offset, const std::uint8_t* data, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t& b = bytes_[slot * kSlot + offset + i];
      if (!tick()) {
        if (!dead_twice_) b = static_cast<std::uint8_t>(b & data[i] & pattern_);  // half-programmed
        dead_twice_ = true;
        return false;
      }
      b = static_cast<std::uint8_t>(b & data[i]);
    }
    return true;
  }
  void cut_after(long ops, std::uint8_t pattern) {
    budget_ = ops;
    pattern_ = pattern;
    dead_twice_ = false;
  }
  void power_on() { budget_ = -1; }
  long ops() const { return ops_; }
  std::uint8_t* raw() { return bytes_; }

 private:
  bool tick() {
    ++ops_;
    if (budget_ < 0) return true;
    if (budget_ == 0) return false;
    --budget_;
    return true;
  }
  std::uint8_t bytes_[2 * kSlot];
  long budget_ = -1;
  long ops_ = 0;
  std::uint8_t pattern_ = 0xff;
  bool dead_twice_ = false;
};

std::uint32_t value_of(RecordStore& s, std::uint16_t key) {
  std::uint8_t b[4] = {};
  if (s.load(key, b, sizeof b) != 4) return 0xdeadbeefu;  // missing or a different length
  std::uint32_t v;
  std::memcpy(&v, b, 4);
  return v;
}
bool put(RecordStore& s, std::uint16_t key, std::uint32_t v) {
  std::uint8_t b[4];
  std::memcpy(b, &v, 4);
  return s.store(key, b, 4);
}
constexpr std::uint32_t kNone = 0xdeadbeefu;

}  // namespace

TEST_GROUP(RecordStore){};

TEST(RecordStore, Crc32CheckValue) {
  const char* s = "123456789";
  LONGS_EQUAL(0xcbf43926u, crc32(reinterpret_cast<const std::uint8_t*>(s), 9));
}

TEST(RecordStore, FreshMediumHasNoRecords) {
  CutMedium m;
  RecordStore s(m);
  const RecordStore::MountResult r = s.mount();
  CHECK_FALSE(r.ok);
  LONGS_EQUAL(0, r.bad_slots);
  std::uint8_t b[4];
  LONGS_EQUAL(0, s.load(7, b, sizeof b));
}

TEST(RecordStore, RecordsSurviveARestartAndAlternateSlots) {
  CutMedium m;
  {
    RecordStore s(m);
    (void)s.mount();
    CHECK_TRUE(put(s, 1, 111));
    CHECK_TRUE(put(s, 2, 222));
    CHECK_TRUE(put(s, 1, 333));  // replaces key 1
    LONGS_EQUAL(3, s.commits());
  }
  RecordStore again(m);
  const RecordStore::MountResult r = again.mount();
  CHECK_TRUE(r.ok);
  LONGS_EQUAL(3, r.sequence);
  LONGS_EQUAL(0, r.slot);  // 1st commit slot 0, 2nd slot 1, 3rd slot 0
  LONGS_EQUAL(333, value_of(again, 1));
  LONGS_EQUAL(222, value_of(again, 2));
  LONGS_EQUAL(kNone, value_of(again, 3));
  std::uint8_t two[2];
  LONGS_EQUAL(2, again.load(2, two, sizeof two));  // a short buffer gets the first bytes
}

TEST(RecordStore, ACorruptNewestSlotFallsBackToTheOther) {
  CutMedium m;
  {
    RecordStore s(m);
    (void)s.mount();
    CHECK_TRUE(put(s, 1, 10));  // slot 0
    CHECK_TRUE(put(s, 1, 20));  // slot 1, newest
  }
  m.raw()[kSlot + RecordStore::kHeaderBytes + 4] ^= 0x01u;  // one bit of the value in slot 1
  RecordStore s(m);
  const RecordStore::MountResult r = s.mount();
  CHECK_TRUE(r.ok);
  LONGS_EQUAL(0, r.slot);
  LONGS_EQUAL(1, r.bad_slots);
  LONGS_EQUAL(10, value_of(s, 1));
  // The next write goes to the bad slot, never over the good one.
  CHECK_TRUE(put(s, 1, 30));
  RecordStore t(m);
  CHECK_TRUE(t.mount().ok);
  LONGS_EQUAL(30, value_of(t, 1));
}

TEST(RecordStore, GarbageSlotsAreRefused) {
  CutMedium m;
  for (std::size_t i = 0; i < 2 * kSlot; ++i) m.raw()[i] = static_cast<std::uint8_t>(i * 37u + 11u);
  m.raw()[0] = 'R';
  m.raw()[1] = 'S';
  m.raw()[2] = RecordStore::kFormat;
  m.raw()[3] = 0;
  RecordStore s(m);
  const RecordStore::MountResult r = s.mount();
  CHECK_FALSE(r.ok);
  LONGS_EQUAL(2, r.bad_slots);
}

TEST(RecordStore, TheSequenceMayWrap) {
  CutMedium m;
  // Slot 1 holds sequence 0xffffffff (key 1 = 5), written by hand; a store makes sequence 0.
  std::uint8_t* p = m.raw() + kSlot;
  const std::uint8_t img[] = {'R', 'S', RecordStore::kFormat, 0, 0xff, 0xff, 0xff, 0xff, 8, 0, 1, 0, 4, 0, 5, 0, 0, 0};
  std::memcpy(p, img, sizeof img);
  const std::uint32_t c = crc32(p, sizeof img);
  std::memcpy(p + sizeof img, &c, 4);  // little-endian host (as every target here)
  {
    RecordStore s(m);
    const RecordStore::MountResult r = s.mount();
    CHECK_TRUE(r.ok);
    LONGS_EQUAL(5, value_of(s, 1));
    CHECK_TRUE(put(s, 1, 6));  // sequence 0 into slot 0
  }
  RecordStore s(m);
  const RecordStore::MountResult r = s.mount();
  LONGS_EQUAL(0, r.slot);
  LONGS_EQUAL(0, r.sequence);
  LONGS_EQUAL(6, value_of(s, 1));
}

TEST(RecordStore, TooLongOrNoRoomIsRefusedAndChangesNothing) {
  CutMedium m;
  RecordStore s(m);
  (void)s.mount();
  CHECK_TRUE(put(s, 1, 1));
  std::uint8_t big[RecordStore::kMaxRecordBytes + 1] = {};
  CHECK_FALSE(s.store(2, big, sizeof big));
  CHECK_FALSE(s.store(2, big, 250));  // fits the record limit, not the 256-byte slot
  CHECK_FALSE(s.store(2, nullptr, 4));
  LONGS_EQUAL(3, s.failed_commits());
  LONGS_EQUAL(1, value_of(s, 1));
  std::uint8_t b[4];
  LONGS_EQUAL(0, s.load(2, b, sizeof b));
}

// The power-loss sweep: from each starting state (no record; one commit; both slots full), a
// store of a new value cut after every number of byte operations, with three half-programmed
// patterns; after a restart the value is the old one or the new one (a half-programmed last byte
// may come out right), the old one whenever the cut came before the program's last byte, the
// new one when nothing was cut; and the store
// keeps working (the next value commits and survives another restart).
TEST(RecordStore, PowerLossAtEveryByteKeepsTheOldOrTheNewValue) {
  const std::uint8_t patterns[] = {0x00, 0xa5, 0xff};
  for (int history = 0; history < 3; ++history) {
    CutMedium probe;
    long total = 0;
    {  // the operations one uncut store takes from this state
      RecordStore s(probe);
      (void)s.mount();
      for (int h = 0; h < history; ++h) CHECK_TRUE(put(s, 9, 100u + static_cast<std::uint32_t>(h)));
      CHECK_TRUE(put(s, 4, 4444));
      const long before = probe.ops();
      CHECK_TRUE(put(s, 9, 777));
      total = probe.ops() - before;
    }
    const std::uint32_t old_value = history == 0 ? kNone : 100u + static_cast<std::uint32_t>(history - 1);
    for (long cut = 0; cut <= total; ++cut) {
      for (std::uint8_t pattern : patterns) {
        CutMedium m;
        {
          RecordStore s(m);
          (void)s.mount();
          for (int h = 0; h < history; ++h) CHECK_TRUE(put(s, 9, 100u + static_cast<std::uint32_t>(h)));
          CHECK_TRUE(put(s, 4, 4444));
          m.cut_after(cut, pattern);
          const bool done = put(s, 9, 777);
          CHECK_EQUAL(cut == total, done);
        }
        m.power_on();
        RecordStore s(m);
        const RecordStore::MountResult r = s.mount();
        CHECK_TRUE(r.ok);                   // the set with key 4 is committed in any case
        LONGS_EQUAL(4444, value_of(s, 4));  // the other record is never lost
        const std::uint32_t v = value_of(s, 9);
        CHECK_TRUE(v == old_value || v == 777u);
        if (cut < total - 1) LONGS_EQUAL(old_value, v);  // the last byte not even begun
        if (cut == total) LONGS_EQUAL(777u, v);
        CHECK_TRUE(put(s, 9, 888));
        RecordStore after(m);
        CHECK_TRUE(after.mount().ok);
        LONGS_EQUAL(888u, value_of(after, 9));
        LONGS_EQUAL(4444, value_of(after, 4));
      }
    }
  }
}

// The same sweep the Cortex-M7 image runs under QEMU (firmware/port/store_check), here on a
// region in RAM with the image's slot size.
TEST(RecordStore, TheSharedSweepFindsNoFailure) {
  static std::uint8_t region[2 * 256];
  const rdv::store_check::SweepResult r = rdv::store_check::sweep(region, 256);
  LONGS_EQUAL(0, r.failures);
  LONGS_EQUAL(-1, r.first_failure_cut);
  CHECK_TRUE(r.cuts > 800u);  // 3 histories x (256 + ~30 + 1) cuts x 3 patterns
  CHECK_TRUE(r.kept_old > 0u && r.got_new > 0u);
  LONGS_EQUAL(r.cuts, r.kept_old + r.got_new);
}
