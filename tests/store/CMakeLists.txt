# The persistent record store (firmware/store): format, CRC, the choice of slot, and power loss
# with a write cut at every byte of the erase and the program. Firmware-only: also runs under qemu.
rdv_add_cpputest(test_record_store SOURCES test_record_store.cpp LIBS rdv_fw_store LABELS store)
