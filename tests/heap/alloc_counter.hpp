// tests/heap/alloc_counter.hpp — counts every heap allocation in the process while armed.
// Without sanitizers it interposes malloc/calloc/realloc/aligned allocators (operator new and
// CppUTest's leak detector both end in malloc); under ASan it uses the sanitizer's allocation
// hooks, since ASan owns malloc there.
#pragma once
#include <cstddef>

namespace rdv::test {
void alloc_counter_arm();
void alloc_counter_disarm();
std::size_t alloc_count();
// Arm/disarm without resetting the count: for counting across many separate windows.
void alloc_counter_resume();
void alloc_counter_pause();
}  // namespace rdv::test
