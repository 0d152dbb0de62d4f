// sil/campaign/campaign_main.hpp — registers `rdv-sim campaign` and `rdv-sim merge` on the CLI.
// Owns only argument parsing; the work is in campaign.hpp and merge.hpp.
#pragma once
#include <CLI/CLI.hpp>

#include "sil/campaign/campaign.hpp"
#include "sil/campaign/merge.hpp"

namespace rdv::sil::campaign {

class CampaignCommands {
 public:
  void add(CLI::App& app);
  bool parsed() const;
  int run();  // the exit code of the parsed subcommand

 private:
  CampaignOptions campaign_;
  std::string scenarios_ = "1,2,3,4", algos_ = "pso,bbo,de,fa";
  bool no_progress_ = false, no_merge_ = false;
  MergeOptions merge_;
  CLI::App* campaign_cmd_ = nullptr;
  CLI::App* merge_cmd_ = nullptr;
};

}  // namespace rdv::sil::campaign
