#include "cli/commands.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <utility>

#include "cli/flag_checks.h"
#include "core/error.h"

namespace hrlq::cli {
namespace {
std::vector<std::pair<CLI::App*, Runner>>& Table() {
  static std::vector<std::pair<CLI::App*, Runner>> t;
  return t;
}
using Extension = std::pair<std::string, void (*)(CLI::App&)>;
std::vector<Extension>& Extensions() {
  static std::vector<Extension> e;
  return e;
}
std::vector<EpisodeWriter>& Writers() {
  static std::vector<EpisodeWriter> w;
  return w;
}
}  // namespace

EpisodeWriterRegistrar::EpisodeWriterRegistrar(const char* flag, const char* help, EpisodeWriterFn write) {
  Writers().push_back({flag, help, write});
}

std::vector<EpisodeWriter> EpisodeWriters() {
  auto w = Writers();
  std::sort(w.begin(), w.end(), [](const EpisodeWriter& a, const EpisodeWriter& b) { return a.flag < b.flag; });
  return w;
}

CommandRegistrar::CommandRegistrar(const char* name, void (*register_fn)(CLI::App&)) {
  Extensions().emplace_back(name, register_fn);
}

std::unique_ptr<MpiSession> MpiIfLaunched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return std::make_unique<MpiSession>(nullptr, nullptr);
  return nullptr;
}

void AddRunner(CLI::App* sub, Runner run) { Table().emplace_back(sub, std::move(run)); }

void RegisterAll(CLI::App& app) {
  RegisterSim(app);
  RegisterPath(app);
  RegisterPolicy(app);
  RegisterEval(app);
  RegisterTrain(app);
  RegisterBatch(app);
  auto extensions = Extensions();
  std::sort(extensions.begin(), extensions.end(),
            [](const Extension& a, const Extension& b) { return a.first < b.first; });
  for (const auto& [name, register_fn] : extensions) register_fn(app);
  AttachOutputPathChecks(app);
  const std::string unchecked = FloatFlagWithoutCheck(app);
  HRLQ_CHECK(unchecked.empty(), unchecked + " takes a float without the shared checks (cli/flag_checks.h)");
}

int RunSelected(CLI::App& /*app*/) {
  for (auto& [sub, run] : Table()) {
    if (sub->parsed()) {
      // Nested subcommands (e.g. "path check") register the innermost app.
      return run();
    }
  }
  return 0;
}

}  // namespace hrlq::cli
