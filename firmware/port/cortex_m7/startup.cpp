// port/cortex_m7/startup.cpp — reset handler and C++ runtime stubs for the bare-metal image.
// Owns: copying .data, zeroing .bss, enabling the FPU, running static constructors, and the
// runtime hooks that would otherwise drag newlib's heap-using code into the link (assert,
// atexit, pure virtual). Never: returns from main, calls printf, or uses the heap.
#include <cstddef>
#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int rdv_vehicle_main();  // the image's entry point (ISO C++ forbids calling main)
[[noreturn]] void Reset_Handler();
[[noreturn]] void Default_Handler();
}

// Weak: an image that can report a fault (the QEMU plan check) defines its own.
extern "C" [[noreturn]] __attribute__((weak)) void Default_Handler() {
  for (;;) {}
}

extern "C" [[noreturn]] void Reset_Handler() {
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0u;
  // CPACR: full access to CP10/CP11 (the FPU) before any floating-point instruction runs.
  volatile std::uint32_t* const cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);
  __asm volatile("dsb\n isb" ::: "memory");
  const std::ptrdiff_t n = __init_array_end - __init_array_start;
  for (std::ptrdiff_t i = 0; i < n; ++i) __init_array_start[i]();
  rdv_vehicle_main();
  Default_Handler();
}

// Vector table: initial stack pointer, then reset; every other exception parks the core.
using Vector = void (*)();
extern "C" __attribute__((section(".isr_vector"), used))
const Vector g_vectors[16] = {reinterpret_cast<Vector>(&_estack),
                              Reset_Handler,
                              Default_Handler,
                              Default_Handler,
                              Default_Handler,
                              Default_Handler,
                              Default_Handler,
                              nullptr,
                              nullptr,
                              nullptr,
                              nullptr,
                              Default_Handler,
                              Default_Handler,
                              nullptr,
                              Default_Handler,
                              Default_Handler};

// Runtime hooks. newlib's versions print (stdio allocates) or register exit handlers
// (atexit may allocate); a vehicle computer never exits, so these park the core or do nothing.
extern "C" {
void* __dso_handle = nullptr;
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }
int atexit(void (*)()) { return 0; }
[[noreturn]] void __cxa_pure_virtual() { Default_Handler(); }
[[noreturn]] void __assert_func(const char*, int, const char*, const char*) { Default_Handler(); }
[[noreturn]] void abort() { Default_Handler(); }
}
