#pragma once
// Claim 3 over the seeds of a stage: the sweep's summary numbers of every
// seed's policy, with their mean and spread (sample standard deviation).
#include <filesystem>
#include <string>
#include <vector>

#include "latent/latent_sweep.h"

namespace hrlq::latent {

// The policies of a stage's runs: DIR/seed<k>/policy.json, or, when DIR holds
// one setting folder (as hrl batch writes stage/setting/seed<k>), inside it.
// Sorted by seed. Throws InputError naming DIR when there is none.
std::vector<std::filesystem::path> StagePolicies(const std::filesystem::path& dir);

struct SeedSummary {
  std::string seed;  // "seed3"
  SweepSummary summary;
};

// stage_summary.csv: set, statistic (mean|std|n), then the SweepSummary
// columns; and the same for reading.
std::string StageSummaryCsv(const std::vector<SeedSummary>& seeds);
std::string StageSummaryText(const std::vector<SeedSummary>& seeds);

}  // namespace hrlq::latent
