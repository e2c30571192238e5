// hrl latent sweep: the low level of a latent policy under fixed latent
// commands over a grid of the latent space; per-command CSV, figures and the
// claim-3 summary, for one policy or every seed of a stage.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/folder_lock.h"
#include "core/staged_folder.h"
#include "figures/figure_inputs.h"
#include "latent/latent_sweep.h"
#include "latent/stage_sweep.h"
#include "latent/sweep_figures.h"

namespace hrlq::cli {
namespace {

namespace fs = std::filesystem;

void CheckWritable(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = dir / ".hrl_write_probe";
  {
    std::ofstream f(probe);
    if (!f) throw InputError("--out", 0, "", fmt::format("cannot write into {}", dir.string()));
  }
  fs::remove(probe, ec);
}

// Writes into `out`; `shown` is the folder the user will find them in.
latent::SweepResult SweepOne(const HierarchicalPolicy& policy, const std::string& name, const latent::SweepOptions& o,
                             const fs::path& out, const fs::path& shown) {
  if (policy.method() == PolicyMethod::kExpert)
    fmt::print("{}: expert policy, steering input swept over [-1, 1]\n", name);
  else
    fmt::print("{}: latent policy, k = {}\n", name, policy.spec().CommandDim());
  latent::SweepResult r = latent::RunLatentSweep(policy, o);
  WriteFileAtomic(out / "sweep.csv", latent::SweepCsv(r));
  WriteFileAtomic(out / "tracks.csv", latent::TracksCsv(r));
  WriteFileAtomic(out / "summary.csv", latent::SummaryCsv(r));
  const std::string text = latent::SummaryText(r);
  WriteFileAtomic(out / "summary.txt", text);
  plot::SaveFigure(latent::SweepFigure(r, latent::SweepSet::kSlice,
                                       r.latent_dim == 1
                                           ? name + ": expert steering input -1 (left) .. 1"
                                           : fmt::format("{}: latent slice (axes {}, {})", name, o.axes[0], o.axes[1])),
                   out / "sweep_slice.png");
  if (r.latent_dim > 2 && (o.cube_samples > 0 || o.corners))
    plot::SaveFigure(latent::SweepFigure(r, latent::SweepSet::kCube, name + ": sample of the latent cube"),
                     out / "sweep_cube.png");
  fmt::print("{}", text);
  fmt::print("wrote {}/ (sweep.csv, tracks.csv, summary.csv, summary.txt, sweep_*.png)\n", shown.string());
  return r;
}

void RegisterLatent(CLI::App& app) {
  CLI::App* latent_app =
      app.add_subcommand("latent", "Latent-space analysis of latent policies (and the expert's steering input)");
  latent_app->require_subcommand(1);
  auto* sub = latent_app->add_subcommand(
      "sweep", "Run the low level alone under fixed latent commands over a grid; arrow field, tracks, summary");
  struct Args {
    std::string policy, runs, out, axes = "0,1", label;
    latent::SweepOptions o;
  };
  auto a = std::make_shared<Args>();
  auto* pol =
      sub->add_option("--policy", a->policy, "a latent policy file (or an expert one: its steering input, k = 1)");
  auto* runs = sub->add_option(
      "--runs", a->runs, "a stage's folder (seed<k>/policy.json, or one setting folder holding them): every seed");
  pol->excludes(runs);
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_option("--label", a->label,
                  "what the low level is, for the figures' titles (with --runs: 'LABEL, seed<k>'); default: the "
                  "policy's folder name (seed<k>)");
  sub->add_option("--grid", a->o.grid, "lattice points per axis");
  sub->add_option("--steps", a->o.steps, "low-level steps per episode (the paper's 1000)");
  sub->add_option("--axes", a->axes, "the slice's two latent axes, i,j (k > 2)");
  sub->add_option("--starts", a->o.starts, "start headings per command");
  sub->add_option("--samples", a->o.cube_samples, "k > 2: random commands over the whole latent cube");
  sub->add_flag("--corners", a->o.corners, "k > 2: also every vertex of the latent cube (2^k commands)");
  sub->add_option("--seed", a->o.seed, "seed of the cube sample and the sensor noise")->check(hrlq::cli::SeedValue());
  sub->add_option("--threads", a->o.threads, "episodes in parallel (results do not depend on it)");
  AddRunner(sub, [a] {
    if (a->policy.empty() == a->runs.empty()) throw InputError("--policy", 0, "", "give --policy FILE or --runs DIR");
    {
      const size_t comma = a->axes.find(',');
      try {
        if (comma == std::string::npos) throw std::invalid_argument("no comma");
        size_t used = 0;
        a->o.axes[0] = std::stoi(a->axes.substr(0, comma), &used);
        a->o.axes[1] = std::stoi(a->axes.substr(comma + 1), &used);
      } catch (const std::exception&) {
        throw InputError("--axes", 0, "", fmt::format("'{}' is not i,j", a->axes));
      }
    }
    if (a->label.find_first_not_of(" \t") == std::string::npos && !a->label.empty())
      throw InputError("--label", 0, "", "must not be blank");
    const auto name_of = [&](const fs::path& file) {
      const std::string seed = figures::LabelFor(file);
      return a->label.empty() ? seed : a->runs.empty() ? a->label : a->label + ", " + seed;
    };
    const fs::path out(a->out);
    if (!a->policy.empty()) {
      const HierarchicalPolicy policy = LoadPolicy(a->policy);
      if (policy.method() != PolicyMethod::kLatent && policy.method() != PolicyMethod::kExpert)
        throw InputError(a->policy, 0, "method",
                         fmt::format("a {} policy has no low-level command; the sweep needs a latent or expert policy",
                                     MethodName(policy.method())));
      const std::string problem = a->o.Problem(policy.spec().CommandDim());
      if (!problem.empty()) throw InputError(a->policy, 0, "", problem);
      CheckWritable(out.parent_path().empty() ? fs::path(".") : out.parent_path());
      // One writer; every file staged and swapped in whole (core/staged_folder.h).
      const FolderLock lock(out);
      StagedFolder staged(out);
      SweepOne(policy, name_of(a->policy), a->o, staged.dir(), out);
      staged.Commit();
      return 0;
    }
    // Every seed of a stage: load and check them all before running any.
    const auto files = latent::StagePolicies(a->runs);
    std::vector<HierarchicalPolicy> policies;
    for (const auto& f : files) {
      policies.push_back(LoadPolicy(f));
      if (policies.back().method() != PolicyMethod::kLatent && policies.back().method() != PolicyMethod::kExpert)
        throw InputError(f.string(), 0, "method", "not a latent or expert policy");
      const std::string problem = a->o.Problem(policies.back().spec().CommandDim());
      if (!problem.empty()) throw InputError(f.string(), 0, "", problem);
    }
    CheckWritable(out.parent_path().empty() ? fs::path(".") : out.parent_path());
    const FolderLock lock(out);
    StagedFolder staged(out);
    std::vector<latent::SeedSummary> seeds;
    for (size_t i = 0; i < files.size(); ++i) {
      const std::string name = figures::LabelFor(files[i]);
      const latent::SweepResult r = SweepOne(policies[i], name_of(files[i]), a->o, staged.dir() / name, out / name);
      for (const auto& s : r.summaries) seeds.push_back({name, s});
    }
    WriteFileAtomic(staged.dir() / "stage_summary.csv", latent::StageSummaryCsv(seeds));
    const std::string text = latent::StageSummaryText(seeds);
    WriteFileAtomic(staged.dir() / "stage_summary.txt", text);
    staged.Commit();
    fmt::print("{}wrote {}/stage_summary.csv\n", text, out.string());
    return 0;
  });
}

const CommandRegistrar kRegisterLatent{"latent", &RegisterLatent};

}  // namespace
}  // namespace hrlq::cli
