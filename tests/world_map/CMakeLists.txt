# tests/world_map: the coast map (firmware/world/coast_map). The SIL's map tools that feed it
# (loader, k-means, rdv-maptool) are tested in tests/sil_maps.
rdv_add_cpputest(test_coast_map
  SOURCES test_coast_map.cpp
  LIBS rdv_fw_world_map rdv_test_alloc_counter
  LABELS world map)
