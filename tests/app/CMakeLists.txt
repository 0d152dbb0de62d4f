# docs/app.md against the code (host only): app_doc prints the task table from VehicleApp::task(i)
# and the data-flow diagram from firmware/app/vehicle_app.{hpp,cpp}, and checks the document's
# generated blocks; check_fires.cmake proves the check fails on a changed row or edge.
if(RDV_BUILD_SIL)
  add_executable(app_doc app_doc.cpp)
  target_link_libraries(app_doc PRIVATE rdv_fw_app)
  add_test(NAME app.doc_matches_code
    COMMAND app_doc check ${PROJECT_SOURCE_DIR}/docs/app.md ${PROJECT_SOURCE_DIR}/firmware/app)
  add_test(NAME app.doc_check_fires
    COMMAND ${CMAKE_COMMAND} -DAPP_DOC=$<TARGET_FILE:app_doc> -DROOT=${PROJECT_SOURCE_DIR}
            -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fires.cmake)
  set_tests_properties(app.doc_matches_code app.doc_check_fires PROPERTIES LABELS app)
endif()

# The app's navigation sanity check on minimal HAL fakes (every preset: firmware only, fast).
rdv_add_cpputest(test_app_navigation SOURCES test_app_navigation.cpp LIBS rdv_fw_app LABELS app)
