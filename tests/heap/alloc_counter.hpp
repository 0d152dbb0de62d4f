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
}  // namespace rdv::test
