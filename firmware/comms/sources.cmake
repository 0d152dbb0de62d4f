# firmware/comms: mission messages, the 32-byte frame codec (CRC-16, bit packing), the link
# layer (retries, acks, duplicate and stale suppression). See docs/mission-messages.md.
rdv_firmware_component(comms
  SOURCES comms/crc16.cpp comms/frame_codec.cpp comms/link.cpp
  DEPENDS rdv_fw_core)
