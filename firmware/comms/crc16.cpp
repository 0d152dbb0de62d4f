#include "firmware/comms/crc16.hpp"

namespace rdv::comms {

namespace {
// Byte-at-a-time table, built at compile time from the polynomial so no table is typed by hand.
struct Crc16Table {
  std::uint16_t v[256];
};
constexpr Crc16Table make_table() {
  Crc16Table t{};
  for (unsigned b = 0; b < 256; ++b) {
    auto crc = static_cast<std::uint16_t>(b << 8);
    for (int i = 0; i < 8; ++i) {
      crc =
          (crc & 0x8000u) ? static_cast<std::uint16_t>((crc << 1) ^ kCrc16Poly) : static_cast<std::uint16_t>(crc << 1);
    }
    t.v[b] = crc;
  }
  return t;
}
constexpr Crc16Table kTable = make_table();
static_assert(kTable.v[1] == kCrc16Poly, "table entry 1 is the polynomial itself");
}  // namespace

std::uint16_t crc16_ccitt_update(std::uint16_t crc, const std::uint8_t* bytes, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) {
    const auto idx = static_cast<std::uint8_t>((crc >> 8) ^ bytes[i]);
    crc = static_cast<std::uint16_t>((crc << 8) ^ kTable.v[idx]);
  }
  return crc;
}

}  // namespace rdv::comms
