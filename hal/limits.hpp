// hal/limits.hpp — sizes fixed by the hardware contracts that cross the HAL.
// Owns: the wire and driver limits every HAL backend must respect. Never: anything that depends
// on firmware tuning (those capacities live in firmware/core/capacity.hpp).
#pragma once
#include <cstddef>
#include <cstdint>

namespace rdv::hal {

// One acoustic-modem frame: a WHOI Micro-Modem rate-0 packet carries 32 bytes.
inline constexpr std::size_t kModemFrameBytes = 32;
// Contacts a forward-looking sonar driver reports per ping (typical FLS trackers cap at 32).
inline constexpr std::size_t kSonarMaxContacts = 32;
// HADCP cells per horizontal profile: ~90 m range at 4 m cells is 23 cells; 32 leaves margin.
inline constexpr std::size_t kHadcpMaxCells = 32;
// One log line, including the terminating NUL.
inline constexpr std::size_t kLogLineBytes = 200;

}  // namespace rdv::hal
