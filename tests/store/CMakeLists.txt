# The persistent record store (firmware/store): format, CRC, the choice of slot, and power loss
# with a write cut at every byte of the erase and the program (also the shared sweep of
# firmware/port/store_check, which the Cortex-M7 image runs under QEMU). Firmware-only: also runs
# under qemu-aarch64.
rdv_add_cpputest(test_record_store SOURCES test_record_store.cpp LIBS rdv_fw_store rdv_store_check_lib LABELS store)
