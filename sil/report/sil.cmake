# sil/report: the mission report (`rdv-sim report DIR`, `rdv-sim run --report`): one
# self-contained HTML page with static inline SVG figures, built from a run's log files.
# rdv_sil_report_logs: the runner's hooks that write the extra logs the report reads (linked by
# rdv_sil_run). rdv_sil_report: reads a run directory and writes report.html (of the firmware,
# only firmware/core/fmath.hpp's constants and the mission events' names from the header-only
# firmware/mission/event_names.hpp).
find_package(nlohmann_json CONFIG REQUIRED)
add_library(rdv_sil_report_logs STATIC report/run_logs.cpp)
target_include_directories(rdv_sil_report_logs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_report_logs PUBLIC rdv_sil_maps rdv_sil_ocean_currents rdv_firmware
  nlohmann_json::nlohmann_json PRIVATE rdv_sil_common)
target_compile_options(rdv_sil_report_logs PRIVATE -Wall -Wextra)

add_library(rdv_sil_report STATIC report/csv.cpp report/chart.cpp report/report.cpp report/report_main.cpp)
target_include_directories(rdv_sil_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_report PUBLIC nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE rdv_sil_common rdv_fw_core)
target_compile_options(rdv_sil_report PRIVATE -Wall -Wextra)
target_link_libraries(rdv-sim PRIVATE rdv_sil_report)
