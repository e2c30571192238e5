// Cost of the path task's per-step work: projecting the robot's position on
// the path (grid search against brute force) and a whole PathTask::Step.
// Run: build/bench_path [--path FILE]. The *Long variants use a 100 m
// winding path to show that the grid's cost does not grow with the length.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/random.h"
#include "task/path_io.h"
#include "task/path_task.h"

namespace {

std::string g_path_file = "paths/path1.yaml";

const std::shared_ptr<const hrlq::Path>& SharedTestPath() {
  static const auto path = hrlq::LoadPathFile(g_path_file);
  return path;
}
const hrlq::Path& TestPath() { return *SharedTestPath(); }

// A 100 m sine wave, amplitude 2 m, wavelength 20 m (radius >= 5 m), as a
// Catmull-Rom curve through points every 0.5 m.
const hrlq::Path& LongPath() {
  static const auto path = [] {
    hrlq::PathSpec spec;
    spec.width_m = 0.5;
    for (int i = 0; i <= 200; ++i) {
      const double x = 0.5 * i;
      spec.points.emplace_back(x, 2.0 * std::sin(2 * 3.14159265358979323846 * x / 20.0));
    }
    return hrlq::Path::Create(spec, "long path");
  }();
  return *path;
}

// Positions where a robot would be: within half the width of the centreline.
std::vector<Eigen::Vector2d> MakeQueries(const hrlq::Path& path) {
  hrlq::Rng rng(1);
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < 4096; ++i) {
    const double s = rng.Uniform(0, path.Length());
    const double h = path.HeadingAt(s);
    const double lateral = rng.Uniform(-path.half_width_m(), path.half_width_m());
    out.push_back(path.PointAt(s) + lateral * Eigen::Vector2d(-std::sin(h), std::cos(h)));
  }
  return out;
}

void BM_ProjectLong(benchmark::State& state) {
  const auto& path = LongPath();
  static const auto q = MakeQueries(path);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(path.Project(q[i++ & 4095]));
  state.counters["segments"] = path.num_segments();
}
BENCHMARK(BM_ProjectLong);

void BM_ProjectBruteForceLong(benchmark::State& state) {
  const auto& path = LongPath();
  static const auto q = MakeQueries(path);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(path.ProjectBruteForce(q[i++ & 4095]));
}
BENCHMARK(BM_ProjectBruteForceLong);

const std::vector<Eigen::Vector2d>& Queries() {
  static const std::vector<Eigen::Vector2d> q = MakeQueries(TestPath());
  return q;
}

void BM_Project(benchmark::State& state) {
  const auto& path = TestPath();
  const auto& q = Queries();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(path.Project(q[i++ & 4095]));
  }
  state.counters["segments"] = path.num_segments();
}
BENCHMARK(BM_Project);

void BM_ProjectBruteForce(benchmark::State& state) {
  const auto& path = TestPath();
  const auto& q = Queries();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(path.ProjectBruteForce(q[i++ & 4095]));
  }
}
BENCHMARK(BM_ProjectBruteForce);

// A robot walking along the centreline at 0.3 m/s, 6 ms steps.
void BM_PathTaskStep(benchmark::State& state) {
  const auto& path = TestPath();
  hrlq::PathTask task(SharedTestPath());
  double s = 0, t = 0;
  for (auto _ : state) {
    s += 0.3 * 0.006;
    t += 0.006;
    if (s > path.Length() - 0.5) {
      s = 0;
      t = 0;
      task.Reset(path.start().xy);
    }
    benchmark::DoNotOptimize(task.Step(path.PointAt(s), false, t));
    if (task.done()) task.Reset(path.start().xy);
  }
}
BENCHMARK(BM_PathTaskStep);

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--path") g_path_file = argv[i + 1];
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
