// hrl eval: run a policy on a path and report each episode.
#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "control/evaluation.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "io/sim_config.h"
#include "sim/motor_commands.h"
#include "task/path_io.h"

namespace hrlq::cli {

void RegisterEval(CLI::App& app) {
  auto* sub = app.add_subcommand("eval", "Run a policy on a path: return, distance along the path, goal, decisions");
  struct Args {
    std::string policy, path, trajectory, preset = "default", sim_config;
    int episodes = 1;
    uint64_t seed = 0;
    double time_limit = -1;
  };
  auto a = std::make_shared<Args>();
  // Outputs registered from outside src/ (commands.h: EpisodeWriterRegistrar).
  auto writers = std::make_shared<std::vector<std::pair<EpisodeWriter, std::string>>>();
  for (const EpisodeWriter& w : EpisodeWriters()) writers->push_back({w, ""});
  sub->add_option("--policy", a->policy, "policy file (JSON)")->required()->check(CLI::ExistingFile);
  sub->add_option("--path", a->path, "path file (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--episodes", a->episodes, "number of episodes")->check(CLI::Range(1, 100000));
  sub->add_option("--seed", a->seed,
                  "root seed of the episodes' sensor noise; the seed is all that differs between episodes, so "
                  "without sensor noise (the default presets have none; sensors.noise_* in --sim-config) every "
                  "episode is the same whatever the seed")
      ->check(SeedValue());
  sub->add_option("--trajectory", a->trajectory, "CSV of the first episode, one row per low-level step");
  sub->add_option("--time-limit", a->time_limit, "episode length, s (default: the path file's)")
      ->check(PositiveAtMost(kMaxSimDurationS));
  sub->add_option("--preset", a->preset, "simulation preset")->check(CLI::IsMember(SimOptions::PresetNames()));
  sub->add_option("--sim-config", a->sim_config, "YAML simulation config")->check(CLI::ExistingFile);
  for (auto& [w, file] : *writers) sub->add_option(w.flag, file, w.help + " (first episode)");
  AddRunner(sub, [a, writers] {
    // Outputs are checked before the episodes run, not after.
    if (!a->trajectory.empty()) CheckOutputPath(a->trajectory);
    for (const auto& [w, file] : *writers)
      if (!file.empty()) CheckOutputPath(file);
    const HierarchicalPolicy policy = LoadPolicy(a->policy);
    const auto path = LoadPathFile(a->path);
    const SimOptions options = a->sim_config.empty() ? SimOptions::Preset(a->preset) : LoadSimOptions(a->sim_config);
    EvaluationOptions eo;
    eo.episodes = a->episodes;
    eo.seed = a->seed;
    if (a->time_limit > 0) eo.time_limit_s = a->time_limit;
    bool extra_output = false;
    for (const auto& [w, file] : *writers) extra_output |= !file.empty();
    eo.record_first = !a->trajectory.empty() || extra_output;
    fmt::print("{} policy {} on path {} ({:.2f} m)\n", MethodName(policy.method()), a->policy, path->name(),
               path->Length());
    const SensorOptions& sn = options.sensors;
    const bool noise = sn.noise_motor_angle_rad > 0 || sn.noise_motor_velocity_radps > 0 || sn.noise_rpy_rad > 0 ||
                       sn.noise_rate_radps > 0;
    if (a->episodes > 1 && !noise)
      fmt::print(
          "no sensor noise in this simulation: the {} episodes are identical, whatever --seed (the seed only draws "
          "the noise; set sensors.noise_* in a --sim-config to vary them)\n",
          a->episodes);
    fmt::print("{:>7} {:>10} {:>12} {:>9} {:>6} {:>10} {:>11}\n", "episode", "return_m", "along_path_m", "progress",
               "goal", "decisions", "end");
    const EvaluationSummary s = EvaluateOnPath(policy, path, options, eo, [&](int e, const RolloutResult& r) {
      fmt::print("{:>7} {:>10.4f} {:>12.3f} {:>9.3f} {:>6} {:>10} {:>11}\n", e, r.episode_return, r.along_path_m,
                 r.progress, r.reached_goal ? "yes" : "no", r.decisions.size(), ToString(r.termination));
      if (e != 0) return;
      if (!a->trajectory.empty()) {
        AtomicOutputFile out(a->trajectory);
        WriteTrajectoryCsv(r.trajectory, policy.spec().CommandDim(), out.stream());
        out.Commit();
      }
      for (const auto& [w, file] : *writers)
        if (!file.empty()) w.write(EpisodeOutput{r, policy, options}, file);
    });
    if (s.episodes > 1)
      fmt::print("mean return {:.4f} m, mean along path {:.3f} m, goal reached in {}/{} episodes\n", s.mean_return,
                 s.mean_along_path_m, s.goals, s.episodes);
    if (!a->trajectory.empty()) fmt::print("wrote {}\n", a->trajectory);
    for (const auto& [w, file] : *writers)
      if (!file.empty()) fmt::print("wrote {}\n", file);
    return 0;
  });
}

}  // namespace hrlq::cli
