# sil/campaign: Monte Carlo campaigns (forked workers, shards, Slurm arrays) and their merge;
# wired into rdv-sim as `campaign` and `merge` (docs/campaigns.md).
find_package(nlohmann_json CONFIG REQUIRED)
add_library(rdv_sil_campaign STATIC campaign/campaign.cpp campaign/merge.cpp)
target_include_directories(rdv_sil_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rdv_sil_campaign PUBLIC rdv_sil_run rdv_sil_maps rdv_sil_plot nlohmann_json::nlohmann_json
  PRIVATE rdv_sil_common)
target_compile_options(rdv_sil_campaign PRIVATE -Wall -Wextra)
target_sources(rdv-sim PRIVATE campaign/campaign_main.cpp)
target_link_libraries(rdv-sim PRIVATE rdv_sil_campaign)
