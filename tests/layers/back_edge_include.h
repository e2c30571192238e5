#pragma once
// Fixture of the layers_catch_include_back_edge test (never compiled): a
// control header reaching up into learn.
#include <vector>

#include "control/pmtg.h"
#include "learn/problem.h"
