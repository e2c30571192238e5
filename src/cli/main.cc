// hrl: the suite's single command-line program. Subcommands are thin: parse
// flags, build options, call the library, report. Each lives in its own file
// and registers itself in commands.h.
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "core/error.h"
#include "hrlq/version.h"

namespace {
// CLI11 reports an unknown subcommand as "A subcommand is required": name it
// and list the known ones instead. Walks the leading words of argv down the
// subcommand tree.
bool UnknownSubcommand(CLI::App& app, int argc, char** argv) {
  CLI::App* cur = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return false;
    const auto subs = cur->get_subcommands([](CLI::App*) { return true; });
    if (subs.empty()) return false;
    CLI::App* next = nullptr;
    std::string known;
    for (CLI::App* s : subs) {
      if (s->check_name(word)) next = s;
      known += (known.empty() ? "" : ", ") + s->get_name();
    }
    if (next) {
      cur = next;
      continue;
    }
    if (cur->get_require_subcommand_min() == 0) return false;
    const std::string where = cur == &app ? "hrl" : "hrl " + cur->get_name();
    std::fprintf(stderr, "hrl: error: unknown subcommand '%s' of %s (known: %s; see --help)\n", word.c_str(),
                 where.c_str(), known.c_str());
    return true;
  }
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  // The library's warnings go to stderr, like errors, so that stdout stays
  // the command's report.
  spdlog::set_default_logger(spdlog::stderr_logger_mt("hrl"));
  spdlog::set_pattern("hrl: %l: %v");
  CLI::App app{"hrl: hierarchical RL for quadruped locomotion (Minitaur, PMTG, ARS)"};
  app.set_version_flag("--version", std::string(hrlq::kVersion) + " (" + hrlq::kGitDescribe + ")");
  app.require_subcommand(1);
  hrlq::cli::RegisterAll(app);
  if (UnknownSubcommand(app, argc, argv)) return hrlq::kExitInputError;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other input error.
    std::fprintf(stderr, "hrl: error: %s (see --help)\n", e.what());
    return hrlq::kExitInputError;
  }
  try {
    return hrlq::cli::RunSelected(app);
  } catch (const hrlq::InputError& e) {
    std::fprintf(stderr, "hrl: error: %s\n", e.what());
    return hrlq::kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrl: error: %s\n", e.what());
    return 1;
  }
}
