# Fault injection (sil/sim/faults.hpp; issue 7 part 3): decorators, the attacker against a real
# comms::Link, and the scenario's "faults" / "base" / --fault reading. Host only (sil/).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_sil_faults SOURCES test_faults.cpp LIBS rdv_sil_run LABELS sil faults)
  target_compile_definitions(test_sil_faults PRIVATE RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                                     RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
