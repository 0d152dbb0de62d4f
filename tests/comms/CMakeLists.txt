# Comms: frame codec (CRC, bit packing, quantisation, rejection of malformed frames) and link
# (retries, acks, duplicates, stale frames, busy modem). Firmware-only: also runs under qemu.
rdv_add_cpputest(test_comms_codec SOURCES test_comms_codec.cpp LIBS rdv_fw_comms LABELS comms)
rdv_add_cpputest(test_comms_link SOURCES test_comms_link.cpp LIBS rdv_fw_comms LABELS comms)
