// The compiled part of the Python module `hrlq` (python/hrlq/__init__.py
// wraps it in gymnasium's conventions): the low-level path episode, policy
// files, evaluation as `hrl eval` runs it, and the readers of run folders and
// tables. The simulation runs with the GIL released. Every InputError (a bad
// file, field or argument) is a ValueError naming it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "control/evaluation.h"
#include "control/path_episode.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/random.h"
#include "io/sim_config.h"
#include "learn/ars.h"
#include "learn/learning_curve.h"
#include "task/path_io.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace hrlq::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A 1-D float64 array of `n` values from `a`, or ValueError naming `what`.
Eigen::Map<const Eigen::VectorXd> Vector(const Array& a, int n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw InputError(
        what, 0, "", "expected a 1-D array of " + std::to_string(n) + " numbers, got shape " + [&] {
          std::string s = "(";
          for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
          return s + (a.ndim() == 1 ? ",)" : ")");
        }());
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

py::array_t<double> ToArray(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

// The simulation of a preset or a config file, with the IMU noise the
// caller asks for (standard deviations; None: the preset's or file's).
struct Noise {
  std::optional<double> imu_rad, imu_rate_radps;
};
SimOptions SimOf(const std::string& preset, const fs::path& sim_config);
SimOptions SimFrom(const std::string& preset, const fs::path& sim_config, const Noise& noise = {}) {
  SimOptions o = SimOf(preset, sim_config);
  auto set = [](const char* what, const std::optional<double>& v, double* field) {
    if (!v) return;
    if (!(std::isfinite(*v) && *v >= 0 && *v <= 1))
      throw InputError(what, 0, "", "must be in [0, 1], got " + std::to_string(*v));
    *field = *v;
  };
  set("imu_noise_rad", noise.imu_rad, &o.sensors.noise_rpy_rad);
  set("imu_rate_noise_radps", noise.imu_rate_radps, &o.sensors.noise_rate_radps);
  return o;
}
SimOptions SimOf(const std::string& preset, const fs::path& sim_config) {
  if (!sim_config.empty()) return LoadSimOptions(sim_config.string());
  const auto names = SimOptions::PresetNames();
  if (std::find(names.begin(), names.end(), preset) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError("preset", 0, "", "unknown preset '" + preset + "' (" + list + ")");
  }
  return SimOptions::Preset(preset);
}

HighLevelInput InputFrom(const std::string& observation) {
  if (observation == "pose") return HighLevelInput::kPose;
  if (observation == "path") return HighLevelInput::kPathFrame;
  throw InputError("observation", 0, "", "expected 'pose' or 'path', got '" + observation + "'");
}

void CheckTimeLimit(double time_limit_s) {
  if (!(std::isfinite(time_limit_s) && time_limit_s >= 0 && time_limit_s <= 3600))
    throw InputError("time_limit_s", 0, "",
                     "must be in [0, 3600] s (0: the path file's), got " + std::to_string(time_limit_s));
}

struct Policy {
  explicit Policy(const fs::path& policy_file)
      : file(policy_file.string()), policy(LoadPolicy(policy_file)), norm(policy.normalisation()) {}
  std::string file;
  HierarchicalPolicy policy;
  ObsNormalisation norm;
};

// What both episodes' bindings share: the observation buffer, reset, the
// checks of a step's action, the step with the GIL released, and info.
template <class E>
class Stepper {
 public:
  py::array_t<double> Reset(uint64_t noise_seed) {
    {
      py::gil_scoped_release release;
      episode_->Reset(noise_seed, obs_);
    }
    started_ = true;
    return ToArray(obs_);
  }

  // (obs, reward, terminated, truncated, low-level steps of the step).
  py::tuple Step(const Array& action) {
    if (!started_) throw InputError("step", 0, "", "call reset() first");
    if (episode_->done()) throw InputError("step", 0, "", "the episode is over; call reset()");
    const Eigen::Map<const Eigen::VectorXd> a = Vector(action, ActionDim(), "action");
    for (int i = 0; i < a.size(); ++i)
      if (!std::isfinite(a[i]))
        throw InputError("action", 0, "", "holds a NaN or infinite value at " + std::to_string(i));
    const Eigen::VectorXd u = a;
    PathEpisodeStep s;
    {
      py::gil_scoped_release release;
      s = episode_->Step(u, obs_);
    }
    return py::make_tuple(ToArray(obs_), s.reward, s.terminated, s.truncated, s.low_level_steps);
  }

  py::dict Info() const {
    py::dict d;
    const Eigen::Vector3d p = episode_->base_position(), rpy = episode_->base_rpy();
    d["progress"] = episode_->progress();
    d["goal_reached"] = episode_->termination() == Termination::kGoal;
    d["fell"] = episode_->fell();
    d["termination"] = std::string(ToString(episode_->termination()));
    d["position"] = py::make_tuple(p.x(), p.y(), p.z());
    d["yaw"] = rpy.z();
    d["time_s"] = episode_->time_s();
    d["steps"] = episode_->steps();
    d["along_path_m"] = episode_->along_path_m();
    d["episode_return"] = episode_->episode_return();
    return d;
  }

  double ControlPeriod() const { return episode_->control_period_s(); }
  E& episode() { return *episode_; }
  const E& episode() const { return *episode_; }
  virtual int ActionDim() const = 0;
  virtual ~Stepper() = default;

 protected:
  void Start(std::unique_ptr<E> e) {
    episode_ = std::move(e);
    obs_.setZero(E::kObsDim);
  }

 private:
  std::unique_ptr<E> episode_;
  Eigen::VectorXd obs_;
  bool started_ = false;
};

class Episode : public Stepper<PathEpisode> {
 public:
  Episode(const fs::path& path_file, const std::string& preset, const fs::path& sim_config, double time_limit_s,
          const py::object& pmtg, const std::string& observation, const Noise& noise) {
    CheckTimeLimit(time_limit_s);
    PathEpisodeOptions o;
    o.sim = SimFrom(preset, sim_config, noise);
    o.input = InputFrom(observation);
    if (time_limit_s > 0) o.task.time_limit_s = time_limit_s;
    if (pmtg.is_none()) {
      o.pmtg = PmtgOptions{};
    } else if (py::isinstance<Policy>(pmtg)) {
      o.pmtg = pmtg.cast<const Policy&>().policy.spec().pmtg;
    } else if (py::isinstance<py::str>(pmtg)) {
      const std::string g = pmtg.cast<std::string>();
      if (g == "tg_simple")
        o.pmtg = PmtgOptions::TgSimpleDefaults();
      else if (g == "per_leg")
        o.pmtg = PmtgOptions::PerLegDefaults();
      else
        throw InputError("pmtg", 0, "", "expected a Policy, 'tg_simple' or 'per_leg', got '" + g + "'");
    } else {
      throw InputError("pmtg", 0, "", "expected a Policy, 'tg_simple' or 'per_leg'");
    }
    Start(std::make_unique<PathEpisode>(LoadPathFile(path_file), o));
  }

  int ActionDim() const override { return PathEpisode::kActionDim; }
};

class HighEpisode : public Stepper<HighLevelEpisode> {
 public:
  HighEpisode(const fs::path& path_file, const Policy& policy, const std::string& preset, const fs::path& sim_config,
              double time_limit_s, const Noise& noise) {
    CheckTimeLimit(time_limit_s);
    PathTaskOptions task;
    if (time_limit_s > 0) task.time_limit_s = time_limit_s;
    Start(std::make_unique<HighLevelEpisode>(LoadPathFile(path_file), policy.policy, SimFrom(preset, sim_config, noise),
                                             task));
  }
  int ActionDim() const override { return episode().action_dim(); }
  int MinDuration() const { return episode().policy().spec().min_duration_steps; }
  int MaxDuration() const { return episode().policy().spec().max_duration_steps; }
};

// N low-level path episodes stepped together, each in its own simulation,
// over `threads` OpenMP threads with the GIL released. Env i runs the
// episodes of a PathEnv seeded root + i (as gymnasium's vector envs seed
// theirs), so the results do not depend on the number of threads. An env
// whose episode ends is reset at once (gymnasium's same-step autoreset):
// the returned observation is its next episode's first, the last one is
// returned beside it.
class VectorEpisode {
 public:
  VectorEpisode(const fs::path& path_file, int num_envs, const std::string& preset, const fs::path& sim_config,
                double time_limit_s, const py::object& pmtg, const std::string& observation, int threads,
                const Noise& noise)
      : threads_(threads) {
    if (num_envs < 1 || num_envs > 4096)
      throw InputError("num_envs", 0, "", "must be in [1, 4096], got " + std::to_string(num_envs));
    if (threads < 1 || threads > 1024)
      throw InputError("threads", 0, "", "must be in [1, 1024], got " + std::to_string(threads));
    for (int i = 0; i < num_envs; ++i)
      envs_.push_back(std::make_unique<Episode>(path_file, preset, sim_config, time_limit_s, pmtg, observation, noise));
    next_.assign(num_envs, 0);
  }
  int size() const { return static_cast<int>(envs_.size()); }

  py::array_t<double> Reset(uint64_t root) {
    root_ = root;
    const int n = size();
    py::array_t<double> obs({static_cast<py::ssize_t>(n), py::ssize_t{PathEpisode::kObsDim}});
    double* out = obs.mutable_data();
    {
      py::gil_scoped_release release;
#pragma omp parallel for num_threads(threads_) schedule(static)
      for (int i = 0; i < n; ++i) {
        next_[i] = 0;
        StartNext(i, out + static_cast<size_t>(i) * PathEpisode::kObsDim);
      }
    }
    started_ = true;
    return obs;
  }

  py::tuple Step(const py::array_t<double, py::array::c_style | py::array::forcecast>& actions) {
    if (!started_) throw InputError("step", 0, "", "call reset() first");
    const int n = size();
    if (actions.ndim() != 2 || actions.shape(0) != n || actions.shape(1) != PathEpisode::kActionDim)
      throw InputError("actions", 0, "",
                       "expected an array of shape (" + std::to_string(n) + ", 16), got " +
                           std::to_string(actions.ndim()) + " dimensions");
    const double* a = actions.data();
    for (py::ssize_t i = 0; i < actions.size(); ++i)
      if (!std::isfinite(a[i]))
        throw InputError("actions", 0, "", "holds a NaN or infinite value (env " + std::to_string(i / 16) + ")");
    const auto N = static_cast<py::ssize_t>(n);
    py::array_t<double> obs({N, py::ssize_t{16}}), final_obs({N, py::ssize_t{16}}), reward(N), progress(N),
        episode_return(N);
    py::array_t<bool> terminated(N), truncated(N), goal(N), fell(N);
    double *o = obs.mutable_data(), *fo = final_obs.mutable_data(), *rw = reward.mutable_data(),
           *pg = progress.mutable_data(), *er = episode_return.mutable_data();
    bool *te = terminated.mutable_data(), *tr = truncated.mutable_data(), *gl = goal.mutable_data(),
         *fl = fell.mutable_data();
    {
      py::gil_scoped_release release;
#pragma omp parallel for num_threads(threads_) schedule(static)
      for (int i = 0; i < n; ++i) {
        PathEpisode& e = envs_[i]->episode();
        double* oi = o + static_cast<size_t>(i) * 16;
        const Vec16 u = Eigen::Map<const Vec16>(a + static_cast<size_t>(i) * 16);
        const PathEpisodeStep s = e.Step(u, Eigen::Map<Eigen::VectorXd>(oi, 16));
        rw[i] = s.reward;
        te[i] = s.terminated;
        tr[i] = s.truncated;
        pg[i] = e.progress();
        er[i] = e.episode_return();
        gl[i] = e.termination() == Termination::kGoal;
        fl[i] = e.fell();
        std::copy(oi, oi + 16, fo + static_cast<size_t>(i) * 16);
        if (s.terminated || s.truncated) StartNext(i, oi);
      }
    }
    py::dict info;
    info["final_observation"] = final_obs;
    info["progress"] = progress;
    info["episode_return"] = episode_return;
    info["goal_reached"] = goal;
    info["fell"] = fell;
    return py::make_tuple(obs, reward, terminated, truncated, info);
  }

 private:
  void StartNext(int i, double* obs) {
    envs_[i]->episode().Reset(DeriveSeed(root_ + static_cast<uint64_t>(i), {next_[i]}),
                              Eigen::Map<Eigen::VectorXd>(obs, PathEpisode::kObsDim));
    ++next_[i];
  }

  int threads_;
  uint64_t root_ = 0;
  std::vector<std::unique_ptr<Episode>> envs_;
  std::vector<uint64_t> next_;
  bool started_ = false;
};

py::dict Columns(const CsvTable& t) {
  py::dict d;
  for (size_t c = 0; c < t.header.size(); ++c) {
    const std::string& name = t.header[c];
    if (std::find(t.text_columns.begin(), t.text_columns.end(), name) != t.text_columns.end()) {
      py::list cells;
      for (size_t r = 0; r < t.rows.size(); ++r) cells.append(t.Text(r, name));
      d[name.c_str()] = cells;
      continue;
    }
    py::array_t<double> col(static_cast<py::ssize_t>(t.rows.size()));
    for (size_t r = 0; r < t.rows.size(); ++r) col.mutable_data()[r] = t.rows[r][c];
    d[name.c_str()] = col;
  }
  return d;
}

}  // namespace

}  // namespace hrlq::python

using namespace hrlq;
using namespace hrlq::python;

PYBIND11_MODULE(_hrlq, m) {
  m.doc() = "hrlq: the simulated Minitaur path task, policies and results (compiled part)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Policy>(m, "Policy", "A policy file (hrl train's policy.json)")
      .def(py::init<const fs::path&>(), py::arg("file"))
      .def_property_readonly("file", [](const Policy& p) { return p.file; })
      .def_property_readonly("method", [](const Policy& p) { return std::string(MethodName(p.policy.method())); })
      .def_property_readonly("command_dim", [](const Policy& p) { return p.policy.spec().CommandDim(); })
      .def_property_readonly("num_parameters", [](const Policy& p) { return p.policy.NumParameters(); })
      .def_property_readonly("control_period_s", [](const Policy& p) { return p.policy.spec().pmtg.control_period_s; })
      .def(
          "flat_outputs",
          [](const Policy& p, const Array& obs) {
            const Eigen::Map<const Eigen::VectorXd> o = Vector(obs, PathEpisode::kObsDim, "obs");
            return ToArray(FlatLowLevelOutputs(p.policy, p.norm, o));
          },
          py::arg("obs"), "A flat policy's 16 PMTG inputs for a PathEpisode observation")
      .def(
          "high_level_outputs",
          [](const Policy& p, const Array& obs) {
            const Eigen::Map<const Eigen::VectorXd> o = Vector(obs, HighLevelEpisode::kObsDim, "obs");
            return ToArray(HighLevelOutputs(p.policy, p.norm, o));
          },
          py::arg("obs"),
          "A latent or expert policy's k + 1 raw high-level outputs for a HighLevelEpisode observation");

  py::class_<Episode>(m, "PathEpisode", "One low-level path episode, stepped from Python")
      .def(py::init([](const fs::path& path, const std::string& preset, const fs::path& sim_config, double time_limit_s,
                       const py::object& pmtg, const std::string& observation, std::optional<double> imu_noise_rad,
                       std::optional<double> imu_rate_noise_radps) {
             return std::make_unique<Episode>(path, preset, sim_config, time_limit_s, pmtg, observation,
                                              Noise{imu_noise_rad, imu_rate_noise_radps});
           }),
           py::arg("path"), py::arg("preset") = "default", py::arg("sim_config") = "", py::arg("time_limit_s") = 0.0,
           py::arg("pmtg") = py::none(), py::arg("observation") = "pose", py::arg("imu_noise_rad") = py::none(),
           py::arg("imu_rate_noise_radps") = py::none())
      .def("reset", &Episode::Reset, py::arg("noise_seed"))
      .def("step", &Episode::Step, py::arg("action"))
      .def("info", &Episode::Info)
      .def_property_readonly("control_period_s", &Episode::ControlPeriod)
      .def_property_readonly_static("obs_dim", [](py::object) { return PathEpisode::kObsDim; })
      .def_property_readonly_static("action_dim", [](py::object) { return PathEpisode::kActionDim; });

  py::class_<VectorEpisode>(m, "VectorPathEpisode", "N low-level path episodes in C++ threads, autoreset")
      .def(py::init([](const fs::path& path, int num_envs, const std::string& preset, const fs::path& sim_config,
                       double time_limit_s, const py::object& pmtg, const std::string& observation, int threads,
                       std::optional<double> imu_noise_rad, std::optional<double> imu_rate_noise_radps) {
             return std::make_unique<VectorEpisode>(path, num_envs, preset, sim_config, time_limit_s, pmtg, observation,
                                                    threads, Noise{imu_noise_rad, imu_rate_noise_radps});
           }),
           py::arg("path"), py::arg("num_envs"), py::arg("preset") = "default", py::arg("sim_config") = "",
           py::arg("time_limit_s") = 0.0, py::arg("pmtg") = py::none(), py::arg("observation") = "pose",
           py::arg("threads") = 1, py::arg("imu_noise_rad") = py::none(), py::arg("imu_rate_noise_radps") = py::none())
      .def("reset", &VectorEpisode::Reset, py::arg("root_seed"))
      .def("step", &VectorEpisode::Step, py::arg("actions"))
      .def_property_readonly("num_envs", &VectorEpisode::size);

  py::class_<HighEpisode>(m, "HighLevelEpisode", "A path episode at the high-level step over a policy's low level")
      .def(py::init([](const fs::path& path, const Policy& policy, const std::string& preset,
                       const fs::path& sim_config, double time_limit_s, std::optional<double> imu_noise_rad,
                       std::optional<double> imu_rate_noise_radps) {
             return std::make_unique<HighEpisode>(path, policy, preset, sim_config, time_limit_s,
                                                  Noise{imu_noise_rad, imu_rate_noise_radps});
           }),
           py::arg("path"), py::arg("policy"), py::arg("preset") = "default", py::arg("sim_config") = "",
           py::arg("time_limit_s") = 0.0, py::arg("imu_noise_rad") = py::none(),
           py::arg("imu_rate_noise_radps") = py::none())
      .def("reset", &HighEpisode::Reset, py::arg("noise_seed"))
      .def("step", &HighEpisode::Step, py::arg("action"))
      .def("info", &HighEpisode::Info)
      .def_property_readonly("action_dim", &HighEpisode::ActionDim)
      .def_property_readonly("min_duration_steps", &HighEpisode::MinDuration)
      .def_property_readonly("max_duration_steps", &HighEpisode::MaxDuration)
      .def_property_readonly_static("obs_dim", [](py::object) { return HighLevelEpisode::kObsDim; });

  m.def(
      "path_geometry",
      [](const fs::path& file) {
        const auto p = LoadPathFile(file);
        auto xy = [](const std::vector<Eigen::Vector2d>& v) {
          py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
          for (size_t i = 0; i < v.size(); ++i) {
            a.mutable_at(i, 0) = v[i].x();
            a.mutable_at(i, 1) = v[i].y();
          }
          return a;
        };
        py::dict d;
        d["name"] = p->name();
        d["centreline"] = xy(p->samples());
        d["left"] = xy(p->left_boundary());
        d["right"] = xy(p->right_boundary());
        d["start"] = py::make_tuple(p->start().xy.x(), p->start().xy.y(), p->start().yaw_rad);
        d["goal"] = py::make_tuple(p->goal().x(), p->goal().y());
        d["goal_radius_m"] = p->goal_radius_m();
        d["width_m"] = p->spec().width_m;
        d["length_m"] = p->Length();
        d["time_limit_s"] = p->spec().time_limit_s;
        return d;
      },
      py::arg("path"), "A path file's geometry: centreline, boundaries (n x 2 arrays), start, goal, width");

  m.def(
      "episode_seed", [](uint64_t root, uint64_t e) { return DeriveSeed(root, {e}); }, py::arg("root"),
      py::arg("episode"), "Episode e's sensor-noise seed under root seed `root`, as hrl eval derives it");

  m.def(
      "evaluate",
      [](const Policy& p, const fs::path& path_file, int episodes, uint64_t seed, const std::string& preset,
         const fs::path& sim_config, double time_limit_s, std::optional<double> imu_noise_rad,
         std::optional<double> imu_rate_noise_radps) {
        if (episodes < 1 || episodes > 100000)
          throw InputError("episodes", 0, "", "must be in [1, 100000], got " + std::to_string(episodes));
        CheckTimeLimit(time_limit_s);
        const SimOptions sim = SimFrom(preset, sim_config, Noise{imu_noise_rad, imu_rate_noise_radps});
        const auto path = LoadPathFile(path_file);
        EvaluationOptions o;
        o.episodes = episodes;
        o.seed = seed;
        o.time_limit_s = time_limit_s;
        std::vector<RolloutResult> results;
        EvaluationSummary s;
        {
          py::gil_scoped_release release;
          s = EvaluateOnPath(p.policy, path, sim, o, [&](int, const RolloutResult& r) { results.push_back(r); });
        }
        py::dict d;
        d["episodes"] = s.episodes;
        d["mean_return"] = s.mean_return;
        d["mean_along_path_m"] = s.mean_along_path_m;
        d["goals"] = s.goals;
        py::list per;
        for (const RolloutResult& r : results) {
          py::dict e;
          e["return"] = r.episode_return;
          e["steps"] = r.steps;
          e["duration_s"] = r.duration_s;
          e["termination"] = std::string(ToString(r.termination));
          e["goal_reached"] = r.reached_goal;
          e["progress"] = r.progress;
          e["along_path_m"] = r.along_path_m;
          per.append(e);
        }
        d["per_episode"] = per;
        return d;
      },
      py::arg("policy"), py::arg("path"), py::arg("episodes") = 1, py::arg("seed") = 0, py::arg("preset") = "default",
      py::arg("sim_config") = "", py::arg("time_limit_s") = 0.0, py::arg("imu_noise_rad") = py::none(),
      py::arg("imu_rate_noise_radps") = py::none(),
      "Episodes of a policy on a path, as hrl eval runs them (the same numbers); IMU noise as the envs take it");

  m.def(
      "read_progress",
      [](const fs::path& where) {
        fs::path f = where;
        if (fs::is_directory(f)) f /= "progress.csv";
        const ProgressCsv p = ProgressCsv::Read(f);  // the one reader of progress.csv
        p.Curve();                                   // its schema's checks
        return Columns(
            ParseNumericCsv(p.text(), p.source(), CsvSchema{{}, IterationReport::CsvHeader(), {}, {}, nullptr, false}));
      },
      py::arg("run"), "A run folder's progress.csv (or the file) as columns of numpy arrays");
  m.def(
      "read_table",
      [](const fs::path& file, const std::vector<std::string>& text_columns) {
        CsvSchema schema;
        schema.text = text_columns;
        schema.any_nonfinite = true;  // an aggregate's "never" is inf, a missing evaluation NaN
        return Columns(ReadNumericCsv(file, schema));
      },
      py::arg("file"), py::arg("text_columns") = std::vector<std::string>{},
      "A numeric CSV of the project (a trajectory, an experiment's summary.csv) as columns");
}
