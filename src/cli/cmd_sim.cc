// hrl sim: replay open-loop motor commands (or a built-in gait) and log the
// robot per control step.
#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "io/sim_config.h"
#include "sim/motor_commands.h"
#include "sim/open_loop_gait.h"
#include "task/path_io.h"

namespace hrlq::cli {

void RegisterSim(CLI::App& app) {
  auto* sub = app.add_subcommand("sim", "Replay open-loop motor commands and log the robot per control step");
  struct Args {
    std::string commands, out, path, gait, preset = "default", sim_config;
    double duration = -1;
    double frequency = -1;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--commands", a->commands,
                  "CSV of motor commands: column t (s) and 8 motor angles (rad, motor convention; "
                  "see README)")
      ->check(CLI::ExistingFile);
  sub->add_option("--gait", a->gait, "built-in open-loop gait instead of a file")->check(CLI::IsMember({"sine"}));
  sub->add_option("--out", a->out, "output CSV: t, x, y, z, roll, pitch, yaw, 8 motor angles")
      ->required()
      ->check(cli::OutputFileCheck());
  sub->add_option("--path", a->path, "path file: start at its start pose")->check(CLI::ExistingFile);
  sub->add_option("--duration", a->duration,
                  "simulated seconds after settling (default: last command time + 1 s; 10 s for a gait)")
      ->check(FiniteRange(0.0, kMaxSimDurationS));
  sub->add_option("--frequency", a->frequency, "sine gait frequency, Hz (default 2)")->check(FiniteRange(0.1, 10.0));
  sub->add_option("--preset", a->preset, "simulation preset: default, high_fidelity, pybullet")
      ->check(CLI::IsMember(SimOptions::PresetNames()));
  sub->add_option("--sim-config", a->sim_config, "YAML simulation config (overrides --preset)")
      ->check(CLI::ExistingFile);
  sub->get_option("--commands")->excludes("--gait");
  AddRunner(sub, [a] {
    if (a->commands.empty() && a->gait.empty())
      throw InputError("--commands", 0, "", "give --commands FILE or --gait sine");
    CheckOutputPath(a->out);  // before the simulation, not after
    SimOptions options = a->sim_config.empty() ? SimOptions::Preset(a->preset) : LoadSimOptions(a->sim_config);
    double x = 0, y = 0, yaw = 0;
    if (!a->path.empty()) {
      const auto path = LoadPathFile(a->path);
      x = path->start().xy.x();
      y = path->start().xy.y();
      yaw = path->start().yaw_rad;
    }
    std::function<Vec8(double)> command;
    double duration = a->duration;
    MotorCommandTable table;
    SineGaitOptions gait;
    if (!a->commands.empty()) {
      table = LoadMotorCommands(a->commands);
      command = [&table](double t) { return table.At(t); };
      if (duration < 0) duration = table.last_time_s() + 1.0;
    } else {
      if (a->frequency > 0) gait.frequency_hz = a->frequency;
      command = [&gait](double t) { return SineGaitCommand(gait, t); };
      if (duration < 0) duration = 10.0;
    }
    auto model = RobotModel::Create(options.model);
    MinitaurSim sim(model, options);
    sim.Reset(x, y, yaw);
    AtomicOutputFile out(a->out);
    RunOpenLoop(sim, command, duration, out.stream());
    out.Commit();
    const BaseState b = sim.TrueBase();
    fmt::print(
        "simulated {:.3f} s ({} control steps of {:g} ms); final base x {:.3f} m, y {:.3f} m, yaw {:.3f} rad; wrote "
        "{}\n",
        sim.time_s(), sim.control_steps(), 1e3 * options.control_period_s, b.position.x(), b.position.y(),
        sim.TrueRollPitchYaw()[2], a->out);
    return 0;
  });
}

}  // namespace hrlq::cli
