// hrl path check FILE: validates a path file and summarises its geometry.
// hrl path unicycle FILE: ARS on the paper's high level over an ideal
// steering low level (learn/unicycle_problem.h): how many updates the path
// needs of the policy class itself.
// hrl path generate --segment ... --out FILE: writes a path file whose
// centreline follows a curvature profile (task/path_design.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/limits.h"
#include "learn/executor.h"
#include "learn/unicycle_problem.h"
#include "task/path_design.h"
#include "task/path_io.h"
#include "task/taut_curve.h"
#include "task/turn_demand.h"

namespace hrlq::cli {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void RegisterPath(CLI::App& app) {
  CLI::App* path = app.add_subcommand("path", "Path files of the path-following task");
  path->require_subcommand(1);
  CLI::App* check =
      path->add_subcommand("check",
                           "Validate a path file (see paths/README.md) and print its geometry; exit status 2 with "
                           "a one-line error if it is invalid");
  auto file = std::make_shared<std::string>();
  auto sweeps = std::make_shared<std::vector<std::string>>();
  check->add_option("FILE", *file, "path file (YAML)")->required();
  check->add_option("--sweep", *sweeps,
                    "a latent or expert sweep's sweep.csv (hrl latent sweep): can that low level's fixed commands, "
                    "held in turn, reach this path's goal within its time limit? (repeatable)");
  auto csv = std::make_shared<std::string>();
  check->add_option("--csv", *csv,
                    "also write the route test of each --sweep to this CSV file, one row per sweep: path, sweep, "
                    "commands, fallen, curvature_min_per_m, curvature_max_per_m, fastest_route_s (inf: no route; "
                    "NaN: every command falls), time_limit_s, verdict (reachable, too_slow, no_route, all_fall)");
  AddRunner(check, [file, sweeps, csv] {
    if (!csv->empty() && sweeps->empty()) throw InputError("--csv", 0, "", "needs at least one --sweep");
    const auto p = LoadPathFile(*file);
    // Read every sweep before computing anything, so that a bad file fails first.
    std::vector<SweepCommands> commands;
    for (const auto& s : *sweeps) commands.push_back(ReadSweepCommands(s));
    const auto& c = p->curvature();
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    std::string out;
    out += fmt::format("file: {}\n", *file);
    out += fmt::format("name: {}\n", p->name());
    if (!p->spec().description.empty()) out += fmt::format("description: {}\n", p->spec().description);
    out += fmt::format("centreline: {} ({} input points)\n",
                       p->spec().kind == CentrelineKind::kPolyline ? "polyline" : "Catmull-Rom curve",
                       p->spec().points.size());
    out += fmt::format("length_m: {:.3f}\n", p->Length());
    out += fmt::format("width_m: {:g}\n", p->width_m());
    out += fmt::format("start: x {:.3f} m, y {:.3f} m, yaw {:.1f} deg\n", p->start().xy.x(), p->start().xy.y(),
                       p->start().yaw_rad * kDeg);
    out += fmt::format("goal: x {:.3f} m, y {:.3f} m\n", p->goal().x(), p->goal().y());
    out += fmt::format("goal_radius_m: {:g}\n", p->goal_radius_m());
    out += fmt::format("time_limit_s: {:g}\n", p->time_limit_s());
    out += fmt::format("samples: {}\n", p->samples().size());
    if (std::isfinite(c.min_radius_m))
      out += fmt::format("min_radius_m: {:.3f} at ({:.3f}, {:.3f})\n", c.min_radius_m, c.min_radius_at.x(),
                         c.min_radius_at.y());
    else
      out += "min_radius_m: inf (straight)\n";
    out += fmt::format("turning_deg: left {:.1f}, right {:.1f}\n", c.left_turn_deg, c.right_turn_deg);
    // How much of that turning the region lets a policy skip (taut_curve.h).
    const TautCurve taut = ComputeTautCurve(*p);
    out += fmt::format("tautest_curve: length {:.3f} m, left {:.1f} deg, right {:.1f} deg, final heading {:.1f} deg\n",
                       taut.length_m, taut.left_turn_deg, taut.right_turn_deg, taut.final_heading_deg);
    // How tight those turns must be (turn_demand.h): the least curvature
    // bounds that still reach the goal, with the radius they mean.
    const TurnDemand demand = ComputeTurnDemand(*p);
    const auto bound = [](double k) {
      if (!std::isfinite(k)) return std::string("unreachable");
      if (k == 0) return std::string("0 1/m (no turn needed)");
      return fmt::format("{:.3f} 1/m (radius {:.2f} m)", k, 1 / k);
    };
    out += fmt::format("turn_demand: both ways {}; right {} with any left; left {} with any right\n",
                       bound(demand.curvature_per_m), bound(demand.right_curvature_per_m),
                       bound(demand.left_curvature_per_m));
    std::ostringstream table;
    CsvWriter rows(table,
                   {"path", "sweep", "commands", "fallen", "curvature_min_per_m", "curvature_max_per_m",
                    "fastest_route_s", "time_limit_s", "verdict"},
                   CsvWriter::Text::kPlain);
    for (size_t i = 0; i < commands.size(); ++i) {
      const SweepCommands& b = commands[i];
      const int n = static_cast<int>(b.steady.size()) + b.fallen;
      if (b.steady.empty()) {
        out += fmt::format("sweep {}: every one of its {} commands falls: unreachable\n", (*sweeps)[i], b.fallen);
        rows.Row({p->name(), (*sweeps)[i], n, b.fallen, kNaN, kNaN, kNaN, p->time_limit_s(), "all_fall"});
        continue;
      }
      const double t = FastestRoute(*p, b.steady);
      rows.Row({p->name(), (*sweeps)[i], n, b.fallen, b.min_per_m, b.max_per_m, t, p->time_limit_s(),
                !std::isfinite(t)        ? "no_route"
                : t <= p->time_limit_s() ? "reachable"
                                         : "too_slow"});
      const std::string verdict =
          !std::isfinite(t) ? std::string("no route: unreachable")
          : t <= p->time_limit_s()
              ? fmt::format("fastest route {:.1f} s of the {:g} s limit: reachable", t, p->time_limit_s())
              : fmt::format("fastest route {:.1f} s, over the {:g} s limit: too slow", t, p->time_limit_s());
      out += fmt::format(
          "sweep {}: curvature {:+.3f} .. {:+.3f} 1/m over {} commands ({} fall); over its steady "
          "commands, {}\n",
          (*sweeps)[i], b.min_per_m, b.max_per_m, b.steady.size(), b.fallen, verdict);
    }
    std::fputs(out.c_str(), stdout);
    if (!csv->empty()) WriteFileAtomic(*csv, table.str());
    return 0;
  });

  CLI::App* gen = path->add_subcommand(
      "generate",
      "Write a path file whose centreline follows a curvature profile (straight segments and turns with half-cosine "
      "ramps, from the start pose at the origin heading +x), as control points every --spacing m; the file is "
      "validated as `hrl path check` does before it is written");
  struct GenArgs {
    std::vector<std::string> segments;
    std::string out, name, description;
    double width_m = 0.55, behind_m = 0.3, spacing_m = 0.2, goal_radius_m = 0.275, time_limit_s = 20;
  };
  auto g = std::make_shared<GenArgs>();
  gen->add_option("--segment", g->segments,
                  "straight:LENGTH_M, left:DEGREES:CURVATURE_PER_M:RAMP_M or right:...; in order (repeatable)")
      ->required();
  gen->add_option("--out", g->out, "path file to write (YAML)")->required()->check(cli::OutputFileCheck());
  gen->add_option("--name", g->name, "the path's name (default: the file's stem)");
  gen->add_option("--description", g->description, "free text");
  gen->add_option("--width", g->width_m, "full width of the allowed region, m")->check(PositiveAtMost(1000));
  gen->add_option("--behind", g->behind_m, "the region begins this far behind the start (straight), m")
      ->check(FiniteRange(0, 1000));
  gen->add_option("--spacing", g->spacing_m, "arc length between control points, m")->check(FiniteRange(0.01, 10));
  gen->add_option("--goal-radius", g->goal_radius_m, "goal radius, m")->check(PositiveAtMost(1000));
  gen->add_option("--time-limit", g->time_limit_s, "episode length, s")->check(PositiveAtMost(kMaxEpisodeS));
  AddRunner(gen, [g] {
    std::vector<CurvatureSegment> profile;
    std::string why, list;
    for (const auto& text : g->segments) {
      CurvatureSegment s;
      if (!ParseCurvatureSegment(text, &s, &why)) throw InputError("--segment", 0, "", why);
      profile.push_back(s);
      list += " --segment " + text;
    }
    // 10 km is far beyond any path of the task; the curve is integrated every
    // millimetre, so a longer profile is most likely a typo.
    constexpr double kMaxProfileM = 10000;
    if (const double length = ProfileLength(profile); length > kMaxProfileM)
      throw InputError("--segment", 0, "",
                       fmt::format("the profile is {:.0f} m long; at most {:g} m", length, kMaxProfileM));
    const std::vector<Eigen::Vector2d> curve = CurveFromSegments(profile, g->spacing_m);
    const std::string name = g->name.empty() ? std::filesystem::path(g->out).stem().string() : g->name;
    std::string text =
        "# Generated by `hrl path generate" + list +
        fmt::format(
            " --width {:g} --behind {:g} --spacing {:g}`:\n# control points every {:g} m of arc along that curvature "
            "profile (task/path_design.h).\n",
            g->width_m, g->behind_m, g->spacing_m, g->spacing_m);
    // Free text goes into the YAML double-quoted, so that a colon or a '#'
    // stays text.
    auto quoted = [](const std::string& flag, const std::string& v) {
      std::string q = "\"";
      for (char c : v) {
        if (c == '\n' || c == '\r') throw InputError(flag, 0, "", "must be one line");
        if (c == '"' || c == '\\') q += '\\';
        q += c;
      }
      return q + "\"";
    };
    text += "name: " + quoted("--name", name) + "\n";
    if (!g->description.empty()) text += "description: " + quoted("--description", g->description) + "\n";
    text += fmt::format("width_m: {:g}\ncentreline:\n  control_points:\n", g->width_m);
    if (g->behind_m > 0) {
      text += fmt::format("    - [{:.3f}, 0.000]\n", -g->behind_m);
      text += fmt::format("    - [{:.3f}, 0.000]\n", -0.5 * g->behind_m);
    }
    for (const auto& p : curve) text += fmt::format("    - [{:.3f}, {:.3f}]\n", p.x(), p.y());
    text += fmt::format(
        "  resolution_m: 0.02\nstart: {{x: 0, y: 0, yaw_deg: 0}}\ngoal_radius_m: {:g}\ntime_limit_s: {:g}\n",
        g->goal_radius_m, g->time_limit_s);
    // The file's own reader decides whether it is a valid path (a region that
    // folds or overlaps itself, a goal disc over the start, ...).
    std::shared_ptr<const Path> made;
    try {
      made = ParsePathYaml(text, g->out);
    } catch (const InputError& e) {
      // The error is the profile's, not the file's: nothing was written.
      throw InputError("--segment", 0, "",
                       fmt::format("the path these segments make is not valid ({}{}); nothing was written to {}",
                                   e.field().empty() ? "" : e.field() + ": ", e.problem(), g->out));
    }
    WriteFileAtomic(g->out, text);
    fmt::print("wrote {}: {} control points, centreline {:.3f} m, turning left {:.1f} deg, right {:.1f} deg\n", g->out,
               curve.size() + (g->behind_m > 0 ? 2 : 0), made->Length(), made->curvature().left_turn_deg,
               made->curvature().right_turn_deg);
    return 0;
  });

  CLI::App* uni = path->add_subcommand(
      "unicycle",
      "ARS on the paper's high level (linear in x, y, cos yaw, sin yaw; a steering command and a duration) over an "
      "ideal low level, a unicycle at a fixed speed that turns at command x rate: updates and env steps until the "
      "goal, per seed");
  struct UniArgs {
    std::string file;
    UnicycleOptions o;
    ArsOptions ars;
    std::vector<uint64_t> seeds{1, 2, 3, 4, 5};
    int64_t iterations = 300;
    int threads = 0;
    std::string input = "pose";
    std::string csv;
  };
  auto u = std::make_shared<UniArgs>();
  u->ars.num_directions = 8;
  u->ars.top_directions = 4;
  u->ars.step_size = 0.015;
  u->ars.noise_std = 0.03;
  u->o.task.no_progress_s = 2;
  uni->add_option("FILE", u->file, "path file (YAML)")->required();
  uni->add_option("--speed", u->o.speed_mps, "the unicycle's speed, m/s")->check(PositiveAtMost(10));
  uni->add_option("--turn-rate", u->o.max_turn_rate_radps, "its turn rate at command -1 / +1, rad/s")
      ->check(PositiveAtMost(10));
  uni->add_option("--seeds", u->seeds, "ARS seeds, one run each")->check(SeedValue());
  uni->add_option("--iterations", u->iterations, "ARS iterations at most, per seed")
      ->check(CLI::Range(int64_t{1}, int64_t{100000}));
  uni->add_option("--directions", u->ars.num_directions, "N")->check(CLI::Range(1, 10000));
  uni->add_option("--top", u->ars.top_directions, "b <= N")->check(CLI::Range(1, 10000));
  uni->add_option("--step-size", u->ars.step_size, "alpha")->check(PositiveAtMost(kMaxArsStepSize));
  uni->add_option("--noise", u->ars.noise_std, "nu")->check(PositiveAtMost(kMaxArsNoiseStd));
  uni->add_option("--no-progress-s", u->o.task.no_progress_s,
                  "end an episode that has not advanced 0.1 m along the path for this long, s (0: never)")
      ->check(FiniteRange(0, 3600));
  uni->add_option("--input", u->input,
                  "what the high level sees: pose (the paper's: x, y, cos yaw, sin yaw) or path (not the paper's: "
                  "lateral offset, arc length, cos and sin of the heading error, in the path's frame)")
      ->check(CLI::IsMember({"pose", "path"}));
  uni->add_option("--threads", u->threads, "threads (results do not depend on it)")->check(CLI::Range(0, 1024));
  uni->add_option("--csv", u->csv,
                  "also write one row per seed to this CSV file: path, input, speed_mps, turn_rate_radps, seed, "
                  "reached (0/1), goal_iteration, goal_env_steps (-1: never), iterations, best_progress");
  AddRunner(uni, [u] {
    std::string why;
    if (!u->ars.IsValid(&why)) throw InputError("--top", 0, "", why);
    if (!u->csv.empty()) CheckOutputPath(u->csv);
    const auto p = LoadPathFile(u->file);
    u->o.input = u->input == "path" ? HighLevelInput::kPathFrame : HighLevelInput::kPose;
    const UnicycleProblem problem(p, u->o);
    ThreadExecutor exec(u->threads);
    fmt::print(
        "{}: unicycle at {:g} m/s turning at up to {:g} rad/s (curvature {:.2f} 1/m); high level over the {}; ARS "
        "V2 N {} b {} step {:g} noise {:g}, at most {} iterations\n",
        u->file, u->o.speed_mps, u->o.max_turn_rate_radps, u->o.max_turn_rate_radps / u->o.speed_mps,
        u->o.input == HighLevelInput::kPose ? "pose (x, y, yaw)" : "path frame (offset, arc length, heading error)",
        u->ars.num_directions, u->ars.top_directions, u->ars.step_size, u->ars.noise_std, u->iterations);
    int reached = 0;
    std::vector<double> steps;
    std::ostringstream table;
    CsvWriter rows(table,
                   {"path", "input", "speed_mps", "turn_rate_radps", "seed", "reached", "goal_iteration",
                    "goal_env_steps", "iterations", "best_progress"},
                   CsvWriter::Text::kPlain);
    for (uint64_t seed : u->seeds) {
      ArsOptions a = u->ars;
      a.seed = seed;
      const UnicycleTraining t = TrainUnicycle(problem, a, u->iterations, exec);
      rows.Row({p->name(), HighLevelInputName(u->o.input), u->o.speed_mps, u->o.max_turn_rate_radps,
                static_cast<int64_t>(seed), t.goal_iteration > 0 ? 1 : 0, t.goal_iteration, t.goal_env_steps,
                t.iterations, t.best_progress});
      if (t.goal_iteration > 0) {
        ++reached;
        steps.push_back(static_cast<double>(t.goal_env_steps));
        fmt::print("seed {}: goal at iteration {} ({:.3f} M env steps)\n", seed, t.goal_iteration,
                   static_cast<double>(t.goal_env_steps) / 1e6);
      } else {
        steps.push_back(INFINITY);
        fmt::print("seed {}: never in {} iterations (best progress {:.2f})\n", seed, t.iterations, t.best_progress);
      }
    }
    std::sort(steps.begin(), steps.end());
    const size_t n = steps.size();
    const double median = n % 2 ? steps[n / 2] : 0.5 * (steps[n / 2 - 1] + steps[n / 2]);
    fmt::print("reached the goal: {}/{}; median env steps until the goal: {}\n", reached, n,
               std::isfinite(median) ? fmt::format("{:.3f} M", median / 1e6) : std::string("never"));
    if (!u->csv.empty()) WriteFileAtomic(u->csv, table.str());
    return 0;
  });
}

}  // namespace hrlq::cli
