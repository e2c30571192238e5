// Cost of the policy side of one low-level step: the latent policy's low level
// (normalisation, 16 x 16 linear map) plus PMTG (4 phase integrators, the TG
// shapes, residuals, leg model), and of one high-level decision. Run:
//   build/bench_policy --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include "control/hierarchical_policy.h"
#include "core/random.h"

namespace hrlq {
namespace {

HierarchicalPolicy RandomLatentPolicy(int k) {
  PolicySpec spec;
  spec.latent_dim = k;
  HierarchicalPolicy p(spec);
  Rng rng(1);
  Eigen::VectorXd theta(p.NumParameters());
  for (int i = 0; i < theta.size(); ++i) theta[i] = 0.1 * rng.Normal();
  p.SetParameters(theta);
  return p;
}

ObsNormalisation SomeNormalisation() {
  ObsNormalisation n{Eigen::VectorXd::Constant(kObsStatsDim, 0.1), Eigen::VectorXd::Constant(kObsStatsDim, 0.7)};
  return n;
}

PolicyObservation SomeObservation() {
  PolicyObservation o;
  o.x_m = 1.2;
  o.y_m = -0.4;
  o.yaw_rad = 0.3;
  o.imu << 0.02, -0.03, 0.4, -0.2;
  return o;
}

void BM_LatentLowLevelPlusPmtg(benchmark::State& state) {
  const HierarchicalPolicy p = RandomLatentPolicy(static_cast<int>(state.range(0)));
  PolicyState s = p.NewState(SomeNormalisation());
  p.SetCommand(&s, Eigen::VectorXd::Constant(p.spec().CommandDim(), 0.3));
  PolicyObservation o = SomeObservation();
  for (auto _ : state) {
    o.imu[0] += 1e-9;  // a changing input
    const LowLevelAction a = p.Act(o, &s);
    benchmark::DoNotOptimize(a.motor_angles().data());
  }
}
BENCHMARK(BM_LatentLowLevelPlusPmtg)->Arg(4)->Arg(16);

void BM_PmtgOnly(benchmark::State& state) {
  const Pmtg pmtg{PmtgOptions{}};
  PmtgState s = pmtg.InitialState();
  Vec16 u = Vec16::Constant(0.1);
  for (auto _ : state) {
    u[0] += 1e-9;
    const PmtgOutput out = pmtg.Step(u, &s);
    benchmark::DoNotOptimize(out.motor_angles.data());
  }
}
BENCHMARK(BM_PmtgOnly);

void BM_LatentHighLevelDecide(benchmark::State& state) {
  const HierarchicalPolicy p = RandomLatentPolicy(4);
  PolicyState s = p.NewState(SomeNormalisation());
  PolicyObservation o = SomeObservation();
  for (auto _ : state) {
    o.x_m += 1e-9;
    const HighLevelDecision d = p.Decide(o, &s);
    benchmark::DoNotOptimize(d.duration_steps);
  }
}
BENCHMARK(BM_LatentHighLevelDecide);

// Algorithm 1's inner body as a rollout calls it (decisions included).
void BM_LatentStep(benchmark::State& state) {
  const HierarchicalPolicy p = RandomLatentPolicy(4);
  PolicyState s = p.NewState(SomeNormalisation());
  PolicyObservation o = SomeObservation();
  for (auto _ : state) {
    o.imu[1] += 1e-9;
    const PolicyStep step = p.Step(o, &s);
    benchmark::DoNotOptimize(step.action.motor_angles().data());
  }
}
BENCHMARK(BM_LatentStep);

}  // namespace
}  // namespace hrlq

BENCHMARK_MAIN();
