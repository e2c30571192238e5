#include "learn/run_folder.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <ctime>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "io/yaml_fields.h"
#include "learn/ars_checkpoint.h"
#include "learn/learning_curve.h"
#include "learn/run_spec.h"

namespace hrlq {
namespace fs = std::filesystem;

std::string NowIso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json MachineJson() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  std::string cpu;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return {{"hostname", host}, {"cpu", cpu}, {"hardware_threads", std::thread::hardware_concurrency()}};
}

std::string RunIdentity(TrainingConfig c, const std::string& path_hash, const std::string& init_policy_hash,
                        bool budget_free) {
  c.name.clear();
  // A new policy without a pmtg section gets the default PMTG (as
  // StartingPolicy): the same run as one that names it.
  if (!c.pmtg && c.init_policy.empty()) c.pmtg = PmtgOptions{};
  if (!c.init_policy.empty()) c.init_policy = "bytes " + init_policy_hash;
  if (!c.path.empty()) c.path = "geometry " + path_hash;
  if (budget_free) {
    c.max_iterations = 0;
    c.max_env_steps = 0;
    c.stop_at_goal = false;
  }
  return FileHashOfText(fmt::format("hrlq run identity, schema {}\n", kRunIdentitySchema) + TrainingConfigText(c));
}

RunFolderInfo ReadRunFolder(const fs::path& run_dir) {
  RunFolderInfo info;
  std::optional<int64_t> manifest_iterations, manifest_env_steps;
  const fs::path m = run_dir / "manifest.json";
  if (!fs::exists(m)) return info;
  try {
    const auto j = nlohmann::json::parse(ReadFileOrThrow(m, InputKind::kPolicy));
    info.status = j.value("status", "");
    info.config_hash = j.value("config_hash", "");
    info.iterations = j.value("iterations", int64_t{0});
    info.identity_schema = j.value("identity_schema", 1);
    info.init_policy_hash = j.value("init_policy_hash", "");
    info.path_hash = j.value("path_hash", "");
    if (j.contains("max_iterations")) manifest_iterations = j.at("max_iterations").get<int64_t>();
    if (j.contains("max_env_steps")) manifest_env_steps = j.at("max_env_steps").get<int64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(m.string(), 0, "", std::string("corrupt manifest: ") + e.what());
  }
  // The folder's config as today's reader resolves it (a field added since
  // the run was trained reads as its default, the old behaviour), with the
  // budgets the run was trained to, the manifest's: a config.yaml edited in
  // the folder to ask for more is then a longer budget (the run continues),
  // not the run's own config (which would say finished). A folder whose
  // config no longer reads matches only by its text's hash.
  const fs::path config_file = run_dir / "config.yaml";
  try {
    if (fs::exists(config_file)) {
      const std::string text = ReadFileOrThrow(config_file, InputKind::kConfig);
      info.saved_text_hash = FileHashOfText(text);
      TrainingConfig saved = TrainingConfigFromYaml(LoadYamlString(text, config_file.string()), config_file.string());
      if (manifest_iterations) saved.max_iterations = *manifest_iterations;
      if (manifest_env_steps) saved.max_env_steps = *manifest_env_steps;
      // Before the schema, a new policy's config without a pmtg section
      // trained the default PMTG of its day (per_leg until tg_simple): the
      // run's policy file says which.
      if (info.identity_schema < 2 && !saved.pmtg && saved.init_policy.empty() && fs::exists(run_dir / "policy.json"))
        saved.pmtg = LoadPolicy(run_dir / "policy.json").spec().pmtg;
      info.saved = std::move(saved);
    }
  } catch (const std::exception& e) {
    // Not an error here: only a match by identity needs it. Said, so that a
    // refusal has its cause.
    spdlog::warn("{}: the run's config no longer reads, so the run matches only a config of its exact text: {}",
                 config_file.string(), e.what());
    info.saved.reset();
  }
  try {
    if (fs::exists(run_dir / "checkpoint.json")) {
      const ArsCheckpoint cp = LoadArsCheckpoint(run_dir / "checkpoint.json");
      info.checkpoint_iteration = cp.state.iteration;
      info.checkpoint_env_steps = cp.state.env_steps;
    }
  } catch (const std::exception& e) {
    spdlog::warn("{}: unreadable checkpoint, treated as none when matching the folder: {}",
                 (run_dir / "checkpoint.json").string(), e.what());
    info.checkpoint_iteration = info.checkpoint_env_steps = -1;
  }
  return info;
}

FolderMatch MatchRunFolder(const RunSpec& spec, const RunFolderInfo& info, std::string* why) {
  const TrainingConfig& config = spec.config;
  auto other = [&](const std::string& m) {
    if (why) *why = m;
    return FolderMatch::kOther;
  };
  if (info.config_hash.empty()) return FolderMatch::kEmpty;
  if (info.identity_schema > kRunIdentitySchema)
    return other(
        fmt::format("this folder's run has identity schema {}, this program knows {} at most (a newer "
                    "hrlq wrote it)",
                    info.identity_schema, kRunIdentitySchema));
  if (!config.init_policy.empty() && !info.init_policy_hash.empty() && spec.init_policy_hash != info.init_policy_hash)
    return other(fmt::format("its initial policy {} has changed since the run was trained", config.init_policy));
  // Runs trained before the manifest kept the path's hash are not checked.
  if (!config.path.empty() && !info.path_hash.empty() && spec.path_hash != info.path_hash)
    return other(
        fmt::format("its path file {} describes another path (geometry, width, start, goal or time limit) "
                    "than the one the run was trained on",
                    config.path));
  if (info.config_hash == spec.config_hash) return FolderMatch::kSame;
  // The folder's identity, from its config and the files it was trained on
  // (the spec's where the manifest does not say).
  std::string identity, budget_free;
  if (info.saved) {
    const std::string& path_hash = info.path_hash.empty() ? spec.path_hash : info.path_hash;
    const std::string& policy_hash = info.init_policy_hash.empty() ? spec.init_policy_hash : info.init_policy_hash;
    identity = RunIdentity(*info.saved, path_hash, policy_hash, false);
    budget_free = RunIdentity(*info.saved, path_hash, policy_hash, true);
  }
  if (!identity.empty() && identity == spec.identity) return FolderMatch::kSame;
  if (budget_free.empty() || budget_free != spec.budget_free_identity)
    return other(fmt::format("this folder holds a run of another config ({} there, {} now)", info.config_hash,
                             spec.config_hash));
  if (info.checkpoint_iteration < 0)
    return other("this folder holds a run of the same config with another budget, and no checkpoint to continue from");
  const bool past = (config.max_iterations > 0 && info.checkpoint_iteration >= config.max_iterations) ||
                    (config.max_env_steps > 0 && info.checkpoint_env_steps >= config.max_env_steps);
  if (past)
    return other(fmt::format(
        "this folder holds a run of the same config that already went to {} iterations and {} env steps, past the "
        "budget now asked for (max_iterations {}, max_env_steps {}); a shorter run needs another folder",
        info.checkpoint_iteration, info.checkpoint_env_steps, config.max_iterations, config.max_env_steps));
  return FolderMatch::kLongerBudget;
}

bool IsRunFolder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::exists(dir / "manifest.json", ec) && fs::exists(dir / "config.yaml", ec);
}

std::vector<fs::path> RunFoldersIn(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir.string(), 0, "", fs::exists(dir, ec) ? "not a folder" : "no such folder");
  if (IsRunFolder(dir)) return {dir};
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it)
    if (it->is_directory() && IsRunFolder(it->path())) {
      out.push_back(it->path());
      it.disable_recursion_pending();
    }
  std::sort(out.begin(), out.end());
  if (out.empty())
    throw InputError(dir.string(), 0, "", "no run folders here (a run folder holds manifest.json and config.yaml)");
  return out;
}

std::string RunIdentityHash(const RunSpec& spec) {
  return RunIdentity(spec.config, spec.path_hash, spec.init_policy_hash, false);
}

std::vector<AdoptableRun> AdoptableRuns(const std::vector<fs::path>& dirs) {
  std::vector<AdoptableRun> out;
  PathCache paths;
  for (const fs::path& dir : dirs) {
    const RunFolderInfo info = ReadRunFolder(dir);
    auto skip = [&](const std::string& why) { spdlog::warn("{}: not adopted: {}", dir.string(), why); };
    if (info.status != "finished") {
      skip(info.status.empty() ? "no manifest" : "the run is " + info.status + ", not finished");
      continue;
    }
    RunSpec spec;
    try {
      spec = ResolveRun(LoadTrainingConfig((dir / "config.yaml").string()), &paths, ResolveMode::kProbe);
    } catch (const std::exception& e) {
      skip(std::string("its config does not read: ") + e.what());
      continue;
    }
    if (info.saved_text_hash != info.config_hash) {
      skip("its config.yaml is not the config the run was trained with (the manifest's config_hash differs)");
      continue;
    }
    std::string why;
    if (MatchRunFolder(spec, info, &why) != FolderMatch::kSame) {
      skip(why);
      continue;
    }
    out.push_back({dir, spec.identity});
  }
  return out;
}

const AdoptableRun* FindAdoptable(const std::vector<AdoptableRun>& runs, const RunSpec& spec) {
  for (const AdoptableRun& r : runs)
    if (r.identity == spec.identity) return &r;
  return nullptr;
}

void AdoptRunFolder(const fs::path& from, const TrainingConfig& config, const fs::path& to) {
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(ReadFileOrThrow(from / "manifest.json"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError((from / "manifest.json").string(), 0, "", std::string("corrupt manifest: ") + e.what());
  }
  manifest["config_hash"] = TrainingConfigHash(config);
  manifest["name"] = config.name;
  manifest["adopted_from"] = from.string();
  CreateOutputFolder(to);
  for (const auto& e : fs::directory_iterator(from)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name == "manifest.json" || name == "config.yaml" ||
        name.find(".tmp.") != std::string::npos)
      continue;
    WriteFileAtomic(to / name, ReadFileOrThrow(e.path()));
  }
  WriteFileAtomic(to / "config.yaml", TrainingConfigText(config));
  WriteFileAtomic(to / "manifest.json", manifest.dump(2) + "\n");
}

namespace {
// The text of progress.csv to keep when resuming at checkpoint iteration
// `iteration`: the header and the rows of iterations 1..iteration, as they
// are (evaluation cells may be NaN). Throws InputError, before anything is
// written, if the file is missing or rows are missing. Not resuming: the
// header alone.
std::string KeptProgressRows(const fs::path& progress_csv, const std::vector<std::string>& header, bool resumed,
                             int64_t iteration) {
  std::ostringstream ss;
  CsvWriter w(ss, header);
  if (resumed && !fs::exists(progress_csv))
    throw InputError(progress_csv.string(), 0, "",
                     fmt::format("missing, but the checkpoint is at iteration {}: its rows would be lost "
                                 "(restore the file, or start over with --restart)",
                                 iteration));
  if (!resumed) return ss.str();
  int64_t kept_rows = 0;
  ss << ProgressCsv::Read(progress_csv).RowsUpTo(iteration, &kept_rows);
  if (kept_rows != iteration)
    throw InputError(progress_csv.string(), 0, "",
                     fmt::format("has {} rows for iterations 1 to {}, the checkpoint's iterations: rows "
                                 "are missing (restore the file, or start over with --restart)",
                                 kept_rows, iteration));
  return ss.str();
}

}  // namespace

void RunFolder::Lock() { lock_ = std::make_unique<FolderLock>(dir_); }

void RunFolder::Start(const RunSpec& spec, nlohmann::json manifest, bool resumed, int64_t iteration) {
  const std::vector<std::string> header = IterationReport::CsvHeader();
  const std::string kept = KeptProgressRows(progress_csv(), header, resumed, iteration);
  manifest_ = std::move(manifest);
  CreateOutputFolder(dir_);
  WriteFileAtomic(dir_ / "config.yaml", TrainingConfigText(spec.config));
  WriteFileAtomic(this->manifest(), manifest_.dump(2) + "\n");
  WriteFileAtomic(progress_csv(), kept);
  csv_out_ = std::make_unique<std::ofstream>(progress_csv(), std::ios::app);
  csv_ = std::make_unique<CsvWriter>(*csv_out_, header, CsvWriter::Text::kPlain, /*header_written=*/true);
}

void RunFolder::AppendProgress(const std::vector<double>& row) {
  csv_->Row(row);
  csv_out_->flush();
}

void RunFolder::CloseProgress() {
  if (csv_out_) csv_out_->close();
}

void RunFolder::WritePolicy(const HierarchicalPolicy& policy) const { SavePolicy(policy, this->policy()); }

void RunFolder::Finish(const nlohmann::json& fields) {
  manifest_["status"] = "finished";
  manifest_["finished_at"] = NowIso();
  for (const auto& [k, v] : fields.items()) manifest_[k] = v;
  WriteFileAtomic(manifest(), manifest_.dump(2) + "\n");
}

void RunFolder::MarkFailed(const std::string& error, int64_t iterations) noexcept {
  try {
    manifest_["status"] = "failed";
    manifest_["failed_at"] = NowIso();
    manifest_["error"] = error;
    if (iterations >= 0) manifest_["iterations"] = iterations;
    WriteFileAtomic(manifest(), manifest_.dump(2) + "\n");
  } catch (const std::exception&) {
    // The original error is the one to report.
  }
}

}  // namespace hrlq
