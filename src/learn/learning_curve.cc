#include "learn/learning_curve.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"

namespace hrlq {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The last finite value of column `v` at or before row i, as its row; -1 if none.
struct Hold {
  const LearningCurve* curve;
  size_t next = 0;  // rows < next are consumed
  int last = -1;    // row of the last finite eval_return
  // Advances to env_steps <= s.
  void To(double s) {
    while (next < curve->env_steps.size() && curve->env_steps[next] <= s) {
      if (std::isfinite(curve->eval_return[next])) last = static_cast<int>(next);
      ++next;
    }
  }
};

}  // namespace

LearningCurve ParseLearningCurve(const std::string& text, const std::string& source) {
  const CsvTable t = ParseNumericCsv(text, source, {"env_steps", "eval_return", "eval_progress", "eval_success"},
                                     {"eval_return", "eval_progress", "eval_success"});
  LearningCurve c;
  c.source = source;
  const size_t steps = t.Column("env_steps"), ret = t.Column("eval_return"), prog = t.Column("eval_progress"),
               succ = t.Column("eval_success");
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    if (row[steps] < 0 || (!c.env_steps.empty() && row[steps] < c.env_steps.back()))
      throw InputError(source, t.line_of_row[r], "env_steps",
                       fmt::format("must be >= 0 and non-decreasing, got {} after {}", row[steps],
                                   c.env_steps.empty() ? 0.0 : c.env_steps.back()));
    c.env_steps.push_back(row[steps]);
    c.eval_return.push_back(row[ret]);
    c.eval_progress.push_back(row[prog]);
    c.eval_success.push_back(row[succ]);
  }
  return c;
}

ProgressCsv ProgressCsv::Read(const std::filesystem::path& progress_csv) {
  ProgressCsv p;
  p.source_ = progress_csv.string();
  p.text_ = ReadFileOrThrow(progress_csv, InputKind::kTable);
  return p;
}

std::string ProgressCsv::RowsUpTo(int64_t iteration, int64_t* count) const {
  std::string kept;
  int64_t n = 0;
  std::istringstream in(text_);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::string first = line.substr(0, line.find(','));
    int64_t it = 0;
    const auto [ptr, ec] = std::from_chars(first.data(), first.data() + first.size(), it);
    if (ec == std::errc() && ptr == first.data() + first.size() && it <= iteration) {
      kept += line;
      kept += '\n';
      ++n;
    }
  }
  if (count) *count = n;
  return kept;
}

int64_t ProgressCsv::Rows() const {
  std::istringstream in(text_);
  int64_t rows = -1;  // the header
  for (std::string line; std::getline(in, line);) rows += !line.empty();
  return std::max<int64_t>(rows, 0);
}

LearningCurve ProgressCsv::Curve() const { return ParseLearningCurve(text_, source_); }

LearningCurve ReadLearningCurve(const std::filesystem::path& progress_csv) {
  return ProgressCsv::Read(progress_csv).Curve();
}

double FinalEvalReturn(const LearningCurve& c, int last_evals) {
  double sum = 0;
  int n = 0;
  for (size_t i = c.eval_return.size(); i-- > 0 && n < last_evals;)
    if (std::isfinite(c.eval_return[i])) {
      sum += c.eval_return[i];
      ++n;
    }
  return n ? sum / n : kNaN;
}

double AreaUnderCurve(const LearningCurve& c) {
  double area = 0, span = 0, prev = 0;
  for (size_t i = 0; i < c.env_steps.size(); ++i) {
    const double w = c.env_steps[i] - prev;
    prev = c.env_steps[i];
    if (!std::isfinite(c.eval_return[i])) continue;
    area += w * c.eval_return[i];
    span += w;
  }
  if (span > 0) return area / span;
  // Every evaluated iteration took no steps: fall back to the plain mean.
  double sum = 0;
  int n = 0;
  for (double r : c.eval_return)
    if (std::isfinite(r)) sum += r, ++n;
  return n ? sum / n : kNaN;
}

double StepsToSuccess(const LearningCurve& c) {
  for (size_t i = 0; i < c.env_steps.size(); ++i)
    if (EvalReachedGoal(c.eval_success[i])) return c.env_steps[i];
  return kInf;
}

double Mean(std::span<const double> x) {
  if (x.empty()) return kNaN;
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double StandardError(std::span<const double> x) {
  if (x.size() < 2) return kNaN;
  const double m = Mean(x);
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  const double n = static_cast<double>(x.size());
  return std::sqrt(ss / (n - 1)) / std::sqrt(n);
}

double Quantile(std::vector<double> x, double q) {
  if (x.empty()) return kNaN;
  for (double v : x)
    if (std::isnan(v)) return kNaN;
  std::sort(x.begin(), x.end());
  const double h = (static_cast<double>(x.size()) - 1) * std::clamp(q, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, x.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (frac == 0 || x[lo] == x[hi]) return x[lo];  // also inf == inf
  return x[lo] + frac * (x[hi] - x[lo]);
}

bool EndsAtTheGoal(const LearningCurve& c) {
  for (size_t i = c.eval_success.size(); i-- > 0;)
    if (std::isfinite(c.eval_return[i])) return EvalReachedGoal(c.eval_success[i]);
  return false;
}

std::vector<CurvePoint> AggregateCurves(const std::vector<LearningCurve>& seeds, bool has_goal) {
  std::vector<const LearningCurve*> used;
  double start = -kInf, end = kInf, end_at_goal = -kInf;
  for (const auto& c : seeds) {
    double first = kNaN;
    for (size_t i = 0; i < c.env_steps.size(); ++i)
      if (std::isfinite(c.eval_return[i])) {
        first = c.env_steps[i];
        break;
      }
    if (std::isnan(first)) continue;  // never evaluated
    used.push_back(&c);
    start = std::max(start, first);
    if (has_goal && EndsAtTheGoal(c))
      end_at_goal = std::max(end_at_goal, c.final_env_steps());
    else
      end = std::min(end, c.final_env_steps());
  }
  // Only seeds that stopped at the goal: the curve runs to the last of them.
  if (end == kInf) end = end_at_goal;
  std::vector<CurvePoint> out;
  if (used.empty() || start > end) return out;
  std::vector<double> grid;
  for (const LearningCurve* c : used)
    for (size_t i = 0; i < c->env_steps.size(); ++i)
      if (std::isfinite(c->eval_return[i]) && c->env_steps[i] >= start && c->env_steps[i] <= end)
        grid.push_back(c->env_steps[i]);
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  std::vector<Hold> holds;
  for (const LearningCurve* c : used) holds.push_back({c});
  std::vector<double> r, p;
  for (double s : grid) {
    r.clear();
    p.clear();
    int held = 0;
    for (Hold& h : holds) {
      h.To(s);
      if (h.last < 0) continue;  // cannot happen from `start` on; kept for safety
      if (s > h.curve->final_env_steps()) ++held;
      r.push_back(h.curve->eval_return[h.last]);
      const double prog = h.curve->eval_progress[h.last];
      if (std::isfinite(prog)) p.push_back(prog);
    }
    CurvePoint pt;
    pt.env_steps = s;
    pt.n_seeds = static_cast<int>(r.size());
    pt.n_held_at_goal = held;
    pt.mean_eval_return = Mean(r);
    pt.se_eval_return = StandardError(r);
    pt.mean_eval_progress = Mean(p);
    out.push_back(pt);
  }
  return out;
}

}  // namespace hrlq
