# Campaigns (sil/campaign): bookkeeping unit tests, a small local campaign checked against its
# 3-shard twin byte for byte, and the real Slurm test (a single-node Slurm on localhost).
# Host only (sil/ is not built for cross targets).
if(RDV_BUILD_SIL)
  rdv_add_cpputest(test_sil_campaign SOURCES test_sil_campaign.cpp LIBS rdv_sil_campaign LABELS sil campaign)
  target_compile_definitions(test_sil_campaign PRIVATE RDV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}")

  # (a) 1 scenario x 2 algorithms x 3 runs with --jobs 2, merged; (b) the same as 3 shards (and as
  # a fake Slurm array starting at 0), merged: aggregates and summaries equal byte for byte.
  add_test(NAME sil_campaign.local_and_shards
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.sh $<TARGET_FILE:rdv-sim>
            ${CMAKE_CURRENT_SOURCE_DIR}/tiny.json ${CMAKE_CURRENT_BINARY_DIR}/local)
  set_tests_properties(sil_campaign.local_and_shards PROPERTIES LABELS "sil;campaign" TIMEOUT 300)

  # (c) the same campaign as a real Slurm job array (sbatch --array=1-3) and a merge job
  # (--dependency=afterok), compared with the local run. Starts munged, slurmctld and slurmd on
  # localhost in a temporary directory and stops them on exit. Needs root (installs slurm-wlm and
  # munge when missing); exits 77 (skipped) when not root.
  add_test(NAME sil_campaign.slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:rdv-sim>
            ${CMAKE_CURRENT_SOURCE_DIR}/tiny.json ${CMAKE_CURRENT_BINARY_DIR}/slurm)
  set_tests_properties(sil_campaign.slurm PROPERTIES LABELS "sil;campaign;slurm" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
