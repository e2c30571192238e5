#pragma once
// Fixture of the layers_catch_study_back_edge test (never compiled): a learn
// header (one run) reaching up into study (many runs as an experiment).
#include "learn/training_run.h"
#include "study/batch.h"
