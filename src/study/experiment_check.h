#pragma once
// The last check of an experiment file (study/experiment.cc's ParseExperiment):
// every config any stage could run, for every setting its dependencies could
// select, is built and validated; a reused low level must fit the stage's
// policies; every run's dependency run exists; selection has evaluations;
// the path and policy files the runs read exist and parse.
#include <yaml-cpp/yaml.h>

#include <vector>

#include "study/experiment.h"

namespace hrlq {

// "stages[2]": a stage's entry in messages.
std::string StageField(const ExperimentStage& stage);

// `stage_nodes` are the stages' entries and `defaults` the defaults section
// of the file, for the lines of messages. Throws InputError for the first
// problem.
void CheckStageRuns(const Experiment& e, const std::vector<YAML::Node>& stage_nodes, const YAML::Node& defaults);

}  // namespace hrlq
