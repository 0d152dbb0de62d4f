# rdv-sim run --vehicle (docs/vehicle.md): the firmware in the vehicle program rdv-vehicle over
# the vehicle protocol gives the in-process run's output byte for byte, and every vehicle fault
# ends the run with vehicle_fault. test_wire_codec: the protocol's codec alone, every preset.
rdv_add_cpputest(test_wire_codec SOURCES test_wire_codec.cpp LIBS rdv_port_linux LABELS wire)
if(RDV_BUILD_SIL)
  set(_vt ${CMAKE_CURRENT_SOURCE_DIR}/vehicle_test.sh)
  add_test(NAME sil_vehicle.faults
    COMMAND bash ${_vt} faults $<TARGET_FILE:rdv-sim> $<TARGET_FILE:rdv-vehicle> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/tmp/faults)
  add_test(NAME sil_vehicle.same_output_host
    COMMAND bash ${_vt} same $<TARGET_FILE:rdv-sim> $<TARGET_FILE:rdv-vehicle> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/tmp/same_host scenarios/scenario1.json:de scenarios/scenario4.json:pso)
  set_tests_properties(sil_vehicle.faults sil_vehicle.same_output_host PROPERTIES LABELS "sil;vehicle" TIMEOUT 300)
  # The aarch64 build's rdv-vehicle under qemu: scenarios 1 and 4 with all four algorithms.
  # scripts/test.sh runs the aarch64 preset before this one, so the program exists; without it
  # the test fails saying how to build it (it is never skipped).
  set(_a64 ${PROJECT_SOURCE_DIR}/build/aarch64/firmware/port/linux/rdv-vehicle)
  set(_pairs "")
  foreach(_s 1 4)
    foreach(_a pso bbo de fa)
      list(APPEND _pairs scenarios/scenario${_s}.json:${_a})
    endforeach()
  endforeach()
  list(JOIN _pairs " " _pairs)
  add_test(NAME sil_vehicle.same_output_qemu_aarch64
    COMMAND bash -c "test -x '${_a64}' || { echo 'FAIL: ${_a64} is missing: build the aarch64 preset first (cmake --workflow --preset aarch64; scripts/test.sh runs it before the host preset)'; exit 1; }; exec bash '${_vt}' same '$<TARGET_FILE:rdv-sim>' 'qemu-aarch64 -L /usr/aarch64-linux-gnu ${_a64}' '${PROJECT_SOURCE_DIR}' '${CMAKE_CURRENT_BINARY_DIR}/tmp/same_qemu' ${_pairs}")
  set_tests_properties(sil_vehicle.same_output_qemu_aarch64 PROPERTIES LABELS "sil;vehicle;slow" TIMEOUT 1800)
endif()
