# The mission report (sil/report): the extra run logs against independent references, the page's
# markup, and the page rendered in headless Chromium without network (Debian's chromium,
# scripts/packages.d/report.list). Host only (sil/ is not built for cross targets).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_sil_report SOURCES test_sil_report.cpp
    LIBS rdv_sil_report rdv_sil_run rdv_sil_maps rdv_sil_ocean_currents LABELS sil report)
  target_compile_definitions(test_sil_report PRIVATE RDV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  # ReportRun runs the mission once for the other groups (a few seconds; minutes under ASan on a
  # loaded machine); each Chromium launch is bounded by `timeout 120`.
  set_tests_properties(test_sil_report.ReportRun PROPERTIES FIXTURES_SETUP sil_report_run TIMEOUT 1800)
  set_tests_properties(test_sil_report.ReportLogs test_sil_report.ReportHtml test_sil_report.ReportChromium
    PROPERTIES FIXTURES_REQUIRED sil_report_run TIMEOUT 300)
  # `slow` too: under ASan the mission alone takes minutes of CPU (1258 s on a loaded 2-core CI
  # clone), so host-asan skips the report; the host preset runs all four groups.
  set_tests_properties(test_sil_report.ReportRun test_sil_report.ReportLogs test_sil_report.ReportHtml
    test_sil_report.ReportChromium PROPERTIES LABELS "sil;report;slow")
endif()
