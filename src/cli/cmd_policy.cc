// hrl policy init | show: create a zero-initialised policy file, or describe one.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq::cli {
namespace {

struct InitArgs {
  std::string method;
  int latent_dim = 4;
  std::string out;
  bool high_level_bias = false;
  bool low_level_bias = false;
  bool low_level_mirror = false;
  std::string high_level_input = "pose";
};

PolicySpec SpecFromFlags(const InitArgs& a, bool latent_dim_given) {
  const auto method = ParseMethod(a.method);
  if (!method)
    throw InputError("--method", 0, "", fmt::format("unknown method '{}' (expected flat, expert or latent)", a.method));
  PolicySpec spec;
  spec.method = *method;
  if (spec.method == PolicyMethod::kLatent) {
    if (a.latent_dim < 1 || a.latent_dim > kMaxLatentDim)
      throw InputError("--latent-dim", 0, "", fmt::format("{} is not in [1, {}]", a.latent_dim, kMaxLatentDim));
    spec.latent_dim = a.latent_dim;
  } else if (latent_dim_given) {
    throw InputError("--latent-dim", 0, "", fmt::format("applies only to --method latent, not {}", a.method));
  }
  if (a.low_level_mirror && spec.method != PolicyMethod::kExpert)
    throw InputError("--low-level-mirror", 0, "", fmt::format("applies only to --method expert, not {}", a.method));
  if (a.high_level_bias && !spec.HasHighLevel())
    throw InputError("--high-level-bias", 0, "", "a flat policy has no high level");
  spec.high_level_bias = a.high_level_bias;
  spec.low_level_bias = a.low_level_bias;
  spec.low_level_mirror = a.low_level_mirror;
  spec.high_level_input = a.high_level_input == "path" ? HighLevelInput::kPathFrame : HighLevelInput::kPose;
  return spec;
}

std::string LevelSummary(const PolicyLevel& l) {
  return fmt::format("{} outputs x {} inputs, {}; normaliser over {} inputs ({} samples)", l.linear.outputs(),
                     l.linear.inputs(), l.linear.has_bias() ? "with bias" : "no bias", l.obs_mean.size(), l.obs_count);
}

int Show(const std::string& file) {
  const HierarchicalPolicy p = LoadPolicy(file);
  const PolicySpec& s = p.spec();
  fmt::print("{}: {} policy", file, MethodName(s.method));
  if (s.method == PolicyMethod::kLatent) fmt::print(", latent dimension {}", s.latent_dim);
  if (s.method == PolicyMethod::kExpert) fmt::print(", steering command");
  if (s.low_level_mirror) fmt::print(", mirror-symmetric low level");
  if (s.high_level_input == HighLevelInput::kPathFrame)
    fmt::print(", {} sees the path frame (offset, arc length, heading error)",
               p.HasHighLevel() ? "high level" : "policy");
  fmt::print("\n");
  if (p.HasHighLevel()) {
    fmt::print("  high level: {}\n", LevelSummary(p.high_level()));
    fmt::print("  duration: [{}, {}] low-level steps\n", s.min_duration_steps, s.max_duration_steps);
  }
  fmt::print("  {}: {}\n", p.HasHighLevel() ? "low level" : "policy", LevelSummary(p.low_level()));
  fmt::print("  parameters: {}\n", p.NumParameters());
  for (const auto& b : p.layout().blocks())
    fmt::print("    {:<20} offset {:>5}  size {:>5}\n", b.name, b.offset, b.size);
  // Every setting, the generator's name first (a file without it is per_leg).
  std::string settings =
      std::string("generator ") + (s.pmtg.generator == TgGenerator::kTgSimple ? "tg_simple" : "per_leg");
  for (const auto& [name, value] : PmtgSettings(s.pmtg))
    if (name != "generator") settings += ", " + name + " " + value;
  fmt::print("  pmtg: {}\n", settings);
  fmt::print("  pmtg outputs: {}\n", fmt::join(Pmtg(s.pmtg).OutputNames(), " "));
  return 0;
}

}  // namespace

void RegisterPolicy(CLI::App& app) {
  CLI::App* policy = app.add_subcommand("policy", "Create and inspect policy files");
  policy->require_subcommand(1);

  auto args = std::make_shared<InitArgs>();
  CLI::App* init =
      policy->add_subcommand("init", "Write a zero-initialised policy (zero weights, normaliser mean 0, std 1)");
  init->add_option("--method", args->method, "flat, expert or latent")->required();
  CLI::Option* latent =
      init->add_option("--latent-dim", args->latent_dim, "Latent dimension k, 1..16 (latent only; default 4)");
  init->add_option("--out", args->out, "Policy file to write (JSON)")->required()->check(cli::OutputFileCheck());
  init->add_flag("--high-level-bias", args->high_level_bias, "Give the high level a bias");
  init->add_flag("--low-level-bias", args->low_level_bias, "Give the low level a bias");
  init->add_flag("--low-level-mirror", args->low_level_mirror,
                 "Expert only: a mirror-symmetric low level (a declared variant, not the paper's)");
  init->add_option("--high-level-input", args->high_level_input,
                   "What the high level (flat: its pose inputs) sees: pose (the paper's) or path (the path frame)")
      ->check(CLI::IsMember({"pose", "path"}));
  AddRunner(init, [args, latent] {
    const HierarchicalPolicy p(SpecFromFlags(*args, latent->count() > 0), "flags");
    CheckOutputPath(args->out);
    SavePolicy(p, args->out);
    fmt::print("wrote {}: {} policy, {} parameters\n", args->out, MethodName(p.method()), p.NumParameters());
    return 0;
  });

  auto file = std::make_shared<std::string>();
  CLI::App* show = policy->add_subcommand("show", "Print a policy file's method, shapes and parameter count");
  show->add_option("file", *file, "Policy file (JSON)")->required();
  AddRunner(show, [file] { return Show(*file); });
}

}  // namespace hrlq::cli
