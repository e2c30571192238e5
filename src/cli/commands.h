#pragma once
// Registration of hrl's subcommands. Each subcommand file (cmd_<name>.cc)
// defines one Register<Name>(CLI::App&) that adds its subcommand and attaches
// its action with AddRunner; main() runs the selected one.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "learn/executor.h"

namespace hrlq {
class HierarchicalPolicy;
struct RolloutResult;
struct SimOptions;
}  // namespace hrlq

namespace hrlq::cli {

// MPI for the commands that train: initialised only when the program was
// started by an MPI launcher (mpirun sets OMPI_COMM_WORLD_SIZE, PMI_SIZE or
// PMIX_RANK), so that a plain `hrl train` neither pays MPI's start-up nor
// depends on its network setup. Null otherwise.
std::unique_ptr<MpiSession> MpiIfLaunched();

using Runner = std::function<int()>;

// Adds a subcommand's runner; called by Register* functions.
void AddRunner(CLI::App* sub, Runner run);

void RegisterSim(CLI::App& app);
void RegisterPath(CLI::App& app);
void RegisterPolicy(CLI::App& app);
void RegisterEval(CLI::App& app);
void RegisterTrain(CLI::App& app);
void RegisterBatch(CLI::App& app);

// Subcommands from outside src/ (the analysis tools) register themselves
// without src/ knowing them: a file linked into the hrl executable defines
//   static const hrlq::cli::CommandRegistrar kReg{"latent", &RegisterLatent};
// and RegisterAll adds them after the engine's own, in name order (static
// initialisation order across files is unspecified; help output must not be).
struct CommandRegistrar {
  CommandRegistrar(const char* name, void (*register_fn)(CLI::App&));
};

// Extra outputs of `hrl eval` in formats src/ does not know (e.g. the robot's
// protobuf log, written by analysis/logs). Each registers a flag taking a file
// name; when the flag is given, `hrl eval` records the first episode's
// trajectory and hands it to `write` (which writes atomically, or throws).
struct EpisodeOutput {
  const RolloutResult& result;
  const HierarchicalPolicy& policy;
  const SimOptions& sim;
};
using EpisodeWriterFn = void (*)(const EpisodeOutput& episode, const std::string& path);
struct EpisodeWriterRegistrar {
  EpisodeWriterRegistrar(const char* flag, const char* help, EpisodeWriterFn write);
};
struct EpisodeWriter {
  std::string flag, help;
  EpisodeWriterFn write;
};
// The registered writers, in flag order.
std::vector<EpisodeWriter> EpisodeWriters();

void RegisterAll(CLI::App& app);
int RunSelected(CLI::App& app);

}  // namespace hrlq::cli
