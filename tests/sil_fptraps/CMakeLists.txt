# SIL floating-point traps (issue 7 item 4, sil/run/fp_traps.hpp): death tests of the SIGFPE
# handler in forked children, the scope's bounds, and whole missions run with traps on. Host only.
# Label `sil fptraps`; the coastal scenario-4 mission is also `slow` (host-asan skips it, the tiny
# open-water mission still runs there).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_fp_traps SOURCES test_fp_traps.cpp LIBS rdv_sil_run LABELS sil fptraps)
  target_compile_definitions(test_fp_traps PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RDV_TEST_BUILD_TYPE="$<CONFIG>")
  set_tests_properties(test_fp_traps.FpTrapCoastalMission PROPERTIES LABELS "sil;fptraps;slow")
endif()
