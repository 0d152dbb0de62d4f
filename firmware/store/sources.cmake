# firmware/store: the non-volatile record store behind hal::MissionData::load/store on the
# vehicle images: two slots with a sequence number and a CRC-32, safe against a write cut at any
# byte (docs/vehicle.md "The persistent store").
rdv_firmware_component(store SOURCES store/record_store.cpp)
