# SIL truth vehicles, simulated sensors, the acoustic modem channel and the hal/ backends.
# Host only (sil/ is not built for cross targets).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_sil_vehicles SOURCES test_sil_vehicles.cpp LIBS rdv_sil_sim LABELS sil sim)
  rdv_add_cpputest(test_sil_sensors SOURCES test_sil_sensors.cpp LIBS rdv_sil_sim LABELS sil sim determinism)
  rdv_add_cpputest(test_sil_modem SOURCES test_sil_modem.cpp LIBS rdv_sil_sim LABELS sil sim determinism)
  rdv_add_cpputest(test_sil_hal SOURCES test_sil_hal.cpp LIBS rdv_sil_sim LABELS sil sim)
  rdv_add_cpputest(test_sil_clock SOURCES test_sil_clock.cpp LIBS rdv_sil_sim LABELS sil sim)
  target_compile_definitions(test_sil_hal PRIVATE RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  # The firmware-facing hal/ calls into the backends allocate nothing (the counter of tests/heap).
  rdv_add_cpputest(test_sil_hal_noheap SOURCES test_sil_hal_noheap.cpp
                   LIBS rdv_sil_sim rdv_test_alloc_counter LABELS sil sim heap)
endif()
