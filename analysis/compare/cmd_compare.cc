// hrl compare NEW REFERENCE: what moved between two experiments' aggregates,
// and the claims that held in the reference and no longer hold (exit 1);
// hrl compare NEW: the claims of one folder.
// Thin: flags -> compare library -> report.
#include <fmt/format.h>

#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "compare/compare.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq::cli {
namespace {

void RegisterCompare(CLI::App& app) {
  auto* sub = app.add_subcommand("compare",
                                 "Compare an experiment folder of hrl batch with a reference one: "
                                 "per learning curve and summary row what moved "
                                 "beyond its standard error, per claim whether it still holds "
                                 "(exit 1 when a claim that held no longer does)");
  struct Args {
    std::string fresh, reference, out;
    compare::ClaimOptions claims;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("NEW_RESULTS", a->fresh, "the new experiment folder (summary.csv, ratios.csv, curves_*.csv)")
      ->required();
  sub->add_option("REFERENCE", a->reference, "the reference experiment folder (without: only NEW_RESULTS' claims)");
  sub->add_option("--train-path", a->claims.train_path,
                  "the path of claim 1 (every method reaches the goal); claim 2 is checked on "
                  "every other path");
  sub->add_option("--out", a->out, "also write the report to this file")->check(cli::OutputFileCheck());
  AddRunner(sub, [a] {
    if (a->claims.train_path.empty()) throw InputError("--train-path", 0, "", "empty path name");
    if (!a->out.empty()) CheckOutputPath(a->out);
    const compare::Results fresh = compare::LoadResults(a->fresh);
    const compare::Report report = a->reference.empty()
                                       ? compare::ClaimsReport(fresh, a->claims)
                                       : compare::MakeReport(fresh, compare::LoadResults(a->reference), a->claims);
    fmt::print("{}", report.text);
    if (!a->out.empty()) {
      WriteFileAtomic(a->out, report.text);
      fmt::print("wrote {}\n", a->out);
    }
    return report.exit_code;
  });
}

const CommandRegistrar kRegisterCompare{"compare", &RegisterCompare};

}  // namespace
}  // namespace hrlq::cli
