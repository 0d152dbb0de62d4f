# firmware/comms: mission messages, the 32-byte frame codec (CRC-16, bit packing), the link
# layer (retries, acks, duplicate and stale suppression), and the frame MAC (SipHash-2-4) with
# the link's non-volatile counter/window record. See docs/mission-messages.md, docs/security.md.
rdv_firmware_component(comms
  SOURCES comms/crc16.cpp comms/frame_codec.cpp comms/link.cpp comms/siphash.cpp
          comms/authenticator.cpp
  DEPENDS rdv_fw_core)
