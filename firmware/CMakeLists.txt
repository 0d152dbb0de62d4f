# firmware/: the vehicle software, heap-free and exception-free. One static library per concern
# (rdv_fw_<name>, declared in <folder>/sources.cmake with rdv_firmware_component), so a component
# builds and tests on its own; `rdv_firmware` is all of them together.
add_library(rdv_firmware INTERFACE)
add_library(rdv::firmware ALIAS rdv_firmware)

# rdv_firmware_component(<name> SOURCES <files relative to firmware/> [DEPENDS <rdv_fw_*>...])
function(rdv_firmware_component name)
  cmake_parse_arguments(C "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(rdv_fw_${name} STATIC ${C_SOURCES})
  target_include_directories(rdv_fw_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(rdv_fw_${name} PUBLIC rdv_hal rdv::eigen ${C_DEPENDS})
  target_compile_options(rdv_fw_${name} PRIVATE -fno-exceptions -fno-rtti)
  rdv_strict_warnings(rdv_fw_${name})
  target_link_libraries(rdv_firmware INTERFACE rdv_fw_${name})
endfunction()

foreach(_component core sched world plan comms mission app store wire)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_component}/sources.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${_component}/sources.cmake)
  endif()
endforeach()
