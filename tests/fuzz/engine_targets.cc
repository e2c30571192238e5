// Fuzz targets of the engine's parsers (see fuzz_targets.h).
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "control/policy_io.h"
#include "control/rollout.h"
#include "core/error.h"
#include "fuzz_targets.h"
#include "io/sim_config.h"
#include "learn/training_run.h"
#include "sim/motor_commands.h"
#include "study/experiment.h"
#include "task/path_io.h"

namespace hrlq::fuzz {
namespace {

// Both policy readers: the whole policy, and the low level for a transfer
// (which reads only part of the file, so it has paths of its own).
void Policy(const std::string& in) {
  try {
    ParsePolicy(in, "fuzz_policy.json");
  } catch (const InputError&) {
  }
  ParseLowLevel(in, "fuzz_policy.json");
}

}  // namespace

std::string ScratchFile(const std::string& name, const std::string& input) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("hrlq_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << input;
  return p.string();
}

const std::vector<FuzzTarget>& EngineFuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"path", [](const std::string& in) { ParsePathYaml(in, "fuzz_path.yaml"); }},
      {"experiment", [](const std::string& in) { ParseExperiment(in, "fuzz_experiment.yaml"); }},
      // What `hrl train CONFIG` reads: the file, its name checked.
      {"training_config", [](const std::string& in) { LoadStandaloneTrainingConfig(ScratchFile("config.yaml", in)); }},
      {"sim_config", [](const std::string& in) { LoadSimOptions(ScratchFile("sim.yaml", in)); }},
      {"policy", Policy},
      {"motor_commands", [](const std::string& in) { ParseMotorCommands(in, "fuzz_commands.csv"); }},
      {"trajectory", [](const std::string& in) { ParseTrajectoryCsv(in, "fuzz_trajectory.csv"); }},
  };
  return targets;
}

const FuzzTarget* FindFuzzTarget(const std::string& name) {
  for (const auto* list : {&EngineFuzzTargets(), &LogFuzzTargets()})
    for (const FuzzTarget& t : *list)
      if (name == t.name) return &t;
  return nullptr;
}

}  // namespace hrlq::fuzz
