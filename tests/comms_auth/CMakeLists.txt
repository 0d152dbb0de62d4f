# Message authentication (issue 7): SipHash-2-4 against the reference vectors, the authenticated
# link (forged / replayed / old frames rejected and counted, corruption counted as CRC), and the
# link's non-volatile record across restarts. Firmware-only: also runs under qemu.
rdv_add_cpputest(test_comms_siphash SOURCES test_comms_siphash.cpp LIBS rdv_fw_comms LABELS comms)
rdv_add_cpputest(test_comms_auth_link SOURCES test_comms_auth_link.cpp LIBS rdv_fw_comms LABELS comms)

# Host only: SipHash-2-4 against an independent implementation, libsodium's
# crypto_shorthash_siphash24 (Debian libsodium-dev, scripts/packages.d/security.list).
if(NOT CMAKE_CROSSCOMPILING)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(SODIUM QUIET IMPORTED_TARGET libsodium)
  endif()
  if(SODIUM_FOUND)
    rdv_add_cpputest(test_comms_siphash_sodium SOURCES test_comms_siphash_sodium.cpp
                     LIBS rdv_fw_comms PkgConfig::SODIUM LABELS comms)
  else()
    message(STATUS "libsodium not found: test_comms_siphash_sodium skipped")
  endif()
endif()
