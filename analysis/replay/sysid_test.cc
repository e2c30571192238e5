#include "replay/sysid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cli_fixture.h"
#include "control/policy_io.h"
#include "core/error.h"
#include "io/sim_config.h"
#include "replay/emulator.h"
#include "replay/replay.h"
#include "task/path_io.h"

namespace hrlq::replay {
namespace {

// On the physics it was measured with, v1 (under today's defaults, without
// the friction cone, strength alone closes this window's held-out gap by 1%,
// not 19%: the emulator's friction perturbation weighs more there).
TEST(SysId, MovesTowardsTheEmulatorsPerturbationAndClosesTheHeldOutGap) {
  const SimOptions v1 = SimOptions::Preset("v1");
  const auto path = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/bend_left.yaml");
  HardwareEmulatorOptions eo;  // friction 0.6, strength 0.9, PD latency 3 + 4 ms
  eo.time_limit_s = 1.6;
  eo.drop_rate_per_s = 0;
  // The per-leg TG's zero policy: over tg_simple's (the default) first second
  // the fit does not move strength at all (fitted 1, one Ceres iteration,
  // seen 2026-12-23): its gait does not load the motors enough to show it.
  PolicySpec spec;
  spec.pmtg = PmtgOptions::PerLegDefaults();
  const EmulatedRun run = EmulateHardware(HierarchicalPolicy{spec}, path, v1, eo);
  // Strength alone (each parameter costs simulations per iteration; the
  // three-parameter fit is in the README's measurements). With the zero
  // policy's first second, latency and friction are barely observable
  // (seen: 3.06 ms and 0.96 against truths of 7 ms and 0.6).
  SysIdOptions o;
  o.parameters = {"strength"};
  o.fit_end_s = 1.0;
  o.test_end_s = 1.5;
  o.max_iterations = 4;
  const SysIdResult r = IdentifySystem(run.robot, v1, o);
  ASSERT_EQ(r.parameters.size(), 1u);
  // Strength: nominal 1, truth 0.9 (the latency and friction perturbations
  // are left unmodelled, so it need not land on 0.9).
  EXPECT_LT(r.parameters[0].fitted, 0.98) << FormatSysId(r);
  EXPECT_GT(r.parameters[0].fitted, 0.8) << FormatSysId(r);
  EXPECT_LT(r.fit_rms_fitted_rad, r.fit_rms_nominal_rad);
  // The held-out gap shrinks (seen: 0.038 -> 0.031 rad, 19%).
  EXPECT_LT(r.test_rms_fitted_rad, 0.9 * r.test_rms_nominal_rad) << FormatSysId(r);
}

// Known parameters within the fit's model (the emulator's body-mass error and
// communication drops off: the fit models neither): the quick's latent
// policy on path 1 for 4 s, strength 0.9, PD latency 7 ms, friction 0.6.
// Each parameter is fitted within 3 of its stated sigmas (the block
// bootstrap's; seen 2026-12-24: 1.4, 0.3 and 2.1 sigma, where Ceres'
// independent-residual sigmas, 2.5 to 3.6 times smaller, put strength and
// friction at 3.4 and 7.8), and the replay of the emulated run is closer to
// the simulation under the identified parameters than under the nominal.
TEST(SysId, RecoversKnownParametersWithinTheirUncertaintyAndTheReplayGapShrinks) {
  const SimOptions nominal = SimOptions::Preset("default");
  const auto path = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml");
  const HierarchicalPolicy policy =
      LoadPolicy(std::string(HRLQ_SOURCE_DIR) +
                 "/results/reference/quick_v2/latent_path1/N8_b4_lr0.015_nu0.03_k2/seed1/policy.json");
  HardwareEmulatorOptions eo;
  eo.time_limit_s = 4;
  eo.payload_kg = 0;
  eo.drop_rate_per_s = 0;
  const EmulatedRun run = EmulateHardware(policy, path, nominal, eo);
  SysIdOptions o;
  o.parameters = {"strength", "latency", "friction"};
  o.fit_end_s = 1.5;
  o.test_end_s = 3;
  o.max_iterations = 6;
  const SysIdResult r = IdentifySystem(run.robot, nominal, o);
  ASSERT_EQ(r.parameters.size(), 3u);
  const double truth[] = {eo.motor_strength_ratio, nominal.sensors.pd_latency_s + eo.extra_latency_s,
                          eo.ground_friction};
  for (int i = 0; i < 3; ++i) {
    const SysIdParameter& p = r.parameters[i];
    ASSERT_TRUE(p.std > 0) << FormatSysId(r);
    EXPECT_LT(std::abs(p.fitted - truth[i]), 3 * p.std) << p.name << " (truth " << truth[i] << ")\n" << FormatSysId(r);
  }
  EXPECT_LT(r.test_rms_fitted_rad, 0.5 * r.test_rms_nominal_rad) << FormatSysId(r);

  ReplayOptions ro;
  ro.sim = nominal;
  ro.identified_sim = r.fitted;
  ro.sim_runs = 2;
  SegmentInput seg;
  seg.name = "emulated";
  seg.runs.push_back(AsRealRun(run, "emulated"));
  const SegmentResult g = ReplaySegment(policy, path, seg, 0, ro);
  ASSERT_EQ(g.identified_sims.size(), 2u);
  // The simulated runs start where the capture saw the robot at t = 0.
  // (Its first pose is the capture's first frame, within a frame of t = 0.)
  const Eigen::Vector2d first_real = g.real[0].track.poses.front().position.head<2>();
  EXPECT_LT((g.sims[0].trajectory.front().base.head<2>() - first_real).norm(), 2e-3);
  EXPECT_LT((g.identified_sims[0].trajectory.front().base.head<2>() - first_real).norm(), 2e-3);
  EXPECT_LT(g.identified_spread.mean_real_to_sim_m, g.spread.mean_real_to_sim_m);
  // Every metric is reported against both simulations.
  int identified_rows = 0;
  for (const auto& c : g.comparison) identified_rows += c.simulation == "identified";
  EXPECT_EQ(identified_rows * 2, static_cast<int>(g.comparison.size()));
}

TEST(SysId, WindowBeyondTheLogIsAnInputError) {
  logs::RobotLog log;
  log.source = "short.pb";
  for (int i = 0; i < 10; ++i) {
    logs::RobotLogStep s;
    s.t_s = 0.006 * i;
    log.steps.push_back(s);
  }
  SysIdOptions o;
  EXPECT_THROW(IdentifySystem(log, SimOptions::Preset("default"), o), InputError);
}

}  // namespace
}  // namespace hrlq::replay

namespace hrlq::replay {
namespace {

// hrl sysid --sim-out writes the fitted simulation config, which hrl eval
// --sim-config reads: the identified parameters flow on.
using SysIdCli = hrlq::testing::CliTest;
TEST_F(SysIdCli, TheFittedSimConfigIsASimConfig) {
  const std::string sample = Source("analysis/replay/samples/synthetic_run");
  const auto fit = Hrl("sysid --robot-log " + sample + "/robot_log.pb --params strength --fit-end 0.6 --test-end 0.9 " +
                       "--iterations 2 --preset v1 --out " + Path("result.yaml") + " --sim-out " + Path("fitted.yaml"));
  ASSERT_EQ(fit.status, 0) << fit.err;
  const SimOptions fitted = LoadSimOptions(Path("fitted.yaml"));
  const std::string result = Read(Path("result.yaml"));
  const size_t at = result.find("fitted: ");
  ASSERT_NE(at, std::string::npos) << result;
  EXPECT_NEAR(fitted.motor.strength_ratio, std::stod(result.substr(at + 8)), 1e-5) << result;
  const auto eval = Hrl("eval --policy " + sample + "/policy.json --path " + Source("paths/bend_left.yaml") +
                        " --sim-config " + Path("fitted.yaml"));
  EXPECT_EQ(eval.status, 0) << eval.err;
}

}  // namespace
}  // namespace hrlq::replay
