// Fidelity study: which physics settings are fast enough and still faithful?
//
// Part 1. Every candidate setting runs the same scenarios as a high-fidelity
// reference (1 ms step, 300 solver iterations, residual 1e-9, links as in the
// URDF, double precision): standing still for 5 s, and six open-loop gaits
// for 5 s each. It reports, per setting, the errors against the reference and
// the real-time factor of the full simulation (motor model and sensors at the
// 6 ms control period), and marks the settings that meet every criterion.
//
// Part 2 (with --gaits DIR): turning fidelity against the public simulator.
// DIR holds recordings of the public pybullet Minitaur environment (per 10 ms
// control step: t, the 8 commanded motor angles cmd_<motor>, and the base pose
// base_x, base_y, base_z, roll, pitch, yaw after the step). Each candidate
// physics setting replays every recording's commands with the environment's
// motor model, gains and timing (the pybullet preset's) and is compared with
// the recorded base: heading change and distance in the recording's time, end
// point, fall, and how long the two trajectories stay together. Criteria and
// tables: bench/studies/turning_fidelity.md ("Turning fidelity against the public simulator").
//
//   fidelity_study [--quick] [--starts K] [--only TEXT...] [--csv results/fidelity_study.csv]
//                  [--gaits DIR [--gaits-only] [--gait-csv results/turning_fidelity.csv]]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "control/pmtg.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "sim/minitaur_sim.h"
#include "sim/motor_commands.h"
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

// ---------------------------------------------------------------------------
// Part 2: turning fidelity against the public simulator.

namespace fs = std::filesystem;
using BasePose = std::array<double, 6>;  // x, y, z (m), roll, pitch, yaw (rad)

// One recording of the public environment.
struct Recording {
  std::string name;             // file stem
  std::string gait;             // the stem without its noise suffix (_s1, _n7): recordings of one gait
  double control_period_s = 0;  // s
  std::vector<Vec8> commands;   // per control step, motor convention, rad
  std::vector<BasePose> base;   // after each control step
};

// The stem without a trailing noise-seed suffix "_s<digits>" or "_n<digits>".
std::string GaitOf(const std::string& stem) {
  const size_t u = stem.rfind('_');
  if (u == std::string::npos || u + 2 >= stem.size()) return stem;
  const char k = stem[u + 1];
  const bool digits = std::all_of(stem.begin() + static_cast<std::ptrdiff_t>(u) + 2, stem.end(),
                                  [](char c) { return c >= '0' && c <= '9'; });
  return (k == 's' || k == 'n') && digits ? stem.substr(0, u) : stem;
}

// Reads a recording through the project's CSV reader; throws InputError
// naming the file, line and column.
Recording LoadRecording(const fs::path& file) {
  const std::vector<std::string> pose = {"base_x", "base_y", "base_z", "roll", "pitch", "yaw"};
  std::vector<std::string> cmd;
  for (const auto& m : MotorColumnNames()) cmd.push_back("cmd_" + m.substr(std::string("motor_").size()));
  std::vector<std::string> required = {"t"};
  required.insert(required.end(), cmd.begin(), cmd.end());
  required.insert(required.end(), pose.begin(), pose.end());
  const CsvTable t = ReadNumericCsv(file, required);
  const std::string src = file.string();
  if (t.rows.size() < 2) throw InputError(src, 1, "", "a recording needs at least 2 control steps");
  Recording r;
  r.name = file.stem().string();
  r.gait = GaitOf(r.name);
  const size_t tc = t.Column("t");
  r.control_period_s = t.rows[0][tc];
  if (!(r.control_period_s > 0))
    throw InputError(src, t.line_of_row[0], "t", "the first row is the end of the first control step: t must be > 0");
  for (size_t k = 0; k < t.rows.size(); ++k) {
    const auto& row = t.rows[k];
    const int line = t.line_of_row[k];
    const double expected = static_cast<double>(k + 1) * r.control_period_s;
    if (std::abs(row[tc] - expected) > 1e-6)
      throw InputError(src, line, "t",
                       fmt::format("{} s: control steps must follow each other every {} s (expected {} s)", row[tc],
                                   r.control_period_s, expected));
    Vec8 c;
    for (int m = 0; m < 8; ++m) {
      const std::string& col = cmd[static_cast<size_t>(m)];
      c[m] = row[t.Column(col)];
      if (std::abs(c[m]) > 2 * M_PI)
        throw InputError(src, line, col, fmt::format("motor angle {} rad is outside [-2 pi, 2 pi]", c[m]));
    }
    r.commands.push_back(c);
    BasePose b;
    for (size_t i = 0; i < 6; ++i) b[i] = row[t.Column(pose[i])];
    r.base.push_back(b);
  }
  return r;
}

// What a trajectory did: heading change (unwrapped yaw, from its first row to
// its last), distance and end point (m), fall (the public environment's rule:
// the base's up vector z < 0.85 or its height < 0.13 m at any step).
struct GaitOutcome {
  double heading = 0, distance = 0;
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  bool fell = false;
};

GaitOutcome Outcome(const std::vector<BasePose>& b) {
  GaitOutcome o;
  for (size_t k = 0; k < b.size(); ++k) {
    if (k > 0) o.heading += std::remainder(b[k][5] - b[k - 1][5], 2 * M_PI);
    // R = Rz(yaw) Ry(pitch) Rx(roll): the up vector's z is cos(pitch) cos(roll).
    o.fell |= b[k][2] < 0.13 || std::cos(b[k][3]) * std::cos(b[k][4]) < 0.85;
  }
  o.end = Eigen::Vector2d(b.back()[0], b.back()[1]);
  o.distance = (o.end - Eigen::Vector2d(b[0][0], b[0][1])).norm();
  return o;
}

// The criteria for one recording (bench/studies/turning_fidelity.md): heading change within
// max(0.1 rad, 30%) of the public environment's, distance within 20%, and the
// same fall verdict.
bool Matches(const GaitOutcome& ours, const GaitOutcome& ref) {
  return std::abs(ours.heading - ref.heading) <= std::max(0.1, 0.3 * std::abs(ref.heading)) &&
         std::abs(ours.distance - ref.distance) <= 0.2 * ref.distance && ours.fell == ref.fell;
}

struct ReplayResult {
  GaitOutcome outcome;
  // Time until our base is first 1 cm (horizontally) or 0.01 rad of heading
  // away from the recorded one: how long the trajectories stay together.
  double together_s = 0;
  double early_xy_rms = 0;    // m, horizontal position error over the first second
  double early_tilt_rms = 0;  // rad, roll and pitch error over the first second
  double sim_seconds = 0;
};

ReplayResult Replay(const std::shared_ptr<const RobotModel>& model, const SimOptions& o, const Recording& r) {
  MinitaurSim sim(model, o);
  sim.Reset();
  std::vector<BasePose> ours;
  ours.reserve(r.commands.size());
  for (const Vec8& c : r.commands) {
    sim.Step(c);
    const Eigen::Vector3d p = sim.TrueBase().position;
    const Eigen::Vector3d rpy = sim.TrueRollPitchYaw();
    ours.push_back({p.x(), p.y(), p.z(), rpy[0], rpy[1], rpy[2]});
  }
  ReplayResult res;
  res.outcome = Outcome(ours);
  res.sim_seconds = sim.time_s();
  const size_t first_second = std::min(ours.size(), static_cast<size_t>(std::lround(1.0 / r.control_period_s)));
  bool apart = false;
  for (size_t k = 0; k < ours.size(); ++k) {
    const double xy = std::hypot(ours[k][0] - r.base[k][0], ours[k][1] - r.base[k][1]);
    const double yaw = std::abs(std::remainder(ours[k][5] - r.base[k][5], 2 * M_PI));
    if (!apart && (xy > 0.01 || yaw > 0.01)) {
      apart = true;
      res.together_s = static_cast<double>(k) * r.control_period_s;
    }
    if (k < first_second) {
      res.early_xy_rms += xy * xy;
      res.early_tilt_rms += std::pow(ours[k][3] - r.base[k][3], 2) + std::pow(ours[k][4] - r.base[k][4], 2);
    }
  }
  if (!apart) res.together_s = static_cast<double>(ours.size()) * r.control_period_s;
  res.early_xy_rms = std::sqrt(res.early_xy_rms / static_cast<double>(first_second));
  res.early_tilt_rms = std::sqrt(res.early_tilt_rms / (2.0 * static_cast<double>(first_second)));
  return res;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// The candidate settings of part 2: each candidate's physics, model and
// settling, with the public environment's motor model, gains, latencies and
// 10 ms control step (the pybullet preset's), as the recordings were made.
std::vector<Candidate> GaitCandidates() {
  const SimOptions env = SimOptions::Preset("pybullet");
  auto at_env = [&env](SimOptions o) {
    o.motor = env.motor;
    o.sensors = env.sensors;
    o.control_period_s = env.control_period_s;
    return o;
  };
  std::vector<Candidate> c;
  c.push_back({"pybullet preset before this study", SimOptions::WithV1Contact(env)});
  c.push_back({"pybullet preset", env});
  // One lever at a time back to what it was.
  auto lever = [&](const std::string& name, const std::function<void(SimOptions*)>& change) {
    SimOptions o = env;
    change(&o);
    c.push_back({"pybullet preset, " + name, o});
  };
  lever("friction cone on", [](SimOptions* o) { o->physics.cone_friction = true; });
  lever("no self-collision", [](SimOptions* o) { o->physics.self_collision = false; });
  lever("plane ground", [](SimOptions* o) { o->physics.ground_shape = GroundShape::kPlane; });
  lever("no body damping", [](SimOptions* o) { o->physics.body_damping = 0; });
  lever("inertia collision_shapes", [](SimOptions* o) { o->model.inertia = InertiaSource::kCollisionShapes; });
  lever("settling 0.5 s", [](SimOptions* o) { o->settle_s = 0.5; });
  lever("merged fixed links", [](SimOptions* o) { o->model.merge_fixed_links = true; });
  lever("merged fixed links, no self-collision", [](SimOptions* o) {
    o->model.merge_fixed_links = true;
    o->physics.self_collision = false;
  });
  const SimOptions v1 = SimOptions::Preset("v1");
  c.push_back({"v1 (the defaults before this study)", at_env(v1)});
  SimOptions v1_cone = v1;
  v1_cone.physics.cone_friction = false;
  c.push_back({"v1, no friction cone", at_env(v1_cone)});
  SimOptions v1_cone_box = v1_cone;
  v1_cone_box.physics.ground_shape = GroundShape::kBox;
  c.push_back({"v1, no friction cone, ground box", at_env(v1_cone_box)});
  SimOptions v1_all = v1_cone;  // and the rest of what the pybullet preset changed
  v1_all.physics.self_collision = env.physics.self_collision;
  v1_all.physics.body_damping = env.physics.body_damping;
  v1_all.physics.ground_shape = env.physics.ground_shape;
  v1_all.model.inertia = env.model.inertia;
  v1_all.settle_s = env.settle_s;
  c.push_back({"v1 + pybullet's contact, body and reset", at_env(v1_all)});
  SimOptions v1_all_no_sc = v1_all;
  v1_all_no_sc.physics.self_collision = false;
  c.push_back({"v1 + pybullet's contact, body and reset, no self-collision", at_env(v1_all_no_sc)});
  c.push_back({"defaults", at_env(SimOptions())});
  return c;
}

// Runs part 2; returns the process exit status.
int RunGaitStudy(const fs::path& dir, const std::vector<std::string>& only, const std::string& csv) {
  if (!fs::is_directory(dir)) {
    fmt::print(stderr, "fidelity_study: --gaits {}: not a folder\n", dir.string());
    return 2;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    fmt::print(stderr, "fidelity_study: --gaits {}: no .csv recordings in it\n", dir.string());
    return 2;
  }
  std::vector<Recording> recs;
  try {
    for (const auto& f : files) recs.push_back(LoadRecording(f));
  } catch (const InputError& e) {
    fmt::print(stderr, "fidelity_study: {}\n", e.what());
    return 2;
  }
  std::vector<Candidate> cands = GaitCandidates();
  if (!only.empty()) {
    std::vector<Candidate> kept;
    for (const auto& c : cands)
      if (std::any_of(only.begin(), only.end(),
                      [&](const std::string& o) { return c.name.find(o) != std::string::npos; }))
        kept.push_back(c);
    cands = std::move(kept);
    if (cands.empty()) {
      fmt::print(stderr, "fidelity_study: --only: no gait-study candidate's name contains any of the texts given\n");
      return 2;
    }
  }
  for (const auto& r : recs)
    if (std::abs(r.control_period_s - cands.front().options.control_period_s) > 1e-9) {
      fmt::print(stderr, "fidelity_study: {}: recorded every {} s; the replay steps every {} s\n", r.name,
                 r.control_period_s, cands.front().options.control_period_s);
      return 2;
    }

  // The public environment against itself: each recording against another
  // recording of its gait (its other noise seed), under the same criteria.
  std::vector<GaitOutcome> ref;
  for (const auto& r : recs) ref.push_back(Outcome(r.base));
  int self_matches = 0, self_pairs = 0;
  for (size_t i = 0; i < recs.size(); ++i)
    for (size_t j = 0; j < recs.size(); ++j)
      if (j != i && recs[j].gait == recs[i].gait) {
        ++self_pairs;
        self_matches += Matches(ref[j], ref[i]);
        break;
      }
  fmt::print(
      "\nturning fidelity: {} recordings in {}; the public simulator matches its own other recording of a gait on {} "
      "of {}\n",
      recs.size(), dir.filename().string(), self_matches, self_pairs);

  std::ostringstream out;
  CsvWriter w(out,
              {"setting", "recording", "heading_ref_rad", "heading_rad", "distance_ref_m", "distance_m", "end_x_ref_m",
               "end_y_ref_m", "end_x_m", "end_y_m", "fell_ref", "fell", "together_s", "early_xy_rms_m",
               "early_tilt_rms_rad", "match"},
              CsvWriter::Text::kQuoted);
  std::string table =
      "| setting | RTF | recordings matched | median heading err rad | median distance err % | median time together "
      "s | pass |\n|---|---|---|---|---|---|---|\n";
  std::vector<std::string> gaits;
  for (const auto& r : recs)
    if (std::find(gaits.begin(), gaits.end(), r.gait) == gaits.end()) gaits.push_back(r.gait);
  for (const auto& c : cands) {
    auto model = RobotModel::Create(c.options.model);
    std::vector<ReplayResult> res;
    double sim_s = 0;
    const double t0 = Now();
    for (const auto& r : recs) {
      res.push_back(Replay(model, c.options, r));
      sim_s += res.back().sim_seconds;
    }
    const double rtf = sim_s / (Now() - t0);
    int matches = 0;
    std::vector<double> head_err, dist_err, together;
    for (size_t i = 0; i < recs.size(); ++i) {
      const GaitOutcome& o = res[i].outcome;
      const bool m = Matches(o, ref[i]);
      matches += m;
      head_err.push_back(std::abs(o.heading - ref[i].heading));
      dist_err.push_back(100 * std::abs(o.distance - ref[i].distance) / ref[i].distance);
      together.push_back(res[i].together_s);
      w.Row({c.name, recs[i].name, ref[i].heading, o.heading, ref[i].distance, o.distance, ref[i].end.x(),
             ref[i].end.y(), o.end.x(), o.end.y(), ref[i].fell ? 1 : 0, o.fell ? 1 : 0, res[i].together_s,
             res[i].early_xy_rms, res[i].early_tilt_rms, m ? 1 : 0});
    }
    // Per gait: means over its recordings and their spread (max - min).
    fmt::print("\n{} (RTF {:.1f})\n  {:<16} {:>17} {:>17} {:>17} {:>8}\n", c.name, rtf, "gait", "heading pub/ours",
               "distance pub/ours", "spread pub/ours", "falls");
    for (const auto& g : gaits) {
      std::vector<double> hp, ho, dp, dq;
      int fp = 0, fo = 0;
      for (size_t i = 0; i < recs.size(); ++i) {
        if (recs[i].gait != g) continue;
        hp.push_back(ref[i].heading);
        ho.push_back(res[i].outcome.heading);
        dp.push_back(ref[i].distance);
        dq.push_back(res[i].outcome.distance);
        fp += ref[i].fell;
        fo += res[i].outcome.fell;
      }
      auto mean = [](const std::vector<double>& v) {
        double x = 0;
        for (double e : v) x += e;
        return x / static_cast<double>(v.size());
      };
      auto spread = [](const std::vector<double>& v) {
        return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
      };
      fmt::print("  {:<16} {:>+7.2f} / {:>+7.2f} {:>7.2f} / {:>7.2f} {:>7.2f} / {:>7.2f} {:>5}/{}\n", g, mean(hp),
                 mean(ho), mean(dp), mean(dq), spread(hp), spread(ho), fp, fo);
    }
    const bool pass = matches >= self_matches;
    fmt::print(
        "  matched {} of {} recordings (the public simulator itself: {}); median heading error {:.3f} rad, distance "
        "error {:.1f}%, together {:.2f} s: {}\n",
        matches, recs.size(), self_matches, Median(head_err), Median(dist_err), Median(together),
        pass ? "PASS" : "fail");
    table += fmt::format("| {} | {:.1f} | {} / {} | {:.3f} | {:.1f} | {:.2f} | {} |\n", c.name, rtf, matches,
                         recs.size(), Median(head_err), Median(dist_err), Median(together), pass ? "yes" : "no");
    std::fflush(stdout);
  }
  fmt::print("\n{}", table);
  WriteFileAtomic(csv, out.str());
  fmt::print("\nwrote {}\n", csv);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fidelity and speed of physics settings against a high-fidelity reference"};
  bool quick = false;
  std::string csv = "results/fidelity_study.csv";
  double duration = 5.0;
  int starts = 5;
  std::vector<std::string> only;
  std::string gaits, gait_csv = "results/turning_fidelity.csv";
  bool gaits_only = false;
  app.add_flag("--quick", quick, "fewer candidates");
  app.add_option("--gaits", gaits,
                 "folder of recordings of the public simulator to replay (part 2, turning fidelity; skipped without)");
  app.add_flag("--gaits-only", gaits_only, "run only part 2 (needs --gaits)");
  app.add_option("--gait-csv", gait_csv, "CSV output of part 2");
  app.add_option("--only", only,
                 "run only the candidates whose name contains one of these texts (the reference always runs)");
  app.add_option("--csv", csv, "CSV output");
  app.add_option("--duration", duration, "seconds per scenario")->check(CLI::Range(1.0, 60.0));
  app.add_option("--starts", starts, "start headings per gait")->check(CLI::Range(1, 50));
  CLI11_PARSE(app, argc, argv);
  if (gaits_only && gaits.empty()) {
    fmt::print(stderr, "fidelity_study: --gaits-only needs --gaits DIR\n");
    return 2;
  }
  if (gaits_only) return RunGaitStudy(gaits, only, gait_csv);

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
  // Numerics only: the physical model of the defaults (part 2 compares models).
  pyb.physics.self_collision = SimOptions().physics.self_collision;
  pyb.physics.body_damping = SimOptions().physics.body_damping;
  pyb.physics.ground_shape = SimOptions().physics.ground_shape;
  pyb.physics.cone_friction = SimOptions().physics.cone_friction;
  pyb.model.inertia = SimOptions().model.inertia;
  pyb.settle_s = SimOptions().settle_s;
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
  if (gaits.empty()) {
    fmt::print(
        "\nturning fidelity (part 2) skipped: give --gaits DIR, a folder of recordings of the public simulator "
        "(bench/studies/turning_fidelity.md)\n");
    return 0;
  }
  return RunGaitStudy(gaits, only, gait_csv);
}
