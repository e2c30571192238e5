#include "latent/stage_sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/csv.h"
#include "core/error.h"

namespace hrlq::latent {
namespace fs = std::filesystem;

namespace {
std::vector<fs::path> SeedPolicies(const fs::path& dir) {
  std::vector<std::pair<long, fs::path>> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || !name.starts_with("seed")) continue;
    if (!fs::exists(e.path() / "policy.json")) continue;
    char* end = nullptr;
    const long k = std::strtol(name.c_str() + 4, &end, 10);
    found.emplace_back(*end == '\0' ? k : -1, e.path() / "policy.json");
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& [k, p] : found) out.push_back(p);
  return out;
}

struct Stat {
  double mean = 0, sd = 0;
  int n = 0;
};
Stat Of(const std::vector<double>& x) {
  Stat s;
  s.n = static_cast<int>(x.size());
  if (s.n == 0) return s;
  for (double v : x) s.mean += v / s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
  } else {
    s.sd = std::nan("");
  }
  return s;
}

using Getter = double (*)(const SweepSummary&);
struct Column {
  const char* name;
  Getter get;
};
const std::vector<Column>& Columns() {
  static const std::vector<Column> c = {
      {"fallen", [](const SweepSummary& s) { return static_cast<double>(s.fallen); }},
      {"turning_rate_min_radps", [](const SweepSummary& s) { return s.turning_rate_min_radps; }},
      {"turning_rate_max_radps", [](const SweepSummary& s) { return s.turning_rate_max_radps; }},
      {"speed_min_mps", [](const SweepSummary& s) { return s.speed_min_mps; }},
      {"speed_max_mps", [](const SweepSummary& s) { return s.speed_max_mps; }},
      {"share_left", [](const SweepSummary& s) { return s.share_left; }},
      {"share_right", [](const SweepSummary& s) { return s.share_right; }},
      {"share_straight", [](const SweepSummary& s) { return s.share_straight; }},
      {"curvature_min_per_m", [](const SweepSummary& s) { return s.curvature_min_per_m; }},
      {"curvature_max_per_m", [](const SweepSummary& s) { return s.curvature_max_per_m; }},
  };
  return c;
}

std::vector<SweepSet> SetsOf(const std::vector<SeedSummary>& seeds) {
  std::vector<SweepSet> sets;
  for (const auto& s : seeds)
    if (std::find(sets.begin(), sets.end(), s.summary.set) == sets.end()) sets.push_back(s.summary.set);
  return sets;
}
}  // namespace

std::vector<fs::path> StagePolicies(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "", "not a folder");
  std::vector<fs::path> p = SeedPolicies(dir);
  if (p.empty()) {
    std::vector<fs::path> settings;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory() && !SeedPolicies(e.path()).empty()) settings.push_back(e.path());
    if (settings.size() > 1)
      throw InputError(dir.string(), 0, "",
                       fmt::format("{} setting folders hold runs; name one of them", settings.size()));
    if (settings.size() == 1) p = SeedPolicies(settings[0]);
  }
  if (p.empty())
    throw InputError(dir.string(), 0, "", "no seed<k>/policy.json here (the stage's runs are missing or unfinished)");
  return p;
}

std::string StageSummaryCsv(const std::vector<SeedSummary>& seeds) {
  std::string out = "set,statistic";
  for (const Column& c : Columns()) out += std::string(",") + c.name;
  out += "\n";
  for (SweepSet set : SetsOf(seeds)) {
    std::vector<Stat> stats;
    for (const Column& c : Columns()) {
      std::vector<double> x;
      for (const auto& s : seeds)
        if (s.summary.set == set) x.push_back(c.get(s.summary));
      stats.push_back(Of(x));
    }
    out += fmt::format("{},mean", ToString(set));
    for (const Stat& s : stats) out += "," + FormatDouble(s.mean);
    out += fmt::format("\n{},std", ToString(set));
    for (const Stat& s : stats) out += "," + (std::isnan(s.sd) ? std::string("NaN") : FormatDouble(s.sd));
    out += fmt::format("\n{},n", ToString(set));
    for (const Stat& s : stats) out += fmt::format(",{}", s.n);
    out += "\n";
  }
  return out;
}

std::string StageSummaryText(const std::vector<SeedSummary>& seeds) {
  std::string out;
  for (SweepSet set : SetsOf(seeds)) {
    auto stat = [&](Getter g) {
      std::vector<double> x;
      for (const auto& s : seeds)
        if (s.summary.set == set) x.push_back(g(s.summary));
      return Of(x);
    };
    const auto& C = Columns();
    const Stat tmin = stat(C[1].get), tmax = stat(C[2].get), vmin = stat(C[3].get), vmax = stat(C[4].get),
               left = stat(C[5].get), right = stat(C[6].get), fallen = stat(C[0].get), kmin = stat(C[8].get),
               kmax = stat(C[9].get);
    out += fmt::format(
        "{} over {} seeds (mean ± std): turning rate from {:+.3f} ± {:.3f} to {:+.3f} ± {:.3f} rad/s; "
        "speed from {:.3f} ± {:.3f} to {:.3f} ± {:.3f} m/s; curvature from {:+.3f} ± {:.3f} to {:+.3f} ± {:.3f} "
        "1/m; left {:.0f} ± {:.0f}%, right {:.0f} ± {:.0f}% of the "
        "commands; {:.1f} ± {:.1f} commands fall\n",
        ToString(set), tmin.n, tmin.mean, tmin.sd, tmax.mean, tmax.sd, vmin.mean, vmin.sd, vmax.mean, vmax.sd,
        kmin.mean, kmin.sd, kmax.mean, kmax.sd, 100 * left.mean, 100 * left.sd, 100 * right.mean, 100 * right.sd,
        fallen.mean, fallen.sd);
  }
  return out;
}

}  // namespace hrlq::latent
