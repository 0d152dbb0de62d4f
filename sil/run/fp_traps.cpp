// sil/run/fp_traps.cpp — the trap scope and the SIGFPE handler. The handler only calls
// async-signal-safe functions (write, _exit) plus glibc's backtrace_symbols_fd, which writes
// straight to the descriptor without malloc; backtrace() itself is called once at install so that
// its lazy loading of libgcc does not happen inside the handler.
#include "sil/run/fp_traps.hpp"

#include <execinfo.h>
#include <fenv.h>
#include <link.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <mutex>

#ifndef RDV_SIL_FP_TRAPS_DEFAULT
#define RDV_SIL_FP_TRAPS_DEFAULT 0
#endif

namespace rdv::sil::run {
namespace {

constexpr int kTraps = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

// Read by the handler: plain lock-free atomics (no TLS: a TLS access may allocate when this code
// ends up in a shared object). The SIL runs one mission per process or thread; the campaign forks.
std::atomic<const char*> g_where{"the SIL"};
std::atomic<std::uint64_t> g_time_us{0};
std::atomic<int> g_depth{0};  // > 0: inside an FpTrapScope (not paused)
std::atomic<std::uint64_t> g_armed{0};

// The executable's path and load range, for an addr2line hint (PIE: offset = address - bias).
char g_exe[512] = "";
std::uintptr_t g_exe_bias = 0, g_exe_lo = 0, g_exe_hi = 0;

struct Line {  // a fixed buffer the handler formats into
  char b[768];
  std::size_t n = 0;
  void put(const char* s) {
    while (*s != '\0' && n + 1 < sizeof b) b[n++] = *s++;
  }
  void dec(std::uint64_t v, int min_digits = 1) {
    char t[24];
    int k = 0;
    do {
      t[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 || k < min_digits);
    while (k > 0 && n + 1 < sizeof b) b[n++] = t[--k];
  }
  void hex(std::uintptr_t v) {
    put("0x");
    char t[2 * sizeof v];
    int k = 0;
    do {
      t[k++] = "0123456789abcdef"[v & 0xf];
      v >>= 4;
    } while (v != 0);
    while (k > 0 && n + 1 < sizeof b) b[n++] = t[--k];
  }
  void flush(int fd) {
    std::size_t off = 0;
    while (off < n) {
      const ssize_t w = ::write(fd, b + off, n - off);
      if (w <= 0) break;
      off += static_cast<std::size_t>(w);
    }
  }
};

const char* exception_name(int code) {
  switch (code) {
    case FPE_FLTINV:
      return "invalid operation (FE_INVALID: a NaN was produced or compared, or an out-of-range conversion)";
    case FPE_FLTDIV: return "division by zero (FE_DIVBYZERO)";
    case FPE_FLTOVF: return "overflow (FE_OVERFLOW)";
    case FPE_FLTUND: return "underflow (FE_UNDERFLOW)";
    case FPE_FLTRES: return "inexact result (FE_INEXACT)";
    case FPE_INTDIV: return "integer division by zero";
    case FPE_INTOVF: return "integer overflow";
    default: return "unknown SIGFPE code";
  }
}

void on_sigfpe(int, siginfo_t* info, void*) {
  Line l;
  l.put("rdv-sim: floating-point trap: ");
  l.put(exception_name(info->si_code));
  const auto addr = reinterpret_cast<std::uintptr_t>(info->si_addr);
  if (addr != 0) {
    l.put(" at ");
    l.hex(addr);
    if (addr >= g_exe_lo && addr < g_exe_hi && g_exe[0] != '\0') {
      l.put(" (addr2line -Cfie ");
      l.put(g_exe);
      l.put(" ");
      l.hex(addr - g_exe_bias);
      l.put(")");
    }
  }
  const std::uint64_t t = g_time_us.load(std::memory_order_relaxed);
  if (g_depth.load(std::memory_order_relaxed) > 0) {
    l.put(", in ");
    l.put(g_where.load(std::memory_order_relaxed));
    l.put(" at simulated time ");
    l.dec(t / 1000000u);
    l.put(".");
    l.dec((t / 1000u) % 1000u, 3);
    l.put(" s");
  } else {
    l.put(", outside the firmware's code");
  }
  l.put("\nrdv-sim: call stack:\n");
  l.flush(STDERR_FILENO);
  void* frames[48];
  const int n = ::backtrace(frames, 48);
  ::backtrace_symbols_fd(frames, n, STDERR_FILENO);
  _exit(kFpTrapExitCode);
}

int exe_range(dl_phdr_info* info, std::size_t, void*) {
  // The first object reported is the executable itself.
  g_exe_bias = info->dlpi_addr;
  g_exe_lo = ~std::uintptr_t{0};
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD) continue;
    const std::uintptr_t lo = info->dlpi_addr + ph.p_vaddr, hi = lo + ph.p_memsz;
    if (lo < g_exe_lo) g_exe_lo = lo;
    if (hi > g_exe_hi) g_exe_hi = hi;
  }
  return 1;
}

}  // namespace

std::uint64_t fp_trap_scopes_armed() { return g_armed.load(std::memory_order_relaxed); }

bool fp_traps_default() { return RDV_SIL_FP_TRAPS_DEFAULT != 0; }

bool fp_traps_supported() {
  static const bool supported = [] {
    const int old = fegetexcept();
    feclearexcept(FE_ALL_EXCEPT);
    const bool ok = feenableexcept(kTraps) != -1 && (fegetexcept() & kTraps) == kTraps;
    fedisableexcept(kTraps & ~old);  // a partial enable may have stuck
    feclearexcept(FE_ALL_EXCEPT);
    if (!ok)
      std::fprintf(stderr,
                   "rdv-sim: warning: floating-point traps are unavailable on this hardware (feenableexcept refused "
                   "FE_INVALID|FE_DIVBYZERO|FE_OVERFLOW); the run continues without them\n");
    return ok;
  }();
  return supported;
}

void install_fp_trap_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    const ssize_t k = ::readlink("/proc/self/exe", g_exe, sizeof g_exe - 1);
    g_exe[k > 0 ? k : 0] = '\0';
    dl_iterate_phdr(&exe_range, nullptr);
    void* warm[2];
    (void)::backtrace(warm, 2);  // loads libgcc's unwinder now, not in the handler
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = &on_sigfpe;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    if (sigaction(SIGFPE, &sa, nullptr) != 0) std::perror("rdv-sim: sigaction(SIGFPE)");
  });
}

void set_fp_trap_context(const char* where, std::uint64_t t_us) {
  g_where.store(where, std::memory_order_relaxed);
  g_time_us.store(t_us, std::memory_order_relaxed);
}

FpTrapScope::FpTrapScope(bool enabled) {
  if (!enabled || !fp_traps_supported()) return;
  install_fp_trap_handler();
  previous_ = fegetexcept();
  feclearexcept(FE_ALL_EXCEPT);  // a flag left by SIL code must not fire (x87) or be blamed
  g_depth.fetch_add(1, std::memory_order_relaxed);
  g_armed.fetch_add(1, std::memory_order_relaxed);
  feenableexcept(kTraps);
}

FpTrapScope::~FpTrapScope() {
  if (previous_ < 0) return;
  fedisableexcept(kTraps & ~previous_);
  feclearexcept(FE_ALL_EXCEPT);
  g_depth.fetch_sub(1, std::memory_order_relaxed);
}

FpTrapPause::FpTrapPause() : paused_(fegetexcept() & kTraps) {
  if (paused_ == 0) return;
  fedisableexcept(paused_);
  g_depth.fetch_sub(1, std::memory_order_relaxed);
}

FpTrapPause::~FpTrapPause() {
  if (paused_ == 0) return;
  feclearexcept(FE_ALL_EXCEPT);  // the SIL's flags (an inf sentinel) are not the firmware's
  g_depth.fetch_add(1, std::memory_order_relaxed);
  feenableexcept(paused_);
}

}  // namespace rdv::sil::run
