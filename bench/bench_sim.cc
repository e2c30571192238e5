// Simulation throughput (Google Benchmark). Counters:
//   sim_s_per_s      simulated seconds per wall-clock second, summed over
//                    threads: the real-time factor (per core with 1 thread)
//   physics_steps_per_s, control_steps_per_s
// Benchmarks:
//   BareWorld/<preset>    World::Step only: the same sine gait and episodes as
//                         Environment, tracked by a two-line joint PD (no motor
//                         model, sensors, latency or task), so that the two
//                         differ only by what the environment adds
//   Environment/<preset>  MinitaurSim (DC motor model at every physics step,
//                         sensor history with latency) plus the task's per-step
//                         work (centre of mass, fall check), driving the sine
//                         gait in 5 s episodes, resets and settling included
// Run: bench_sim --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "sim/minitaur_sim.h"
#include "sim/open_loop_gait.h"

using namespace hrlq;

namespace {

const std::vector<std::string> kPresets = {"default", "pybullet", "high_fidelity", "v1"};

void BareWorld(benchmark::State& state) {
  const SimOptions o = SimOptions::Preset(kPresets[state.range(0)]);
  auto model = RobotModel::Create(o.model);
  World w(model, o.physics);
  SineGaitOptions g;
  Vec8 dir;
  for (int k = 0; k < 8; ++k) dir[k] = MinitaurLayout::kMotorDirection[k];
  const int substeps = o.substeps();
  const int64_t settle = std::lround(o.settle_s / o.physics.time_step_s);
  const int64_t episode = settle + std::lround(5.0 / o.physics.time_step_s);
  int64_t steps = 0, in_episode = 0;
  Vec8 target = dir * MinitaurLayout::kResetMotorAngle;
  for (auto _ : state) {
    if (in_episode == episode) {
      w.SetResetPose();
      in_episode = 0;
    }
    if (in_episode >= settle && (in_episode - settle) % substeps == 0)
      target = dir.cwiseProduct(SineGaitCommand(g, (in_episode - settle) * o.physics.time_step_s));
    const Vec8 q = w.MotorJointAngles(), qd = w.MotorJointVelocities();
    w.SetMotorTorques((20.0 * (target - q) - 0.3 * qd).cwiseMax(-3.5).cwiseMin(3.5));
    w.Step();
    ++steps;
    ++in_episode;
  }
  state.counters["physics_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["sim_s_per_s"] = benchmark::Counter(steps * o.physics.time_step_s, benchmark::Counter::kIsRate);
  state.SetLabel(kPresets[state.range(0)]);
}

void Environment(benchmark::State& state) {
  const SimOptions o = SimOptions::Preset(kPresets[state.range(0)]);
  auto model = RobotModel::Create(o.model);
  MinitaurSim sim(model, o);
  sim.Reset();
  SineGaitOptions g;
  int64_t control = 0;
  double com_sum = 0;
  for (auto _ : state) {
    if (sim.time_s() >= 5.0) sim.Reset();
    sim.Step(SineGaitCommand(g, sim.time_s()));
    com_sum += sim.CenterOfMass().x();
    benchmark::DoNotOptimize(sim.HasFallen());
    ++control;
  }
  benchmark::DoNotOptimize(com_sum);
  state.counters["control_steps_per_s"] = benchmark::Counter(static_cast<double>(control), benchmark::Counter::kIsRate);
  state.counters["physics_steps_per_s"] =
      benchmark::Counter(static_cast<double>(control * o.substeps()), benchmark::Counter::kIsRate);
  state.counters["sim_s_per_s"] = benchmark::Counter(control * o.control_period_s, benchmark::Counter::kIsRate);
  state.SetLabel(kPresets[state.range(0)]);
}

}  // namespace

BENCHMARK(BareWorld)->DenseRange(0, 3)->UseRealTime()->MinTime(3.0);
BENCHMARK(Environment)->DenseRange(0, 3)->UseRealTime()->MinTime(3.0);
BENCHMARK(Environment)->Arg(0)->Threads(1)->Threads(2)->UseRealTime()->MinTime(5.0);
BENCHMARK_MAIN();
