// hrl: the suite's single command-line program. Subcommands are thin: parse
// flags, build options, call the library, report. Each lives in its own file
// and registers itself in commands.h.
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include "cli/commands.h"
#include "core/atomic_file.h"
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

// A message as one printable line: a control character (a NUL or escape
// from a file, a newline) is shown as \xNN, never echoed to the terminal.
std::string Printable(const char* what) {
  std::string out;
  for (const char* c = what; *c; ++c) {
    const auto u = static_cast<unsigned char>(*c);
    if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", u);
      out += hex;
    } else {
      out += *c;
    }
  }
  return out;
}

// Every exception ends as one line and an exit status, never an abort:
// InputError (the user's input) and std::bad_alloc (more memory than this
// machine has: the input or a flag asks for too much) exit with status 2,
// anything else is an internal error (status 1).
int Report(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const hrlq::InputError& x) {
    std::fprintf(stderr, "hrl: error: %s\n", Printable(x.what()).c_str());
    return hrlq::kExitInputError;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hrl: error: out of memory (an input or a size flag asks for more than this machine has)\n");
    return hrlq::kExitInputError;
  } catch (const std::exception& x) {
    std::fprintf(stderr, "hrl: internal error: %s (please report it)\n", Printable(x.what()).c_str());
    return hrlq::kExitInternalError;
  } catch (...) {
    std::fprintf(stderr, "hrl: internal error: an unknown exception (please report it)\n");
    return hrlq::kExitInternalError;
  }
}

// An exception that cannot reach main (thrown in a thread, an OpenMP region,
// a destructor): the same line, the open temporaries removed, no abort.
[[noreturn]] void Terminate() {
  const std::exception_ptr e = std::current_exception();
  int status = hrlq::kExitInternalError;
  if (e)
    status = Report(e);
  else
    std::fprintf(stderr, "hrl: internal error: std::terminate without an exception (please report it)\n");
  std::fflush(stderr);
  hrlq::RemoveOpenTemporaries();
  std::_Exit(status);
}
}  // namespace

int main(int argc, char** argv) {
  // The library's warnings go to stderr, like errors, so that stdout stays
  // the command's report.
  spdlog::set_default_logger(spdlog::stderr_logger_mt("hrl"));
  spdlog::set_pattern("hrl: %l: %v");
  std::set_terminate(Terminate);
  hrlq::ExitOnCheckFailure("hrl", &hrlq::RemoveOpenTemporaries);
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
    std::fprintf(stderr, "hrl: error: %s (see --help)\n", Printable(e.what()).c_str());
    return hrlq::kExitInputError;
  }
  try {
    return hrlq::cli::RunSelected(app);
  } catch (...) {
    return Report(std::current_exception());
  }
}
