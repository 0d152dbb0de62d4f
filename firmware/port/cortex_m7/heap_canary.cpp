// A deliberately bad translation unit: it allocates. Linked into the canary image only, to prove
// that the heap check of the link-check image fails and names the symbol.
#include <cstdint>

volatile std::uintptr_t g_canary_sink = 0;

void heap_canary_allocate() {
  int* p = new int(42);
  g_canary_sink = reinterpret_cast<std::uintptr_t>(p);
}
