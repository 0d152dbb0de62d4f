# The proof of no heap on the host: zero allocations after firmware init across many frames.
rdv_add_cpputest(test_no_heap SOURCES test_no_heap.cpp alloc_counter.cpp LABELS heap)
