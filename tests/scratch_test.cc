#include <gtest/gtest.h>
#include <chrono>
#include "sim/minitaur_sim.h"
#include "sim/open_loop_gait.h"
namespace hrlq {
TEST(Scratch, Speed) {
  SimOptions o;
  o.physics.solver_iterations = 20; o.physics.articulated_warmstarting_factor = 0.85; o.physics.friction_anchors = true;
  auto m = RobotModel::Create(o.model);
  MinitaurSim sim(m, o);
  SineGaitOptions g; g.frequency_hz = 2.0;
  auto t0 = std::chrono::steady_clock::now();
  double simt = 0;
  for (int rep = 0; rep < 4; ++rep) { sim.Reset(); while (sim.time_s() < 5.0) { sim.Step(SineGaitCommand(g, sim.time_s())); } simt += sim.time_s(); }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  printf("rtf=%.1f\n", simt/wall);
}
}
