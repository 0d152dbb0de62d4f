// StaticVector and RingBuffer: capacity, overflow reported (never undefined), order kept.
#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/static_vector.hpp"

#include <CppUTest/TestHarness.h>

using rdv::RingBuffer;
using rdv::StaticVector;
using rdv::Status;

namespace {
struct Counted {  // counts live objects to prove construction and destruction pair up
  static int live;
  int v = 0;
  explicit Counted(int x) : v(x) { ++live; }
  Counted(const Counted& o) : v(o.v) { ++live; }
  Counted& operator=(const Counted& o) = default;
  ~Counted() { --live; }
};
int Counted::live = 0;
}  // namespace

TEST_GROUP(StaticVector){};

TEST(StaticVector, PushUntilFullThenReportsFull) {
  StaticVector<int, 3> v;
  CHECK_TRUE(v.empty());
  CHECK(v.push_back(1) == Status::Ok);
  CHECK(v.push_back(2) == Status::Ok);
  CHECK(v.push_back(3) == Status::Ok);
  CHECK_TRUE(v.full());
  CHECK(v.push_back(4) == Status::Full);
  LONGS_EQUAL(3, v.size());
  LONGS_EQUAL(3, v[2]);
}

TEST(StaticVector, CheckedAccessPastEndIsOutOfRange) {
  StaticVector<int, 4> v;
  CHECK(v.push_back(7) == Status::Ok);
  CHECK_TRUE(v.at(0).ok());
  LONGS_EQUAL(7, v.at(0).value());
  CHECK(v.at(1).status() == Status::OutOfRange);
  CHECK(v.at(100).status() == Status::OutOfRange);
}

TEST(StaticVector, PopAndSwapRemove) {
  StaticVector<int, 4> v;
  CHECK(v.pop_back() == Status::Empty);
  for (int i = 0; i < 4; ++i) CHECK(v.push_back(i * 10) == Status::Ok);
  CHECK(v.swap_remove(1) == Status::Ok);  // last (30) moves into slot 1
  LONGS_EQUAL(3, v.size());
  LONGS_EQUAL(30, v[1]);
  CHECK(v.swap_remove(3) == Status::OutOfRange);
  CHECK(v.pop_back() == Status::Ok);
  LONGS_EQUAL(2, v.size());
}

TEST(StaticVector, ObjectsAreConstructedAndDestroyedExactlyOnce) {
  Counted::live = 0;
  {
    StaticVector<Counted, 5> v;
    CHECK(v.emplace_back(1) == Status::Ok);
    CHECK(v.emplace_back(2) == Status::Ok);
    StaticVector<Counted, 5> copy = v;
    LONGS_EQUAL(4, Counted::live);
    copy.clear();
    LONGS_EQUAL(2, Counted::live);
    CHECK(v.pop_back() == Status::Ok);
    LONGS_EQUAL(1, Counted::live);
  }
  LONGS_EQUAL(0, Counted::live);
}

TEST_GROUP(RingBuffer){};

TEST(RingBuffer, FifoOrderAcrossWrap) {
  RingBuffer<int, 3> q;
  int out = 0;
  for (int round = 0; round < 5; ++round) {
    CHECK(q.push(round) == Status::Ok);
    CHECK(q.push(round + 100) == Status::Ok);
    CHECK(q.pop(out) == Status::Ok);
    LONGS_EQUAL(round, out);
    CHECK(q.pop(out) == Status::Ok);
    LONGS_EQUAL(round + 100, out);
  }
  CHECK(q.pop(out) == Status::Empty);
}

TEST(RingBuffer, PushOnFullIsRefusedAndCounted) {
  RingBuffer<int, 2> q;
  CHECK(q.push(1) == Status::Ok);
  CHECK(q.push(2) == Status::Ok);
  CHECK(q.push(3) == Status::Full);
  CHECK(q.push(4) == Status::Full);
  LONGS_EQUAL(2, q.rejected());
  LONGS_EQUAL(1, q.peek(0).value());
  LONGS_EQUAL(2, q.peek(1).value());
  CHECK(q.peek(2).status() == Status::OutOfRange);
}

TEST(RingBuffer, OverwriteDropsOldestAndCounts) {
  RingBuffer<int, 2> q;
  q.push_overwrite(1);
  q.push_overwrite(2);
  q.push_overwrite(3);
  LONGS_EQUAL(1, q.dropped());
  int out = 0;
  CHECK(q.pop(out) == Status::Ok);
  LONGS_EQUAL(2, out);
  CHECK(q.pop(out) == Status::Ok);
  LONGS_EQUAL(3, out);
}
