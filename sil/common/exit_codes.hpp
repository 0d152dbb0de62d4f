// sil/common/exit_codes.hpp — the one convention for the exit codes of the SIL's programs
// (rdv-sim and its subcommands, rdv-maptool; README.md, "Exit codes").
// Owns: the values. Never: a program-specific code beside them (a floating-point trap in the
// firmware's code keeps its documented 70, sil/run/fp_traps.hpp, and is an internal error).
#pragma once

namespace rdv::sil::cli {

inline constexpr int kExitOk = 0;        // the command completed (a run: whatever its outcome, in summary.json)
inline constexpr int kExitUnmet = 1;     // asked for (--fail-on-unmet, compare --min-agreement): not met
inline constexpr int kExitInput = 2;     // a usage or input error: nothing was run
inline constexpr int kExitInternal = 3;  // did not complete otherwise: a bug, a crashed run, I/O, a signal

}  // namespace rdv::sil::cli
