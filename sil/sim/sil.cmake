# ==== sim (owner: SIL vehicles + sensors engineer) ==============================================
# Truth vehicles (follower Eq. 3 + autopilot, leader pattern), simulated sonar / HADCP /
# navigation, the acoustic modem channel and the hal/ backends the SIL runs the firmware on (the
# simulated clock and a console log sink among them).
# Paths are relative to sil/. Truth ocean comes in through callbacks (sil/sim/truth.hpp).
add_library(rdv_sil_sim STATIC
  sim/vehicles.cpp
  sim/sensors.cpp
  sim/modem_channel.cpp
  sim/sil_hal.cpp
  sim/faults.cpp
  sim/sim_clock.cpp
  sim/console_log.cpp)
target_include_directories(rdv_sil_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_sim PUBLIC rdv_firmware rdv::eigen)
target_compile_options(rdv_sil_sim PRIVATE -Wall -Wextra -Wshadow)

# rdv-modemplot --out docs/img/modem_channel.svg: delivery probability vs range per frame size.
add_executable(rdv-modemplot sim/modem_plot_main.cpp)
target_link_libraries(rdv-modemplot PRIVATE rdv_sil_sim rdv_sil_plot CLI11::CLI11)
target_compile_options(rdv-modemplot PRIVATE -Wall -Wextra)
# ==== end sim ===================================================================================
