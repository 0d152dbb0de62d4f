// tests/support/sil_group.hpp — the CppUTest group base of the tests that run host-side SIL
// code: that code keeps function-local statics (allocated on first use: nlohmann's empty object,
// cached runs, std::function and strings in a forking parent), which CppUTest's leak check would
// blame on the first test to reach them. Leaks are LeakSanitizer's job (the host-asan preset).
// Include it where CppUTest's headers go: after the standard and project headers.
#pragma once
#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>  // after TestHarness.h, which it needs

namespace rdv::test {

struct SilGroup : public Utest {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

}  // namespace rdv::test
