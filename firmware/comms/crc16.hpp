// comms/crc16.hpp — CRC-16/CCITT-FALSE, the integrity check of every modem frame.
// Owns: the checksum (poly 0x1021, init 0xFFFF, no reflection, xorout 0; check("123456789")
// = 0x29B1). Never: allocates or reads past the given length. It detects channel errors only;
// forgery is the job of the frame's MAC tag (issue 7).
#pragma once
#include <cstddef>
#include <cstdint>

namespace rdv::comms {

inline constexpr std::uint16_t kCrc16Init = 0xFFFF;
inline constexpr std::uint16_t kCrc16Poly = 0x1021;

// Continues a CRC over `length` more bytes; start with kCrc16Init.
std::uint16_t crc16_ccitt_update(std::uint16_t crc, const std::uint8_t* bytes, std::size_t length);

inline std::uint16_t crc16_ccitt(const std::uint8_t* bytes, std::size_t length) {
  return crc16_ccitt_update(kCrc16Init, bytes, length);
}

}  // namespace rdv::comms
