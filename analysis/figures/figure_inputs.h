#pragma once
// What the figure commands read, resolved and validated before anything is
// drawn: a trajectory from a CSV, a run folder (its eval_trajectory.csv) or a
// policy run on a path from its seed.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "control/rollout.h"
#include "task/path.h"

namespace hrlq::figures {

struct LabelledTrajectory {
  std::string label;  // for legends: the run folder's seed<k>, or the file's stem
  std::string source;
  TrajectoryCsv trajectory;
};

// `item` is a trajectory CSV, a run folder holding eval_trajectory.csv, or a
// policy file (.json) run once on `path` with sensor-noise seed `seed` (the
// default simulation). Throws InputError naming the item and what is missing.
LabelledTrajectory LoadTrajectoryItem(const std::string& item, const std::shared_ptr<const Path>& path, uint64_t seed);

// A legend label for a file: the run folder's name for a run folder's files
// (".../seed3/eval_trajectory.csv" -> "seed3"), otherwise the file's stem.
std::string LabelFor(const std::filesystem::path& file);

// Default labels that read alike (two run folders' "seed1") made unique: each
// of those gets the folders above it until they differ ("a/seed1", "b/seed1").
void MakeLabelsUnique(const std::vector<LabelledTrajectory*>& items);

}  // namespace hrlq::figures
