#include "study/batch.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <set>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"
#include "core/folder_lock.h"
#include "core/progress_line.h"
#include "learn/learning_curve.h"
#include "learn/run_spec.h"
#include "study/aggregate.h"

namespace hrlq {
namespace fs = std::filesystem;

std::string_view ToString(RunState s) {
  switch (s) {
    case RunState::kToDo: return "to do";
    case RunState::kPartial: return "partial";
    case RunState::kDone: return "done";
  }
  return "?";
}

bool BatchOptions::IsValid(std::string* error) const {
  if (dry_run && aggregate_only) {
    if (error) *error = "dry_run and aggregate_only: give at most one";
    return false;
  }
  return true;
}

namespace {

std::string SeedList(const std::vector<uint64_t>& seeds) {
  std::string s;
  for (uint64_t x : seeds) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

bool Contains(const std::vector<uint64_t>& v, uint64_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// Final seeds that are not sweep seeds: the runs added after the selection.
std::vector<uint64_t> ExtraFinalSeeds(const ExperimentStage& st) {
  std::vector<uint64_t> out;
  for (uint64_t s : st.seeds)
    if (!Contains(st.sweep_seeds, s)) out.push_back(s);
  return out;
}

class Batch {
 public:
  Batch(const Experiment& e, const BatchOptions& o, const RunFunction& run, const RunFolderReader& read)
      : e_(e), o_(o), run_(run), read_(read), results_(o.results_dir.empty() ? e.results_dir : o.results_dir) {}

  BatchResult Run();

 private:
  struct StageState {
    bool selected = true;
    bool settings_known = false;
    StageSettings settings;
    std::string dep_setting;  // the dependency's winning setting id
    int winner = -1;          // index into settings.settings; -1: not known yet
    std::string unknown;      // why the settings or the winner are not known
    int estimated_settings = 0;
    TrainingConfig representative;  // a config this stage could run (for estimates)
  };

  void Print(const std::string& line) const { RootPrinter(o_.is_root, /*quiet=*/false, o_.print)(line); }
  int64_t Share(int64_t v) const { return o_.share_from_root ? o_.share_from_root(v) : v; }

  // Runs `f` on the root and gives its result to every rank; an exception on
  // the root stops every rank (the root rethrows it, the others throw a
  // short InputError that the CLI does not print).
  template <class F>
  int64_t RootDecides(F f) {
    int64_t v = 0;
    std::exception_ptr error;
    if (o_.is_root) {
      try {
        v = f();
      } catch (...) {
        error = std::current_exception();
      }
    }
    if (Share(error ? 1 : 0)) {
      if (error) std::rethrow_exception(error);
      throw InputError("hrl batch", 0, "", "stopped: the root process reported an error");
    }
    return Share(v);
  }

  // A run's spec for probing its folder (its initial policy may not be
  // trained yet); the batch's path files are read once.
  RunSpec ProbeSpec(const TrainingConfig& c) const { return ResolveRun(c, &paths_, ResolveMode::kProbe); }

  const ExperimentStage& Stage(int i) const { return e_.stages[i]; }
  int InitDep(int i) const { return Stage(i).init_dep; }
  int InheritDep(int i) const { return Stage(i).inherit_dep; }

  TrainingConfig ConfigOf(int i, const StageSetting& s, uint64_t seed) const {
    return RunConfig(e_, Stage(i), s, seed, results_, st_[i].dep_setting);
  }
  fs::path DirOf(int i, const StageSetting& s, uint64_t seed) const {
    return RunDir(results_, Stage(i).name, s.id, seed);
  }

  // Root only: the state of a run folder; another config's folder is an error.
  // Not strict: such a folder counts as not done (stages that are not run).
  RunState Probe(const TrainingConfig& c, const fs::path& dir, int64_t* iterations = nullptr,
                 bool strict = true) const {
    const RunFolderInfo info = read_(dir);
    if (iterations) *iterations = info.iterations;
    std::string why;
    // No manifest's hash: nothing to match (and nothing to resolve).
    const FolderMatch match = info.config_hash.empty() ? FolderMatch::kEmpty : MatchRunFolder(ProbeSpec(c), info, &why);
    if (match == FolderMatch::kOther) {
      if (!strict) return RunState::kToDo;
      throw InputError((dir / "manifest.json").string(), 0, "config_hash",
                       fmt::format("{} (config of {}); move it away or use another --results", why, e_.source));
    }
    // A longer budget continues a finished run from its last checkpoint.
    if (match == FolderMatch::kLongerBudget) {
      if (iterations) *iterations = info.checkpoint_iteration;
      return RunState::kPartial;
    }
    if (info.status == "finished") return RunState::kDone;
    if (info.status.empty()) return RunState::kToDo;
    // An interrupted run's manifest holds the iteration it started from; its
    // progress file tells how far it got.
    if (iterations && fs::exists(dir / "progress.csv"))
      *iterations = std::max(*iterations, ProgressCsv::Read(dir / "progress.csv").Rows());
    return RunState::kPartial;
  }

  void ResolveSettings(int i) {
    StageState& s = st_[i];
    if (s.settings_known) return;
    const int init = InitDep(i), inherit = InheritDep(i);
    std::string waiting;
    for (int d : {init, inherit})
      if (d >= 0 && st_[d].winner < 0 && waiting.find(Stage(d).name) == std::string::npos)
        waiting += (waiting.empty() ? "" : " and ") + Stage(d).name;
    if (!waiting.empty()) {
      s.unknown = "it depends on the winner of " + waiting + ", not known yet";
      const StageSettings guess = ExpandSettings(e_, Stage(i), inherit >= 0 ? &st_[inherit].representative : nullptr);
      s.estimated_settings = static_cast<int>(guess.settings.size());
      s.representative = guess.settings.front().config;
      return;
    }
    s.settings = ExpandSettings(e_, Stage(i),
                                inherit >= 0 ? &st_[inherit].settings.settings[st_[inherit].winner].config : nullptr);
    if (init >= 0) s.dep_setting = st_[init].settings.settings[st_[init].winner].id;
    s.settings_known = true;
    s.unknown.clear();
    s.estimated_settings = static_cast<int>(s.settings.settings.size());
    s.representative = s.settings.settings.front().config;
  }

  // Root only: every sweep run finished? Checks the folders of all known runs.
  bool SweepDone(int i) const {
    bool done = true;
    for (const auto& s : st_[i].settings.settings)
      for (uint64_t seed : Stage(i).sweep_seeds)
        done = Probe(ConfigOf(i, s, seed), DirOf(i, s, seed), nullptr, st_[i].selected) == RunState::kDone && done;
    return done;
  }

  // Root only: the selection from the sweep runs' progress files.
  Selection Select(int i) const {
    const ExperimentStage& stage = Stage(i);
    std::vector<SettingScores> scores;
    for (const auto& s : st_[i].settings.settings) {
      SettingScores sc;
      sc.setting_id = s.id;
      sc.index = s.index;
      sc.values = s.values;
      for (uint64_t seed : stage.sweep_seeds) {
        const LearningCurve c = ReadLearningCurve(DirOf(i, s, seed) / "progress.csv");
        sc.seeds.push_back({seed, RunScore(stage.select, c), FinalEvalReturn(c, stage.select.last_evals)});
      }
      scores.push_back(std::move(sc));
    }
    Selection sel = SelectSetting(stage.name, stage.select, std::move(scores));
    sel.skipped = st_[i].settings.skipped;
    return sel;
  }

  // The winner of stage i if it can be known now (root decides).
  void ResolveWinner(int i) {
    StageState& s = st_[i];
    if (!s.settings_known) return;
    const int64_t w = RootDecides([&]() -> int64_t {
      const bool done = SweepDone(i);  // also checks every sweep folder
      if (s.settings.settings.size() == 1) return 0;
      if (!done) return -1;
      return Select(i).winner;
    });
    s.winner = static_cast<int>(w);
    if (w < 0) s.unknown = "the winner is chosen when the sweep has finished";
  }

  int PlannedCalls(int i) const {
    const ExperimentStage& st = Stage(i);
    return st_[i].estimated_settings * static_cast<int>(st.sweep_seeds.size()) +
           static_cast<int>(ExtraFinalSeeds(st).size());
  }

  std::vector<std::string> PlanLines();
  void CheckDependencies();
  void ExecuteStage(int i, BatchResult* r);
  void DoRun(int i, const StageSetting& s, uint64_t seed, bool sweep, BatchResult* r);
  void Aggregate(BatchResult* r);

  const Experiment& e_;
  const BatchOptions& o_;
  const RunFunction& run_;
  const RunFolderReader& read_;
  const fs::path results_;
  mutable PathCache paths_;
  std::vector<StageState> st_;
  // Progress.
  int calls_total_ = 0, calls_done_ = 0;
  int work_left_ = 0;  // planned calls that will train (not found finished)
  double trained_wall_s_ = 0;
  int trained_ = 0;
};

std::vector<std::string> Batch::PlanLines() {
  std::vector<std::string> lines;
  lines.push_back(fmt::format("experiment {} ({}) -> {}", e_.name, e_.source, results_.string()));
  int done = 0, partial = 0, todo = 0;
  for (int i : e_.order) {
    const ExperimentStage& st = Stage(i);
    const StageState& s = st_[i];
    const TrainingConfig& c = s.representative;
    std::string head =
        fmt::format("stage {}: {} on {}", st.name, MethodName(c.method),
                    c.task == LearningTask::kPath ? "path " + c.path : std::string("task ") + TaskName(c.task));
    if (!st.init_from.empty()) head += ", from the policies of " + st.init_from;
    if (!st.inherit_from.empty() && st.inherit_from != st.init_from)
      head += ", with fields of the winner of " + st.inherit_from;
    if (!s.selected) {
      lines.push_back(head + ": not run (--only)");
      continue;
    }
    const bool single = s.estimated_settings == 1;
    if (single)
      head += "; 1 setting on seeds " + SeedList(WinnerSeeds(st));
    else
      head += fmt::format("; {} settings compared on sweep seeds {} by {}, the winner run on seeds {}",
                          s.estimated_settings, SeedList(st.sweep_seeds), ToString(st.select.by), SeedList(st.seeds));
    lines.push_back(head);
    if (!s.settings_known) {
      const int n = PlannedCalls(i);
      lines.push_back(fmt::format("  {} run{} to do ({})", n, n == 1 ? "" : "s", s.unknown));
      todo += n;
      continue;
    }
    for (const auto& k : s.settings.skipped) lines.push_back("  skipped (invalid): " + k.values + ": " + k.reason);
    auto run_line = [&](const StageSetting& set, uint64_t seed, const char* role) {
      int64_t iterations = 0;
      const RunState state = Probe(ConfigOf(i, set, seed), DirOf(i, set, seed), &iterations);
      done += state == RunState::kDone;
      partial += state == RunState::kPartial;
      todo += state == RunState::kToDo;
      std::string line = fmt::format("  {:<5} {}  {}", role, DirOf(i, set, seed).string(), ToString(state));
      if (state == RunState::kToDo)
        if (const AdoptableRun* a =
                o_.adopt.empty() ? nullptr : FindAdoptable(o_.adopt, ProbeSpec(ConfigOf(i, set, seed))))
          line += " (adopts the finished run " + a->dir.string() + ")";
      if (state == RunState::kDone) line += fmt::format(" ({} iterations)", iterations);
      if (state == RunState::kPartial) line += fmt::format(" ({} iterations logged)", iterations);
      lines.push_back(line);
    };
    for (const auto& set : s.settings.settings)
      for (uint64_t seed : st.sweep_seeds) run_line(set, seed, single ? "run" : "sweep");
    const std::vector<uint64_t> extra = ExtraFinalSeeds(st);
    if (s.winner >= 0) {
      if (!single) lines.push_back(fmt::format("  winner {}", s.settings.settings[s.winner].id));
      for (uint64_t seed : extra) run_line(s.settings.settings[s.winner], seed, single ? "run" : "final");
    } else if (!extra.empty()) {
      lines.push_back(fmt::format("  final the winner on seeds {}: {} run{} to do ({})", SeedList(extra), extra.size(),
                                  extra.size() == 1 ? "" : "s", s.unknown));
      todo += static_cast<int>(extra.size());
    }
  }
  lines.push_back(
      fmt::format("total: {} runs: {} done, {} partial, {} to do", done + partial + todo, done, partial, todo));
  return lines;
}

void Batch::CheckDependencies() {
  RootDecides([&]() -> int64_t {
    for (int i : e_.order) {
      if (!st_[i].selected) continue;
      for (int d : {InitDep(i), InheritDep(i)}) {
        if (d < 0 || st_[d].selected) continue;
        auto stop = [&](const std::string& why) {
          return InputError("--only", 0, "",
                            fmt::format("stage {} depends on {}, which is not selected and not finished ({}); run "
                                        "it first or add --only {}",
                                        Stage(i).name, Stage(d).name, why, Stage(d).name));
        };
        if (st_[d].winner < 0) throw stop(st_[d].unknown);
        if (d != InitDep(i)) continue;  // only the winner's config is needed
        const StageSetting& w = st_[d].settings.settings[st_[d].winner];
        for (uint64_t seed : WinnerSeeds(Stage(i)))
          if (Probe(ConfigOf(d, w, seed), DirOf(d, w, seed)) != RunState::kDone)
            throw stop("run " + DirOf(d, w, seed).string() + " is not finished");
      }
    }
    return 0;
  });
}

void Batch::DoRun(int i, const StageSetting& s, uint64_t seed, bool sweep, BatchResult* r) {
  BatchRun br;
  br.stage = Stage(i).name;
  br.setting = s.id;
  br.seed = seed;
  br.sweep = sweep;
  br.dir = DirOf(i, s, seed);
  const TrainingConfig config = ConfigOf(i, s, seed);
  int64_t iterations = 0;
  std::string adopted;
  br.before = static_cast<RunState>(RootDecides([&]() -> int64_t {
    RunState state = Probe(config, br.dir, &iterations);
    if (state == RunState::kToDo)
      if (const AdoptableRun* a = o_.adopt.empty() ? nullptr : FindAdoptable(o_.adopt, ProbeSpec(config))) {
        AdoptRunFolder(a->dir, config, br.dir);
        adopted = a->dir.string();
        state = Probe(config, br.dir, &iterations);
        HRLQ_CHECK(state == RunState::kDone, "an adopted run is the finished run of its config");
      }
    return static_cast<int64_t>(state);
  }));
  ++calls_done_;
  const std::string name = fmt::format("{}/{}/seed{}", br.stage, br.setting, seed);
  const std::string counter = fmt::format("[batch {}/{}]", calls_done_, std::max(calls_total_, calls_done_));
  if (!adopted.empty())
    Print(fmt::format("{} {}: adopted the finished run {} (the same config)", counter, name, adopted));
  else if (br.before == RunState::kDone)
    Print(fmt::format("{} {}: already finished", counter, name));
  else
    Print(fmt::format(
        "{} start {}{}", counter, name,
        br.before == RunState::kPartial ? fmt::format(" (partial: {} iterations logged)", iterations) : std::string()));
  br.outcome = run_(config, br.dir);
  Share(0);  // barrier: the root has written this run's files
  if (br.outcome.status == RunStatus::kAlreadyFinished) {
    ++r->already_finished;
  } else {
    ++r->trained;
    ++trained_;
    trained_wall_s_ += br.outcome.wall_s;
  }
  if (br.before != RunState::kDone) {
    work_left_ = std::max(0, work_left_ - 1);
    const std::string left = trained_ > 0 ? FormatDuration(trained_wall_s_ / trained_ * work_left_) : "?";
    Print(
        fmt::format("{} done {}: {} iterations, {} env steps, final eval return {:.4g}, {}; {} run{} left, "
                    "about {}",
                    counter, name, br.outcome.iterations, br.outcome.env_steps, br.outcome.final_eval_return,
                    FormatDuration(br.outcome.wall_s), work_left_, work_left_ == 1 ? "" : "s", left));
  }
  r->runs.push_back(std::move(br));
}

void Batch::ExecuteStage(int i, BatchResult* r) {
  StageState& s = st_[i];
  const ExperimentStage& st = Stage(i);
  ResolveSettings(i);
  HRLQ_CHECK(s.settings_known, "a stage ran before its dependency was resolved");
  // Folders of this stage that hold another config stop the batch before
  // this stage's first run (the dependency's winner decides their configs).
  RootDecides([&]() -> int64_t {
    SweepDone(i);
    return 0;
  });
  for (const auto& set : s.settings.settings)
    for (uint64_t seed : st.sweep_seeds) DoRun(i, set, seed, true, r);
  std::optional<Selection> sel;
  s.winner = static_cast<int>(RootDecides([&]() -> int64_t {
    sel = Select(i);
    const fs::path dir = results_ / st.name;
    WriteFileAtomic(dir / "selection.json", SelectionJson(*sel));
    WriteFileAtomic(dir / "selection.md", SelectionMarkdown(*sel));
    r->written.push_back(dir / "selection.json");
    r->written.push_back(dir / "selection.md");
    Print(fmt::format("[batch] selection {}: {}", st.name, sel->reason));
    return sel->winner;
  }));
  if (sel) r->selections.emplace(st.name, *sel);
  const StageSetting& w = s.settings.settings[s.winner];
  r->winners[st.name] = w.id;
  for (uint64_t seed : ExtraFinalSeeds(st)) DoRun(i, w, seed, false, r);
}

void Batch::Aggregate(BatchResult* r) {
  if (!o_.is_root) return;
  std::vector<StageRuns> runs;
  std::vector<std::string> missing;
  std::map<std::string, std::string> path_names;
  for (int i : e_.order) {
    const ExperimentStage& st = Stage(i);
    StageState& s = st_[i];
    if (s.winner < 0) {
      missing.push_back(st.name + " (" + s.unknown + ")");
      continue;
    }
    const StageSetting& w = s.settings.settings[s.winner];
    StageRuns sr;
    sr.stage = st.name;
    sr.method = w.config.method;
    sr.setting = w.id;
    bool complete = true;
    for (uint64_t seed : st.seeds) {
      if (Probe(ConfigOf(i, w, seed), DirOf(i, w, seed), nullptr, false) != RunState::kDone) {
        complete = false;
        break;
      }
      sr.seeds.push_back(seed);
      sr.curves.push_back(ReadLearningCurve(DirOf(i, w, seed) / "progress.csv"));
    }
    if (!complete) {
      missing.push_back(st.name + " (final runs not all finished)");
      continue;
    }
    if (w.config.task == LearningTask::kPath) {
      auto it = path_names.find(w.config.path);
      if (it == path_names.end()) it = path_names.emplace(w.config.path, paths_.Get(w.config.path)->name()).first;
      sr.group = it->second;
    } else {
      sr.group = TaskName(w.config.task);
      sr.has_goal = false;
    }
    runs.push_back(std::move(sr));
  }
  const auto files = WriteAggregates(results_, e_.name, runs, missing);
  r->written.insert(r->written.end(), files.begin(), files.end());
  std::string list;
  for (const auto& f : files) list += (list.empty() ? "" : ", ") + f.filename().string();
  Print(fmt::format("[batch] aggregated {} stage{} into {}: {}", runs.size(), runs.size() == 1 ? "" : "s",
                    results_.string(), list));
  if (!missing.empty()) {
    std::string m;
    for (const auto& x : missing) m += (m.empty() ? "" : "; ") + x;
    Print("[batch] not aggregated: " + m);
  }
}

BatchResult Batch::Run() {
  std::string err;
  if (!o_.IsValid(&err)) throw InputError("hrl batch", 0, "", err);
  st_.assign(e_.stages.size(), {});
  if (!o_.only.empty()) {
    for (auto& s : st_) s.selected = false;
    for (const auto& name : o_.only) {
      const ExperimentStage* st = e_.Find(name);
      if (!st) {
        std::string names;
        for (const auto& x : e_.stages) names += (names.empty() ? "" : ", ") + x.name;
        throw InputError("--only", 0, "", "unknown stage '" + name + "' in " + e_.source + " (stages: " + names + ")");
      }
      st_[st->index].selected = true;
    }
  }
  // One writer per results folder (core/folder_lock.h), held by the root
  // before it reads any run folder; a dry run only reads.
  std::unique_ptr<FolderLock> lock;
  if (!o_.dry_run)
    RootDecides([&]() -> int64_t {
      lock = std::make_unique<FolderLock>(results_);
      return 0;
    });
  // The plan: settings and winners as far as they can be known now; every
  // known run folder is checked.
  for (int i : e_.order) {
    ResolveSettings(i);
    ResolveWinner(i);
  }
  BatchResult result;
  if (o_.dry_run) {
    RootDecides([&]() -> int64_t {
      result.plan = PlanLines();
      return 0;
    });
    for (const auto& l : result.plan) Print(l);
    return result;
  }
  if (!o_.aggregate_only) {
    CheckDependencies();
    RootDecides([&]() -> int64_t {
      for (int i : e_.order) {
        if (!st_[i].selected) continue;
        calls_total_ += PlannedCalls(i);
        if (!st_[i].settings_known) {
          work_left_ += PlannedCalls(i);
          continue;
        }
        for (const auto& set : st_[i].settings.settings)
          for (uint64_t seed : Stage(i).sweep_seeds)
            work_left_ += Probe(ConfigOf(i, set, seed), DirOf(i, set, seed)) != RunState::kDone;
        work_left_ += static_cast<int>(ExtraFinalSeeds(Stage(i)).size());  // final runs: counted as to do
        if (st_[i].winner >= 0)
          for (uint64_t seed : ExtraFinalSeeds(Stage(i))) {
            const StageSetting& w = st_[i].settings.settings[st_[i].winner];
            work_left_ -= Probe(ConfigOf(i, w, seed), DirOf(i, w, seed)) == RunState::kDone;
          }
      }
      Print(fmt::format("[batch] {}: {} runs, {} to train, into {}", e_.name, calls_total_, work_left_,
                        results_.string()));
      return 0;
    });
    for (int i : e_.order)
      if (st_[i].selected) ExecuteStage(i, &result);
    // Stages that were not run may be resolvable now (e.g. --only ran their
    // dependency); collective, like the rest, before the root aggregates.
    for (int i : e_.order)
      if (!st_[i].selected && st_[i].winner < 0) {
        ResolveSettings(i);
        ResolveWinner(i);
      }
  }
  Aggregate(&result);
  return result;
}

}  // namespace

BatchResult RunBatch(const Experiment& experiment, const BatchOptions& options, const RunFunction& run,
                     const RunFolderReader& read_folder) {
  Batch b(experiment, options, run, read_folder);
  return b.Run();
}

BatchResult RunBatchFile(const fs::path& file, const BatchOptions& options, const RunFunction& run,
                         const RunFolderReader& read_folder) {
  return RunBatch(LoadExperiment(file), options, run, read_folder);
}

std::string BatchRunLabel(const std::string& run_name) {
  const size_t slash = run_name.find('/');
  return slash == std::string::npos ? run_name : run_name.substr(slash + 1);
}

BatchResult RunBatchFile(const fs::path& file, BatchOptions options, Executor& executor, bool quiet) {
  options.is_root = executor.IsRoot();
  options.share_from_root = [&executor](int64_t v) { return executor.ShareFromRoot(v); };
  auto paths = std::make_shared<PathCache>();
  const RunFunction run = [&executor, quiet, paths](const TrainingConfig& config, const fs::path& dir) {
    RunOptions ro;
    ro.quiet = quiet;
    ro.label = BatchRunLabel(config.name);
    return RunTraining(ResolveRun(config, paths.get()), dir, executor, ro);
  };
  return RunBatchFile(file, options, run);
}

}  // namespace hrlq
