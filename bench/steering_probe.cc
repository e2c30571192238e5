// How the Minitaur on PMTG can steer: measurements behind bench/studies/study_gait.md,
// "The gait".
//
// Open loop (default): the TGs with zero residuals, every leg at the default
// frequency, 1,000 control steps (6 s) from the origin, for each pair
// (left u, right u) of policy outputs in {-1, -0.5, 0, 0.5, 1}:
//   intensity  u[12..13] = left u, u[14..15] = right u (TG amplitude);
//   stride     a swing residual u[2l] = u cos(phi_l) in phase with the TG's
//              swing, i.e. a longer or shorter stride per side at the same
//              lift (what a linear policy on the TG phases can output).
// It prints the turning rate (heading change over time, + left), the mean
// speed, and whether the robot fell.
//
// --policy FILE (latent or expert): the low level alone under fixed commands
// on a 5 x 5 grid of its first two command axes (others 0; expert: 5
// inputs), as `hrl latent sweep` does, and for each the largest slip of the
// legs' phase offsets from the gait's (rad; pi = a leg half a cycle off) and
// the legs' mean frequencies: whether the low level holds a gait.
//
// --authority: the steering authority of a TG configuration
// (analysis/steering/steering_authority.h): the fastest turn each way that
// constant outputs reach without a fall, with its speed; --table does it for
// every TG configuration of bench/studies/steering_authority.md's table and writes --csv.
//
//   steering_probe [--gait trot] [--coupling 0] [--preset default]
//   steering_probe --policy results/.../policy.json
//   steering_probe --authority [--generator tg_simple] [--integrators decoupled]
//                  [--walking-heights front_back] [--ratio variable] [--filter 1]
//   steering_probe --table --csv results/steering_authority.csv [--threads 2]
#include <fmt/format.h>
#include <numbers>

#include <CLI/CLI.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "control/pmtg.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "sim/minitaur_sim.h"
#include "sim/robot_model.h"
#include "sim/sim_options.h"
#include "steering/steering_authority.h"

using namespace hrlq;

namespace {

constexpr int kSteps = 1000;

double Wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

struct Outcome {
  double turn_radps = 0, speed_mps = 0;
  bool fell = false;
};

// Runs `act` (step, state -> motor angles) for kSteps control steps.
template <class Act>
Outcome Run(MinitaurSim& sim, Act act) {
  sim.Reset(0, 0, 0);
  double prev = sim.TrueRollPitchYaw().z(), turned = 0;
  Outcome o;
  for (int k = 0; k < kSteps; ++k) {
    sim.Step(act());
    const double yaw = sim.TrueRollPitchYaw().z();
    turned += Wrap(yaw - prev);
    prev = yaw;
    if (sim.HasFallen()) {
      o.fell = true;
      break;
    }
  }
  const double t = sim.time_s();
  o.turn_radps = turned / t;
  o.speed_mps = sim.TrueBase().position.head<2>().norm() / t;
  return o;
}

void OpenLoop(MinitaurSim& sim, const PmtgOptions& options) {
  const Pmtg pmtg(options);
  const double values[] = {-1, -0.5, 0, 0.5, 1};
  for (const bool stride : {false, true}) {
    fmt::print("{}: left u, right u -> turning rate (rad/s, + left), speed (m/s)\n",
               stride ? "stride (swing residual u cos phi)" : "intensity (TG amplitude)");
    for (double left : values) {
      for (double right : values) {
        PmtgState s = pmtg.InitialState();
        const Outcome o = Run(sim, [&] {
          Vec16 u = Vec16::Zero();
          for (int l = 0; l < kNumLegs; ++l) {
            const double side = l < 2 ? left : right;  // legs 0, 1 are the left ones
            if (stride)
              u[2 * l] = side * s.cos_phase[l];
            else
              u[12 + l] = side;
          }
          return pmtg.Step(u, &s).motor_angles;
        });
        fmt::print("  {:+.1f} {:+.1f}  {:+.3f}  {:.3f}{}\n", left, right, o.turn_radps, o.speed_mps,
                   o.fell ? "  fell" : "");
      }
    }
  }
}

void FixedCommands(MinitaurSim& sim, const HierarchicalPolicy& policy) {
  const int k = policy.spec().CommandDim();
  const ObsNormalisation norm = policy.normalisation();
  const Eigen::Vector4d offsets = policy.spec().pmtg.leg_phase_offsets * 2 * std::numbers::pi;
  fmt::print("command -> turning rate (rad/s), speed (m/s), largest phase-offset slip (rad), leg frequencies (Hz)\n");
  const double values[] = {-1, -0.5, 0, 0.5, 1};
  for (double a : values) {
    for (double b : values) {
      if (k == 1 && b != 0) continue;
      Eigen::VectorXd c = Eigen::VectorXd::Zero(k);
      c[0] = a;
      if (k > 1) c[1] = b;
      PolicyState st = policy.NewState(norm);
      policy.SetCommand(&st, c);
      double slip = 0;
      Eigen::Vector4d f = Eigen::Vector4d::Zero();
      int n = 0;
      const Outcome o = Run(sim, [&] {
        PolicyObservation ob;
        const BaseState base = sim.TrueBase();
        ob.x_m = base.position.x();
        ob.y_m = base.position.y();
        ob.yaw_rad = sim.TrueRollPitchYaw().z();
        ob.imu = sim.Observe().Imu();
        const LowLevelAction act = policy.Act(ob, &st);
        f += act.pmtg.tg.frequency_hz;
        ++n;
        for (int l = 1; l < kNumLegs; ++l)
          slip =
              std::max(slip, std::abs(Wrap((st.pmtg.phase_rad[l] - st.pmtg.phase_rad[0]) - (offsets[l] - offsets[0]))));
        return act.motor_angles();
      });
      f /= std::max(n, 1);
      fmt::print("  {:+.1f}{}  {:+.3f}  {:.3f}  {:.2f}  {:.2f} {:.2f} {:.2f} {:.2f}{}\n", a,
                 k > 1 ? fmt::format(" {:+.1f}", b) : "", o.turn_radps, o.speed_mps, slip, f[0], f[1], f[2], f[3],
                 o.fell ? "  fell" : "");
    }
  }
}

// The TG configurations of bench/studies/steering_authority.md's steering-authority table.
std::vector<PmtgOptions> TableConfigurations(const std::string& gait) {
  std::vector<PmtgOptions> all;
  for (double c : {1.0, 0.0}) {
    PmtgOptions p = PmtgOptions::PerLegDefaults();
    p.frequency_coupling = c;
    all.push_back(p);
  }
  struct Row {
    LegCoupling integrators, heights;
    bool ratio;
    int filter;
  };
  const Row rows[] = {{LegCoupling::kDecoupled, LegCoupling::kFrontBack, true, 1},
                      {LegCoupling::kDecoupled, LegCoupling::kLeftRight, true, 1},
                      {LegCoupling::kDecoupled, LegCoupling::kDiagonal, true, 1},
                      {LegCoupling::kDecoupled, LegCoupling::kFrontBack, true, 0},
                      {LegCoupling::kDiagonal, LegCoupling::kDecoupled, true, 1},
                      {LegCoupling::kAllCoupled, LegCoupling::kAllCoupled, true, 1}};
  for (const Row& r : rows) {
    PmtgOptions p;
    p.integrator_coupling = r.integrators;
    p.walking_height_coupling = r.heights;
    p.variable_swing_stance = r.ratio;
    p.filter_order = r.filter;
    all.push_back(p);
  }
  for (PmtgOptions& p : all) p.leg_phase_offsets = *GaitPhaseOffsets(gait);
  return all;
}

void PrintAuthority(const std::string& name, const steering::AuthorityResult& r) {
  const auto one = [](const steering::ConstantOutcome& c) {
    return fmt::format("{:+.3f} rad/s at {:.3f} m/s{} ({})", c.turn_rate_radps, c.speed_mps, c.fell ? ", FELL" : "",
                       c.label);
  };
  fmt::print("{}\n  zero outputs: {}\n  best lever left:  {}\n  best lever right: {}\n", name, one(r.zero),
             one(r.lever_left), one(r.lever_right));
  fmt::print("  best left:  {}\n  best right: {}\n  fell: {} of {} candidates\n", one(r.best_left), one(r.best_right),
             r.fallen, r.candidates.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"How the Minitaur on PMTG can steer (open loop, or a low level under fixed commands)"};
  std::string gait = "trot", preset = "default", policy_file;
  double coupling = 0;
  app.add_option("--gait", gait, "TG phase offsets (open loop)")->check(CLI::IsMember(GaitNames()));
  app.add_option("--coupling", coupling, "PMTG frequency_coupling (open loop)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--preset", preset, "simulation preset")->check(CLI::IsMember(SimOptions::PresetNames()));
  app.add_option("--policy", policy_file, "a latent or expert policy file: its low level under fixed commands");
  bool authority = false, table = false;
  std::string generator = "tg_simple", integrators = "decoupled", heights = "front_back", ratio = "variable", csv;
  int filter = 1;
  steering::AuthorityOptions ao;
  app.add_flag("--authority", authority, "steering authority of one TG configuration (the flags below)");
  app.add_flag("--table", table,
               "steering authority of every TG configuration of bench/studies/steering_authority.md's table");
  app.add_option("--generator", generator, "tg_simple or per_leg")->check(CLI::IsMember({"tg_simple", "per_leg"}));
  std::vector<std::string> modes;
  for (const auto& [n, e] : LegCouplingNames()) modes.push_back(n);
  app.add_option("--integrators", integrators, "tg_simple integrator coupling")->check(CLI::IsMember(modes));
  app.add_option("--walking-heights", heights, "tg_simple walking-height coupling")->check(CLI::IsMember(modes));
  app.add_option("--ratio", ratio, "tg_simple swing/stance ratio")->check(CLI::IsMember({"variable", "fixed"}));
  app.add_option("--filter", filter, "tg_simple action filter order (0 = off)")->check(CLI::Range(0, 2));
  app.add_option("--steps", ao.steps, "control steps per candidate")->check(CLI::Range(1, 100000));
  app.add_option("--samples", ao.random_samples, "random constant outputs")->check(CLI::Range(0, 100000));
  app.add_option("--rounds", ao.refine_rounds, "local-search rounds each way")->check(CLI::Range(0, 1000));
  app.add_option("--batch", ao.refine_batch, "candidates per round")->check(CLI::Range(1, 1000));
  app.add_option("--seed", ao.seed, "seed of the random candidates");
  app.add_option("--threads", ao.threads, "candidates in parallel (results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--csv", csv, "--table: write the table here (CSV)");
  CLI11_PARSE(app, argc, argv);
  try {
    const SimOptions so = SimOptions::Preset(preset);
    ao.sim = so;
    if (table) {
      std::ostringstream text;
      CsvWriter rows(text,
                     {"configuration", "preset", "zero_turn_radps", "zero_speed_mps", "lever_left_radps", "lever_left",
                      "lever_right_radps", "lever_right", "left_radps", "left_speed_mps", "left", "right_radps",
                      "right_speed_mps", "right", "fallen", "candidates"},
                     CsvWriter::Text::kQuoted);
      for (const PmtgOptions& p : TableConfigurations(gait)) {
        const std::string name = steering::ConfigurationName(p);
        const steering::AuthorityResult r = steering::MeasureAuthority(p, ao);
        PrintAuthority(name, r);
        rows.Row({name, preset, r.zero.turn_rate_radps, r.zero.speed_mps, r.lever_left.turn_rate_radps,
                  r.lever_left.label, r.lever_right.turn_rate_radps, r.lever_right.label, r.best_left.turn_rate_radps,
                  r.best_left.speed_mps, r.best_left.label, r.best_right.turn_rate_radps, r.best_right.speed_mps,
                  r.best_right.label, r.fallen, static_cast<int64_t>(r.candidates.size())});
      }
      if (!csv.empty()) WriteFileAtomic(csv, text.str());
      return 0;
    }
    if (authority) {
      PmtgOptions p = generator == "per_leg" ? PmtgOptions::PerLegDefaults() : PmtgOptions{};
      p.leg_phase_offsets = *GaitPhaseOffsets(gait);
      if (generator == "per_leg") {
        p.frequency_coupling = coupling;
      } else {
        for (const auto& [n, e] : LegCouplingNames()) {
          if (n == integrators) p.integrator_coupling = e;
          if (n == heights) p.walking_height_coupling = e;
        }
        p.variable_swing_stance = ratio == "variable";
        p.filter_order = filter;
      }
      PrintAuthority(steering::ConfigurationName(p), steering::MeasureAuthority(p, ao));
      return 0;
    }
    MinitaurSim sim(RobotModel::Create(so.model), so);
    if (!policy_file.empty()) {
      const HierarchicalPolicy policy = LoadPolicy(policy_file);
      if (policy.method() == PolicyMethod::kFlat)
        throw InputError(policy_file, 0, "method", "a flat policy has no command");
      FixedCommands(sim, policy);
    } else {
      PmtgOptions o = PmtgOptions::PerLegDefaults();
      o.leg_phase_offsets = *GaitPhaseOffsets(gait);
      o.frequency_coupling = coupling;
      OpenLoop(sim, o);
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "steering_probe: error: {}\n", e.what());
    return 2;
  }
  return 0;
}
