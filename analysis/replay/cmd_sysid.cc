// hrl sysid: motor model and friction fitted to a robot log.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "core/atomic_file.h"
#include "io/sim_config.h"
#include "replay/sysid.h"
#include "sim/motor_commands.h"

namespace hrlq::replay {
namespace {

void RegisterSysId(CLI::App& app) {
  auto* sub = app.add_subcommand("sysid", "Fit motor strength, gains, latency and friction to a robot log (Ceres)");
  struct Args {
    std::string log, out, sim_out, preset = "default", sim_config;
    SysIdOptions o;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--robot-log", a->log, "robot log (MinitaurEpisode protobuf)")->required()->check(CLI::ExistingFile);
  sub->add_option("--params", a->o.parameters, "parameters: strength, kp, kd, latency, friction")->delimiter(',');
  sub->add_option("--fit-start", a->o.fit_start_s, "fit window start, s")->check(cli::FiniteRange(0, kMaxSimDurationS));
  sub->add_option("--fit-end", a->o.fit_end_s, "fit window end, s")->check(cli::FiniteRange(0, kMaxSimDurationS));
  sub->add_option("--test-end", a->o.test_end_s, "held-out window end, s (it starts at --fit-end)")
      ->check(cli::FiniteRange(0, kMaxSimDurationS));
  sub->add_option("--iterations", a->o.max_iterations, "Ceres iterations")->check(CLI::Range(1, 100000));
  sub->add_option("--preset", a->preset, "nominal simulation preset")->check(CLI::IsMember(SimOptions::PresetNames()));
  sub->add_option("--sim-config", a->sim_config, "nominal YAML simulation config")->check(CLI::ExistingFile);
  sub->add_option("--out", a->out, "write the result (YAML) here")->check(cli::OutputFileCheck());
  sub->add_option("--sim-out", a->sim_out,
                  "write the fitted simulation config here (YAML: the nominal one with the fitted values), for "
                  "--sim-config of hrl eval, replay and sysid");
  cli::AddRunner(sub, [a] {
    const SimOptions nominal = a->sim_config.empty() ? SimOptions::Preset(a->preset) : LoadSimOptions(a->sim_config);
    const logs::RobotLog log = logs::ReadRobotLog(a->log);
    fmt::print("fitting {} on {:.2f}..{:.2f} s, held out {:.2f}..{:.2f} s (each evaluation simulates the window)\n",
               fmt::join(a->o.parameters, ", "), a->o.fit_start_s, a->o.fit_end_s, a->o.fit_end_s, a->o.test_end_s);
    const SysIdResult r = IdentifySystem(log, nominal, a->o);
    const std::string text = FormatSysId(r);
    fmt::print("{}", text);
    if (!a->out.empty()) WriteFileAtomic(a->out, text);
    if (!a->sim_out.empty()) {
      YAML::Emitter e;
      e << SimOptionsToYaml(r.fitted);
      std::string fitted = fmt::format("# hrl sysid: {} with {} fitted to {}\n",
                                       a->sim_config.empty() ? "preset " + a->preset : a->sim_config,
                                       fmt::join(a->o.parameters, ", "), a->log);
      for (const auto& p : r.parameters)
        fitted += fmt::format("#   {}: {:.6g} (nominal {:.6g}, std {:.3g})\n", p.name, p.fitted, p.nominal, p.std);
      WriteFileAtomic(a->sim_out, fitted + e.c_str() + "\n");
      fmt::print("wrote {}: the fitted simulation config\n", a->sim_out);
    }
    return 0;
  });
}

const cli::CommandRegistrar kReg{"sysid", &RegisterSysId};

}  // namespace
}  // namespace hrlq::replay
