// tests/fuzz/asan_options.cpp — the ASan defaults every fuzz target is linked with (ASAN_OPTIONS
// in the environment still overrides each of them). Never turns a check off.
//
// quarantine_size_mb=16 (ASan's default is 256): a freed block stays poisoned until 16 MB more
// has been freed after it, so a use after free is still reported whenever it comes within the
// same input, and these targets keep no heap memory from one input to the next (the parsers
// are stateless; the firmware code allocates nothing). With 256 MB, every allocation of the
// JSON/PGM parsers landed on pages the allocator had given back, and the page faults and fill
// took about half of fuzz_scenario_parser's time (docs/reliability.md, "Long runs").
extern "C" const char* __asan_default_options() { return "quarantine_size_mb=16"; }
