// hrl emulate-hardware: synthetic "real" logs from a perturbed simulation.
#include <fmt/format.h>

#include <algorithm>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "control/policy_io.h"
#include "io/sim_config.h"
#include "replay/emulator.h"
#include "sim/motor_commands.h"
#include "task/path_io.h"

namespace hrlq::replay {
namespace {

void RegisterEmulate(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "emulate-hardware",
      "SYNTHETIC hardware logs: a perturbed simulation recorded as a robot log (protobuf) and a mocap CSV");
  struct Args {
    std::string policy, path, out, preset = "default", sim_config;
    HardwareEmulatorOptions o;
    std::vector<double> shift, payload_at;
    std::string mocap_format = "csv";
    bool no_position = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--policy", a->policy, "policy file (JSON)")->required()->check(CLI::ExistingFile);
  sub->add_option("--path", a->path, "path file (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", a->out,
                  "folder for robot_log.pb, mocap.csv (or .c3d), layout.yaml, truth.yaml, truth_sim.yaml")
      ->required();
  sub->add_option("--preset", a->preset, "nominal simulation preset")->check(CLI::IsMember(SimOptions::PresetNames()));
  sub->add_option("--sim-config", a->sim_config, "nominal YAML simulation config")->check(CLI::ExistingFile);
  auto& o = a->o;
  sub->add_option("--seed", o.seed, "seed of the robot's and the capture's noise")->check(hrlq::cli::SeedValue());
  sub->add_option("--time-limit", o.time_limit_s, "episode length, s")->check(cli::PositiveAtMost(kMaxSimDurationS));
  sub->add_option("--arena-margin", o.arena_margin_m,
                  "the run stops on leaving the path's region widened by this much per side, m (or at a fall, the "
                  "goal, the time limit)")
      ->check(cli::FiniteRange(0, 100));
  sub->add_option("--ground-friction", o.ground_friction, "ground friction (nominal 1): foot slip")
      ->check(cli::PositiveAtMost(10));
  sub->add_option("--motor-strength", o.motor_strength_ratio, "motor strength ratio (nominal 1)")
      ->check(cli::PositiveAtMost(10));
  sub->add_option("--extra-latency", o.extra_latency_s, "added actuation and sensing latency, s")
      ->check(cli::FiniteRange(0, 1));
  sub->add_option("--payload", o.payload_kg,
                  "point mass added to the base, kg (body mass and centre; negative: lighter)")
      ->check(cli::FiniteRange(-100, 100));
  sub->add_option("--payload-at", a->payload_at, "where the payload sits, x y z in the base frame, m")
      ->expected(3)
      ->check(cli::FiniteRange(-10, 10));
  sub->add_option("--drop-rate", o.drop_rate_per_s, "communication drops per second")->check(cli::FiniteRange(0, 1000));
  sub->add_option("--no-position", a->no_position, "log no base position (zeros), as most hardware");
  sub->add_option("--capture-rate", o.capture_rate_hz, "motion-capture frame rate, Hz")
      ->check(cli::PositiveAtMost(2000));
  sub->add_option("--clock-offset", o.clock_offset_s, "mocap clock at the robot's t = 0, s")
      ->check(cli::FiniteRange(-1e6, 1e6));
  sub->add_option("--clock-drift", o.clock_drift, "relative clock rate error")->check(cli::FiniteRange(-0.01, 0.01));
  sub->add_option("--frame-yaw", o.frame_yaw_rad, "mocap frame rotation from the path frame, rad")
      ->check(cli::FiniteRange(-10, 10));
  sub->add_option("--frame-shift", a->shift, "mocap frame shift x y, m")
      ->expected(2)
      ->check(cli::FiniteRange(-1e4, 1e4));
  sub->add_option("--mocap-format", a->mocap_format, "mocap.csv or mocap.c3d")->check(CLI::IsMember({"csv", "c3d"}));
  sub->add_option("--marker-noise", o.marker_noise_m, "marker noise, m (1 sigma)")->check(cli::FiniteRange(0, 1));
  cli::AddRunner(sub, [a] {
    if (a->shift.size() == 2) a->o.frame_shift_m = {a->shift[0], a->shift[1]};
    if (a->payload_at.size() == 3) a->o.payload_position_m = {a->payload_at[0], a->payload_at[1], a->payload_at[2]};
    a->o.mocap_format = a->mocap_format == "c3d" ? HardwareEmulatorOptions::MocapFormat::kC3d
                                                 : HardwareEmulatorOptions::MocapFormat::kCsv;
    a->o.log_position = !a->no_position;
    const HierarchicalPolicy policy = LoadPolicy(a->policy);
    const auto path = LoadPathFile(a->path);
    const SimOptions nominal = a->sim_config.empty() ? SimOptions::Preset(a->preset) : LoadSimOptions(a->sim_config);
    fmt::print("emulating {:.1f} s on path {} (SYNTHETIC hardware logs)\n", a->o.time_limit_s, path->name());
    const EmulatedRun run = EmulateHardware(policy, path, nominal, a->o);
    WriteEmulatedRun(run, a->o, a->out);
    fmt::print("robot log: {} steps ({} valid), mocap: {} frames; wrote {}/\n", run.robot.steps.size(),
               std::count_if(run.robot.steps.begin(), run.robot.steps.end(), [](auto& s) { return s.valid; }),
               run.mocap.frames.size(), a->out);
    return 0;
  });
}

const cli::CommandRegistrar kReg{"emulate-hardware", &RegisterEmulate};

}  // namespace
}  // namespace hrlq::replay
