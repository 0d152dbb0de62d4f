// SIL floating-point traps (sil/run/fp_traps.hpp): inside an FpTrapScope an invalid operation, a
// division by zero and an overflow each end the process with exit code 70 and a message naming the
// exception and the simulated time (death tests in forked children); outside the scope, after it,
// with it disabled or paused, the same operations quietly give NaN/inf; and whole SIL missions run
// with traps armed in every firmware frame complete (the firmware's normal paths raise none of the
// three exceptions). References are IEEE 754 results and the si_code names, not the code's output.
#include <fenv.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "sil/run/firmware_scope.hpp"
#include "sil/run/fp_traps.hpp"
#include "sil/run/runner.hpp"
#include "sil/run/scenario.hpp"

#include "tests/support/scenario_files.hpp"
#include "tests/support/sil_group.hpp"

using rdv::test::SilGroup;

using namespace rdv::sil::run;

namespace {

struct Child {
  bool exited = false;
  int code = -1;    // exit code when exited
  int signal = 0;   // terminating signal otherwise
  std::string err;  // what the child wrote to stderr
};

// Runs body() in a forked child with stderr captured; the child's exit code is body()'s result.
Child in_child(const std::function<int()>& body) {
  int fds[2];
  CHECK(::pipe(fds) == 0);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  CHECK(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[1]);
    const int rc = body();
    std::fflush(stderr);
    _exit(rc);
  }
  ::close(fds[1]);
  Child c;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) c.err.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  CHECK(::waitpid(pid, &status, 0) == pid);
  c.exited = WIFEXITED(status);
  if (c.exited)
    c.code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    c.signal = WTERMSIG(status);
  return c;
}

bool has(const std::string& text, const char* part) { return text.find(part) != std::string::npos; }

void check_trapped(const Child& c, const char* exception_words) {
  const std::string msg = "child: exited " + std::to_string(c.exited) + " code " + std::to_string(c.code) + " signal " +
                          std::to_string(c.signal) + ", stderr: " + c.err;
  CHECK_TEXT(c.exited, msg.c_str());
  CHECK_TEXT(c.code == kFpTrapExitCode, msg.c_str());
  CHECK_TEXT(has(c.err, "rdv-sim: floating-point trap: "), msg.c_str());
  CHECK_TEXT(has(c.err, exception_words), msg.c_str());
  CHECK_TEXT(!has(c.err, "not trapped"), msg.c_str());  // the child died at the operation
}

void check_clean(const Child& c) {
  const std::string msg = "child: exited " + std::to_string(c.exited) + " code " + std::to_string(c.code) + " signal " +
                          std::to_string(c.signal) + ", stderr: " + c.err;
  CHECK_TEXT(c.exited && c.code == 0, msg.c_str());
}

// The operations, through volatiles so that nothing is folded at compile time.
volatile float g_zero = 0.0f, g_one = 1.0f, g_big = 3.0e38f;
volatile double g_huge = 1.0e300;
volatile float g_sink = 0.0f;
volatile int g_isink = 0;

float invalid_op() { return g_zero / g_zero; }  // 0/0: NaN, FE_INVALID
float div_op() { return g_one / g_zero; }       // 1/0: inf, FE_DIVBYZERO
float overflow_op() { return g_big * g_big; }   // 9e76 in float: inf, FE_OVERFLOW

int trap_child(float (*op)()) {
  set_fp_trap_context("a firmware frame", 12345000);  // 12.345 s
  const FpTrapScope traps(true);
  g_sink = op();
  std::fprintf(stderr, "not trapped\n");
  return 0;
}

}  // namespace

// ---- inside a scope: each exception ends the run with the handler's code and message ----------

TEST_GROUP_BASE(FpTrapDeath, SilGroup){};

TEST(FpTrapDeath, ZeroOverZeroIsAnInvalidOperation) {
  const Child c = in_child([] { return trap_child(&invalid_op); });
  check_trapped(c, "invalid operation (FE_INVALID");
  CHECK_TEXT(has(c.err, "in a firmware frame at simulated time 12.345 s"), c.err.c_str());
  CHECK_TEXT(has(c.err, "addr2line -Cfie "), c.err.c_str());  // the code address, for addr2line
}

TEST(FpTrapDeath, OneOverZeroIsADivisionByZero) {
  check_trapped(in_child([] { return trap_child(&div_op); }), "division by zero (FE_DIVBYZERO)");
}

TEST(FpTrapDeath, FloatProductBeyondFltMaxIsAnOverflow) {
  check_trapped(in_child([] { return trap_child(&overflow_op); }), "overflow (FE_OVERFLOW)");
}

TEST(FpTrapDeath, DoubleToFloatBeyondFltMaxIsAnOverflow) {
  check_trapped(in_child([] {
                  const FpTrapScope traps(true);
                  g_sink = static_cast<float>(g_huge);
                  std::fprintf(stderr, "not trapped\n");
                  return 0;
                }),
                "overflow (FE_OVERFLOW)");
}

TEST(FpTrapDeath, OutOfRangeFloatToIntIsAnInvalidOperation) {
  check_trapped(in_child([] {  // cvttss2si of 3e38: the classic "cell index of a sentinel"
                  const FpTrapScope traps(true);
                  g_isink = static_cast<int>(g_big);
                  std::fprintf(stderr, "not trapped\n");
                  return 0;
                }),
                "invalid operation (FE_INVALID");
}

TEST(FpTrapDeath, FirmwareInitContextIsNamed) {
  const Child c = in_child([] {
    set_fp_trap_context("the firmware's init", 0);
    const FpTrapScope traps(true);
    g_sink = invalid_op();
    return 0;
  });
  check_trapped(c, "invalid operation");
  CHECK_TEXT(has(c.err, "in the firmware's init at simulated time 0.000 s"), c.err.c_str());
}

// ---- outside the scope nothing traps; NaN and inf come out as IEEE 754 says --------------------

TEST_GROUP_BASE(FpTrapScopeBounds, SilGroup){};

TEST(FpTrapScopeBounds, OutsideAScopeTheOperationsGiveNanAndInf) {
  check_clean(in_child([] {
    feclearexcept(FE_ALL_EXCEPT);
    volatile float a = invalid_op(), b = div_op(), c = overflow_op();  // volatile: GCC would otherwise
    // sink the operations past fetestexcept (it does not model the FP environment, no FENV_ACCESS)
    const bool flags = fetestexcept(FE_INVALID) && fetestexcept(FE_DIVBYZERO) && fetestexcept(FE_OVERFLOW);
    return std::isnan(a) && std::isinf(b) && b > 0.0f && std::isinf(c) && flags ? 0 : 1;
  }));
}

TEST(FpTrapScopeBounds, AfterTheScopeTrapsAreOffAgain) {
  check_clean(in_child([] {
    { const FpTrapScope traps(true); }
    volatile float a = invalid_op(), b = div_op(), c = overflow_op();
    return std::isnan(a) && std::isinf(b) && std::isinf(c) && fegetexcept() == 0 ? 0 : 1;
  }));
}

TEST(FpTrapScopeBounds, ADisabledScopeDoesNotTrap) {
  check_clean(in_child([] {
    const FpTrapScope traps(false);
    return std::isnan(invalid_op()) && std::isinf(div_op()) && std::isinf(overflow_op()) ? 0 : 1;
  }));
}

TEST(FpTrapScopeBounds, SilWorkInsideAFirmwareFrameIsNotTrappedButTheFrameIsAgain) {
  const Child c = in_child([] {
    set_inside_firmware_frame(true);
    const FpTrapScope traps(true);
    {
      const SilWorkInsideFirmwareFrame sil_side;  // the log sink's scope
      const double sentinel = 1e300 * 1e300;      // the SIL may make an inf
      if (!std::isinf(sentinel) || fegetexcept() != 0) return 1;
    }
    std::fprintf(stderr, "sil side ok\n");
    g_sink = invalid_op();  // back in the firmware: traps again
    return 0;
  });
  check_trapped(c, "invalid operation");
  CHECK_TEXT(has(c.err, "sil side ok"), c.err.c_str());
}

TEST(FpTrapScopeBounds, FlagsLeftBySilCodeDoNotFireOnEntry) {
  check_clean(in_child([] {
    // x87 (long double) keeps a pending exception that an unmasked x87 op would deliver late;
    // SSE sets only the sticky flag. Entering the scope clears both.
    volatile long double lz = 0.0L;
    volatile long double lq = lz / lz;
    (void)lq;
    g_sink = invalid_op();
    const FpTrapScope traps(true);
    volatile long double one = 1.0L;
    volatile long double sum = one + one;  // a valid x87 operation
    g_sink = g_one + g_one;                // a valid SSE operation
    return sum == 2.0L && fetestexcept(FE_INVALID) == 0 ? 0 : 1;
  }));
}

TEST(FpTrapScopeBounds, TheDefaultIsOnInDebugBuildsOnly) {
  CHECK_EQUAL(std::string(RDV_TEST_BUILD_TYPE) == "Debug", fp_traps_default());
  CHECK_EQUAL(fp_traps_default(), RunOptions{}.fp_traps);
}

// ---- whole missions with traps armed in the firmware's init and every frame ---------------------

namespace {

// Runs the mission with traps in a child; the child reports outcome, frames and armed scopes.
void mission_with_traps(const Scenario& s, const std::string& expect_outcome) {
  const Child c = in_child([&s] {
    RunOptions o;
    o.quiet = true;
    o.fp_traps = true;
    std::string err;
    const std::uint64_t armed0 = fp_trap_scopes_armed();
    const RunSummary r = run_mission(s, o, err);
    const std::uint64_t frames = static_cast<std::uint64_t>(std::llround(r.sim_time_s * 20.0));  // 50 ms frames
    std::fprintf(stderr, "outcome=%s frames=%llu armed=%llu collisions=%d %s\n", r.outcome.c_str(),
                 static_cast<unsigned long long>(frames),
                 static_cast<unsigned long long>(fp_trap_scopes_armed() - armed0), r.collisions, err.c_str());
    return 0;
  });
  std::printf("\n  %s/%s: %s", s.name.c_str(), s.algorithm.c_str(), c.err.c_str());
  check_clean(c);  // a trap would exit 70 with the operation's address and simulated time
  unsigned long long frames = 0, armed = 0;
  int collisions = -1;
  char outcome[32] = "";
  const char* line = std::strstr(c.err.c_str(), "outcome=");
  CHECK_TEXT(line != nullptr, c.err.c_str());
  CHECK_TEXT(std::sscanf(line, "outcome=%31s frames=%llu armed=%llu collisions=%d", outcome, &frames, &armed,
                         &collisions) == 4,
             c.err.c_str());
  CHECK_TEXT(expect_outcome == outcome, c.err.c_str());
  CHECK(frames > 1000);
  if (fp_traps_supported()) CHECK_EQUAL(frames + 1, armed);  // the init and every frame
  LONGS_EQUAL(0, collisions);
}

}  // namespace

TEST_GROUP_BASE(FpTrapTinyMission, SilGroup){};

TEST(FpTrapTinyMission, EveryOptimizerCompletesWithTrapsOn) {
  for (const char* algo : {"pso", "bbo", "de", "fa"}) {
    Scenario s = rdv::test::load_or_fail("tests/sil_campaign/tiny.json");
    CHECK_TRUE(set_algorithm(s, algo));
    mission_with_traps(s, "met");
  }
}

TEST_GROUP_BASE(FpTrapCoastalMission, SilGroup){};

TEST(FpTrapCoastalMission, SmokeScenario4CompletesWithTrapsOn) {
  mission_with_traps(rdv::test::load_or_fail("scenarios/scenario4.json"), "met");
}
