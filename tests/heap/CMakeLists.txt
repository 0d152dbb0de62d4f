# The proof of no heap on the host: zero allocations after firmware init across many frames.
# rdv_test_alloc_counter (an object library: its malloc interposition must always be linked) is
# shared by every suite that proves a component heap-free.
add_library(rdv_test_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(rdv_test_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR})
rdv_add_cpputest(test_no_heap SOURCES test_no_heap.cpp LIBS rdv_test_alloc_counter LABELS heap)
# Four whole missions (one per optimizer): `slow` as well, so host-asan skips it (982 s under ASan
# on a loaded 2-core clone); host and aarch64 (qemu, ~70 s) run it.
rdv_add_cpputest(test_no_heap_app SOURCES test_no_heap_app.cpp LIBS rdv_fw_app rdv_test_alloc_counter LABELS heap slow)
