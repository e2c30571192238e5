#pragma once
// Learning curves straight from run folders (`hrl train`'s, or single runs of
// an `hrl batch` experiment): what `hrl figure curves --run` and `hrl compare`
// read when there is no experiment's curves_<path>.csv. Each folder's
// config.yaml says the method, the path (the panel, and the goal line) and the
// seed; its progress.csv is the curve. Folders given one label are seeds of
// one series (mean and standard error over them, by the aggregation of
// `hrl batch`, study/aggregate.h); a folder without a label is a series of
// its own, labelled with its run name, made unique where two would read alike.
#include <filesystem>
#include <string>
#include <vector>

#include "figures/learning_curves.h"
#include "learn/run_folder.h"
#include "study/aggregate.h"

namespace hrlq::figures {

// One series: the runs given one label.
struct RunSeries {
  StageRuns runs;         // stage = the label; group = the path's name (or the task)
  std::string path_file;  // the path file the runs' config records ("" for a task without a path)
  std::vector<std::filesystem::path> dirs;
};

// Run folders are found by learn/run_folder.h's IsRunFolder and RunFoldersIn.
using hrlq::IsRunFolder;
using hrlq::RunFoldersIn;

// Reads `dirs` (labels: none, or one per folder). Throws InputError naming
// the folder: not a run folder, an unreadable config or progress.csv, runs of
// one label on different paths or methods, or seeds repeated in a label.
std::vector<RunSeries> LoadRunSeries(const std::vector<std::filesystem::path>& dirs,
                                     const std::vector<std::string>& labels);

// The series of one group (path) as curves, as hrl batch's curves_<path>.csv
// would hold them.
std::vector<CurveSeries> CurvesOf(const std::vector<RunSeries>& series, const std::string& group);

}  // namespace hrlq::figures
