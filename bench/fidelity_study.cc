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
//   fidelity_study [--quick] [--starts K] [--only TEXT...] [--csv results/fidelity_study.csv]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "control/pmtg.h"
#include "core/atomic_file.h"
#include "core/csv.h"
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

// The open-loop gaits of the study: three sine trots of the built-in gait
// (straight and turning both ways) and three gaits of the PMTG trajectory
// generators that the policies modulate (their default trot, and steering by a
// left/right intensity difference), each with fixed generator inputs.
struct Gait {
  std::string name;
  std::function<Vec8(double t, PmtgState* tg)> command;
};

std::vector<Gait> Gaits(const Pmtg& pmtg) {
  std::vector<Gait> g;
  for (auto [f, bias] : std::vector<std::pair<double, double>>{{2.0, 0.0}, {2.0, 0.3}, {2.5, -0.2}}) {
    SineGaitOptions o;
    o.frequency_hz = f;
    o.turn_bias = bias;
    g.push_back(
        {fmt::format("sine {:g} Hz bias {:g}", f, bias), [o](double t, PmtgState*) { return SineGaitCommand(o, t); }});
  }
  for (double steer : {0.0, 0.5, -0.5}) {
    Vec16 u = Vec16::Zero();
    // Outputs 12..15: intensities of legs 0..3 (FL, BL, FR, BR); more
    // intensity on one side lengthens its strides and turns the robot away.
    u.segment<2>(12).setConstant(steer);
    u.segment<2>(14).setConstant(-steer);
    g.push_back({fmt::format("pmtg steer {:g}", steer),
                 [&pmtg, u](double, PmtgState* tg) { return pmtg.Step(u, tg).motor_angles; }});
  }
  return g;
}

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// `start_offset` shifts every start heading (rad): a disjoint set of starts,
// to measure how much the gait scores move with the sample of starts alone.
Scores RunAll(const SimOptions& o, double duration_s, int starts, double start_offset = 0) {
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
  // Gaits: each from `starts` start headings a hundredth of a radian apart.
  // Open-loop gaits are chaotic (a change in the last digit moves a 5 s walk
  // by centimetres), so a setting is judged by the mean over these starts, in
  // the robot's start frame: chaos averages out, a systematic bias does not.
  const Pmtg pmtg(PmtgOptions::PerLegDefaults());
  for (const auto& g : Gaits(pmtg)) {
    GaitResult r;
    int n = 0;
    for (int k = 0; k < starts; ++k) {
      const double yaw_start = start_offset + 0.01 * (k - (starts - 1) / 2.0);
      sim.Reset(0, 0, yaw_start);
      PmtgState tg = pmtg.InitialState();
      const Eigen::Vector2d start = sim.TrueBase().position.head<2>();
      const double yaw0 = sim.TrueRollPitchYaw()[2];
      double yaw_prev = yaw0, unwrapped = 0;
      while (sim.time_s() < duration_s - 1e-9) {
        sim.Step(g.command(sim.time_s(), &tg));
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
      const Eigen::Vector2d d = sim.TrueBase().position.head<2>() - start;
      r.displacement += Eigen::Rotation2Dd(-yaw0) * d / starts;
      r.heading_change += unwrapped / starts;
    }
    r.mean_gap /= n;
    s.gaits.push_back(r);
  }
  s.seconds = Now() - t0;
  return s;
}

struct Candidate {
  std::string name;
  SimOptions options;
  double start_offset = 0;  // rad, see RunAll
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fidelity and speed of physics settings against a high-fidelity reference"};
  bool quick = false;
  std::string csv = "results/fidelity_study.csv";
  double duration = 5.0;
  int starts = 5;
  std::vector<std::string> only;
  app.add_flag("--quick", quick, "fewer candidates");
  app.add_option("--only", only,
                 "run only the candidates whose name contains one of these texts (the reference always runs)");
  app.add_option("--csv", csv, "CSV output");
  app.add_option("--duration", duration, "seconds per scenario")->check(CLI::Range(1.0, 60.0));
  app.add_option("--starts", starts, "start headings per gait")->check(CLI::Range(1, 50));
  CLI11_PARSE(app, argc, argv);

  std::vector<Candidate> cands;
  const SimOptions hf = SimOptions::Preset("high_fidelity");
  {
    SimOptions o = hf;
    o.physics.time_step_s = 0.0005;
    cands.push_back({"floor: HF at 0.5 ms", o});
    // The same physics as the reference from start headings half-way between
    // its own: the noise of the gait scores from the sample of starts alone.
    cands.push_back({"noise: HF from other start headings", hf, 0.005});
  }
  // One lever at a time, from pybullet's build (26 links, 2 ms, 60 it).
  SimOptions pyb = SimOptions::Preset("pybullet");
  pyb.control_period_s = 0.006;  // everyone at the paper's 6 ms control period
  pyb.motor = SimOptions().motor;
  pyb.sensors = SimOptions().sensors;
  cands.push_back({"pybullet build: 26 links, 2 ms, 60 it", pyb});
  SimOptions lever = pyb;
  lever.model.merge_fixed_links = true;
  cands.push_back({"+ merged fixed links (16 links)", lever});
  lever.physics.friction_anchors = true;
  cands.push_back({"+ friction anchors", lever});
  lever.physics.articulated_warmstarting_factor = 0.85;
  cands.push_back({"+ contact warm start 0.85", lever});
  lever.physics.planar_loops = true;
  cands.push_back({"+ planar loop rows", lever});
  auto add = [&](double dt, int it, double erp) {
    SimOptions o;  // merged, anchors, warm start, planar loops
    o.physics.time_step_s = dt;
    o.physics.solver_iterations = it;
    o.physics.loop_erp = erp;
    cands.push_back({fmt::format("{:g} ms, {} it, loop erp {:g}", dt * 1e3, it, erp), o});
  };
  if (quick) {
    // The neighbourhood of the defaults (2 ms, 20 it).
    for (int it : {15, 20, 30}) add(0.002, it, 0.2);
    for (int it : {20, 30}) add(0.003, it, 0.2);
  } else {
    add(0.001, 20, 0.2);
    for (double dt : {0.002, 0.003})
      for (int it : {10, 15, 20, 30})
        for (double erp : {0.2, 0.5}) add(dt, it, erp);
    for (int it : {30, 60}) add(0.006, it, 0.5);
  }
  {
    SimOptions o;
    o.model.ground_contact = GroundContact::kLowerLegs;
    cands.push_back({"defaults, feet-only ground contact", o});
    SimOptions a;
    a.model.ground_contact = GroundContact::kAll;
    cands.push_back({"defaults, every body touches the ground", a});
    SimOptions r;
    r.physics.soft_contact = false;
    cands.push_back({"defaults, rigid contact", r});
  }

  if (!only.empty()) {
    std::vector<Candidate> kept;
    for (const auto& c : cands)
      for (const auto& o : only)
        if (c.name.find(o) != std::string::npos) {
          kept.push_back(c);
          break;
        }
    if (kept.empty()) {
      fmt::print(stderr, "fidelity_study: --only: no candidate's name contains any of the texts given\n");
      return 2;
    }
    cands = std::move(kept);
  }

  fmt::print("reference: high fidelity (1 ms, 300 it, residual 1e-9, 26 links)\n");
  const Scores ref = RunAll(hf, duration, starts);
  const double ref_rtf = ref.sim_seconds / ref.seconds;

  // Errors. Relative for magnitudes; heading judged against 1 rad (a relative
  // error on a near-zero heading change means nothing); drift against 1 cm.
  std::string table =
      "| setting | RTF | height err % | drift mm | stand gap mm | gait pos err % | gait heading err % | gait gap "
      "mean/max mm | fell | pass |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream out;
  // Setting names hold commas ("2 ms, 60 it"): every one is quoted.
  CsvWriter w(out,
              {"setting", "rtf", "height_err_pct", "drift_mm", "stand_gap_mm", "pos_err_pct", "heading_err_pct",
               "gap_mean_mm", "gap_max_mm", "fell", "pass"},
              CsvWriter::Text::kQuoted);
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
    // Loop closure against the lower leg's 0.2 m: mean gap <= 0.5 % (1 mm),
    // largest gap <= 5 % (10 mm).
    const bool pass =
        h_err <= 5 && s.stand_drift <= 0.01 && pos <= 5 && head <= 5 && !fell && gmean <= 0.001 && gmax <= 0.010;
    table += fmt::format("| {} | {:.1f} | {:.2f} | {:.1f} | {:.2f} | {:.1f} | {:.1f} | {:.2f} / {:.2f} | {} | {} |\n",
                         name, rtf, h_err, 1e3 * s.stand_drift, 1e3 * s.stand_gap, pos, head, 1e3 * gmean, 1e3 * gmax,
                         fell ? "yes" : "no", is_ref ? "reference" : (pass ? "yes" : "no"));
    w.Row({name, rtf, h_err, 1e3 * s.stand_drift, 1e3 * s.stand_gap, pos, head, 1e3 * gmean, 1e3 * gmax, fell ? 1 : 0,
           pass ? 1 : 0});
    fmt::print(
        "  {:<42} RTF {:6.1f}  pos err {:5.1f}%  heading err {:5.1f}%  height err {:.2f}%  drift {:.1f} mm  gap {:.2f} "
        "mm  {}\n",
        name, rtf, pos, head, h_err, 1e3 * s.stand_drift, 1e3 * gmax, is_ref ? "" : (pass ? "PASS" : "fail"));
    std::fflush(stdout);
  };
  row("high fidelity (reference)", ref, true);
  (void)ref_rtf;
  for (const auto& c : cands) row(c.name, RunAll(c.options, duration, starts, c.start_offset), false);
  fmt::print("\n{}", table);
  WriteFileAtomic(csv, out.str());
  fmt::print("\nwrote {}\n", csv);
  return 0;
}
