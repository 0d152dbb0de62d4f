# firmware/core: containers, status codes, RNG, fmath, Eigen aliases, capacities (header-only;
# core_check.cpp compiles each header alone under the firmware warnings).
rdv_firmware_component(core SOURCES core/core_check.cpp)
