// Status names, Result, and the printf-free LineBuilder.
#include <cstring>

#include "firmware/core/status.hpp"
#include "firmware/core/text.hpp"

#include <CppUTest/TestHarness.h>

TEST_GROUP(StatusResult){};

TEST(StatusResult, EveryStatusHasAName) {
  for (int s = 0; s <= static_cast<int>(rdv::Status::Unsupported); ++s) {
    const char* name = rdv::to_string(static_cast<rdv::Status>(s));
    CHECK(std::strcmp(name, "unknown") != 0);
  }
  STRCMP_EQUAL("not finite", rdv::to_string(rdv::Status::NotFinite));
}

TEST(StatusResult, ResultCarriesValueOrReason) {
  rdv::Result<int> good(5);
  rdv::Result<int> bad(rdv::Status::Corrupt);
  CHECK_TRUE(good.ok());
  LONGS_EQUAL(5, good.value());
  CHECK_FALSE(bad.ok());
  CHECK(bad.status() == rdv::Status::Corrupt);
  LONGS_EQUAL(9, bad.value_or(9));
}

TEST_GROUP(LineBuilder){};

TEST(LineBuilder, FormatsIntegersAndFixedPoint) {
  rdv::LineBuilder<64> l;
  l.put("a=").put_i64(-42).put(" b=").put_u64(18446744073709551615ULL).put(" c=").put_fixed(3.14159, 3);
  STRCMP_EQUAL("a=-42 b=18446744073709551615 c=3.142", l.c_str());
  l.clear();
  l.put_fixed(-0.0049, 2).put(' ').put_fixed(2.5, 0).put(' ').put_i64(-9223372036854775807LL - 1);
  STRCMP_EQUAL("-0.00 3 -9223372036854775808", l.c_str());
}

TEST(LineBuilder, TruncatesAndSaysSo) {
  rdv::LineBuilder<6> l;
  l.put("hello world");
  STRCMP_EQUAL("hello", l.c_str());
  CHECK_TRUE(l.truncated());
}

TEST(LineBuilder, NonFiniteValues) {
  rdv::LineBuilder<32> l;
  l.put_fixed(0.0 / 0.0 == 0.0 ? 1.0 : __builtin_nan(""), 2).put(' ').put_fixed(__builtin_inf(), 1);
  STRCMP_EQUAL("nan inf", l.c_str());
}
