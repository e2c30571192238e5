// Fidelity study: which physics settings are fast enough and still faithful?
//
// Every candidate setting runs the same scenarios as a high-fidelity
// reference (1 ms step, 300 solver iterations, residual 1e-9, links as in the
// URDF, double precision): standing still for 5 s, and four open-loop sine
// gaits for 5 s each. It reports, per setting, the errors against the
// reference and the real-time factor of the full simulation (motor model and
// sensors at the 6 ms control period), and marks the settings that meet every
// criterion (see bench/README.md for the criteria and the table).
//
//   fidelity_study [--quick] [--csv results/fidelity_study.csv]
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>

#include "core/atomic_file.h"
#include "sim/minitaur_sim.h"
#include "sim/open_loop_gait.h"

using namespace hrlq;

namespace {

struct GaitResult {
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();  // m
  double heading_change = 0;                               // rad
  double mean_gap = 0, max_gap = 0;                        // m
  bool fell = false;
};

struct Scores {
  double stand_height = 0, stand_drift = 0, stand_gap = 0;
  std::vector<GaitResult> gaits;
  double seconds = 0;      // wall time of all scenarios
  double sim_seconds = 0;  // simulated time (control steps) of all scenarios
};

std::vector<SineGaitOptions> Gaits() {
  std::vector<SineGaitOptions> g(4);
  g[0].frequency_hz = 1.5;
  g[1].frequency_hz = 2.0;
  g[2].frequency_hz = 2.0;
  g[2].turn_bias = 0.3;
  g[3].frequency_hz = 2.5;
  g[3].turn_bias = -0.2;
  return g;
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Scores RunAll(const SimOptions& o, double duration_s) {
  Scores s;
  auto model = RobotModel::Create(o.model);
  MinitaurSim sim(model, o);
  const double t0 = Now();
  // Standing.
  sim.Reset();
  const Eigen::Vector3d p0 = sim.TrueBase().position;
  double h = 0;
  int nh = 0;
  const Vec8 hold = Vec8::Constant(MinitaurLayout::kResetMotorAngle);
  while (sim.time_s() < duration_s - 1e-9) {
    sim.Step(hold);
    if (sim.time_s() > duration_s - 1.0) {
      h += sim.TrueBase().position.z();
      ++nh;
    }
    s.stand_gap = std::max(s.stand_gap, sim.world().LoopClosureError());
  }
  s.sim_seconds += sim.time_s();
  s.stand_height = h / std::max(nh, 1);
  s.stand_drift = (sim.TrueBase().position - p0).head<2>().norm();
  // Gaits.
  for (const auto& g : Gaits()) {
    sim.Reset();
    GaitResult r;
    const Eigen::Vector2d start = sim.TrueBase().position.head<2>();
    const double yaw0 = sim.TrueRollPitchYaw()[2];
    double yaw_prev = yaw0, unwrapped = 0;
    int n = 0;
    while (sim.time_s() < duration_s - 1e-9) {
      sim.Step(SineGaitCommand(g, sim.time_s()));
      const double yaw = sim.TrueRollPitchYaw()[2];
      unwrapped += std::remainder(yaw - yaw_prev, 2 * M_PI);
      yaw_prev = yaw;
      const double gap = sim.world().LoopClosureError();
      r.mean_gap += gap;
      r.max_gap = std::max(r.max_gap, gap);
      r.fell |= sim.HasFallen();
      ++n;
    }
    s.sim_seconds += sim.time_s();
    r.mean_gap /= n;
    r.displacement = sim.TrueBase().position.head<2>() - start;
    r.heading_change = unwrapped;
    s.gaits.push_back(r);
  }
  s.seconds = Now() - t0;
  return s;
}

struct Candidate {
  std::string name;
  SimOptions options;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fidelity and speed of physics settings against a high-fidelity reference"};
  bool quick = false;
  std::string csv = "results/fidelity_study.csv";
  double duration = 5.0;
  app.add_flag("--quick", quick, "fewer candidates");
  app.add_option("--csv", csv, "CSV output");
  app.add_option("--duration", duration, "seconds per scenario")->check(CLI::Range(1.0, 60.0));
  CLI11_PARSE(app, argc, argv);

  std::vector<Candidate> cands;
  const SimOptions hf = SimOptions::Preset("high_fidelity");
  {
    SimOptions o = hf;
    o.physics.time_step_s = 0.0005;
    cands.push_back({"floor: 0.5 ms, 300 it", o});
    SimOptions m = hf;
    m.model.merge_fixed_links = true;
    cands.push_back({"HF merged", m});
    SimOptions p = SimOptions::Preset("pybullet");
    p.control_period_s = 0.006;  // same control as everyone; keeps the comparison about physics
    p.motor = SimOptions().motor;
    p.sensors = SimOptions().sensors;
    cands.push_back({"pybullet build: 26 links, 2 ms, 60 it", p});
  }
  auto add = [&](double dt, int it, double warm, bool anchors, double loop_erp) {
    SimOptions o;
    o.physics.time_step_s = dt;
    o.physics.solver_iterations = it;
    o.physics.articulated_warmstarting_factor = warm;
    o.physics.friction_anchors = anchors;
    o.physics.loop_erp = loop_erp;
    cands.push_back({fmt::format("{:g} ms, {} it{}{}{}", dt * 1e3, it, warm > 0 ? ", warm" : "",
                                 anchors ? ", anchors" : "",
                                 loop_erp != 0.2 ? fmt::format(", loop erp {:g}", loop_erp) : ""),
                     o});
  };
  // Baseline levers without friction anchors (as pybullet).
  for (double dt : {0.001, 0.002, 0.003, 0.006})
    for (int it : {10, 30, 60}) add(dt, it, 0.0, false, 0.2);
  // With friction anchors, warm starting and loop ERP.
  const std::vector<int> iters = quick ? std::vector<int>{20, 30} : std::vector<int>{15, 20, 30, 40, 60};
  for (double dt : {0.002, 0.003})
    for (int it : iters)
      for (double warm : {0.0, 0.85})
        for (double erp : {0.2, 0.5}) add(dt, it, warm, true, erp);
  for (int it : {30, 60}) add(0.006, it, 0.85, true, 0.5);
  {
    SimOptions o;
    o.physics.time_step_s = 0.003;
    o.physics.solver_iterations = 30;
    o.physics.articulated_warmstarting_factor = 0.85;
    o.physics.friction_anchors = true;
    o.model.ground_contact = GroundContact::kLowerLegs;
    cands.push_back({"3 ms, 30 it, warm, anchors, feet-only contact", o});
  }

  fmt::print("reference: high fidelity (1 ms, 300 it, residual 1e-9, 26 links)\n");
  const Scores ref = RunAll(hf, duration);
  const double ref_rtf = ref.sim_seconds / ref.seconds;

  // Errors. Relative for magnitudes; heading judged against 1 rad (a relative
  // error on a near-zero heading change means nothing); drift against 1 cm.
  std::string table =
      "| setting | RTF | height err % | drift mm | stand gap mm | gait pos err % | gait heading err % | gait gap mean/max mm | fell | pass |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  std::string out = "setting,rtf,height_err_pct,drift_mm,stand_gap_mm,pos_err_pct,heading_err_pct,gap_mean_mm,gap_max_mm,fell,pass\n";
  auto row = [&](const std::string& name, const Scores& s, bool is_ref) {
    const double rtf = s.sim_seconds / s.seconds;
    const double h_err = 100 * std::abs(s.stand_height - ref.stand_height) / ref.stand_height;
    double pos = 0, head = 0, gmean = 0, gmax = 0;
    bool fell = false;
    for (size_t i = 0; i < s.gaits.size(); ++i) {
      const auto& g = s.gaits[i];
      const auto& r = ref.gaits[i];
      pos += 100 * (g.displacement - r.displacement).norm() / r.displacement.norm();
      head += 100 * std::abs(g.heading_change - r.heading_change) / std::max(1.0, std::abs(r.heading_change));
      gmean += g.mean_gap;
      gmax = std::max(gmax, g.max_gap);
      fell |= g.fell;
    }
    const double n = static_cast<double>(s.gaits.size());
    pos /= n;
    head /= n;
    gmean /= n;
    const bool pass = h_err <= 5 && s.stand_drift <= 0.01 && pos <= 5 && head <= 5 && !fell;
    table += fmt::format("| {} | {:.1f} | {:.2f} | {:.1f} | {:.2f} | {:.1f} | {:.1f} | {:.2f} / {:.2f} | {} | {} |\n", name, rtf,
                         h_err, 1e3 * s.stand_drift, 1e3 * s.stand_gap, pos, head, 1e3 * gmean, 1e3 * gmax, fell ? "yes" : "no",
                         is_ref ? "reference" : (pass ? "yes" : "no"));
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", name, rtf, h_err, 1e3 * s.stand_drift,
                       1e3 * s.stand_gap, pos, head, 1e3 * gmean, 1e3 * gmax, fell ? 1 : 0, pass ? 1 : 0);
    fmt::print("  {:<42} RTF {:6.1f}  pos err {:5.1f}%  heading err {:5.1f}%  height err {:.2f}%  drift {:.1f} mm  gap {:.2f} mm  {}\n",
               name, rtf, pos, head, h_err, 1e3 * s.stand_drift, 1e3 * gmax, is_ref ? "" : (pass ? "PASS" : "fail"));
    std::fflush(stdout);
  };
  row("high fidelity (reference)", ref, true);
  (void)ref_rtf;
  for (const auto& c : cands) row(c.name, RunAll(c.options, duration), false);
  fmt::print("\n{}", table);
  WriteFileAtomic(csv, out);
  fmt::print("\nwrote {}\n", csv);
  return 0;
}
