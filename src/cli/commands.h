#pragma once
// Registration of hrl's subcommands. Each subcommand file (cmd_<name>.cc)
// defines one Register<Name>(CLI::App&) that adds its subcommand and attaches
// its action with AddRunner; main() runs the selected one.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <vector>

#include "learn/executor.h"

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

void RegisterAll(CLI::App& app);
int RunSelected(CLI::App& app);

}  // namespace hrlq::cli
