#include "control/path_episode.h"

#include <fmt/format.h>

#include <cmath>

#include "control/rollout.h"
#include "core/error.h"
#include "sim/robot_model.h"

namespace hrlq {
namespace {
PmtgOptions WithPeriod(PmtgOptions p, double period_s) {
  p.control_period_s = period_s;
  return p;
}
}  // namespace

PathEpisode::PathEpisode(std::shared_ptr<const Path> path, const PathEpisodeOptions& options)
    : path_(std::move(path)),
      options_(options),
      pmtg_(WithPeriod(options.pmtg, options.sim.control_period_s), "pmtg") {
  HRLQ_CHECK(path_ != nullptr, "a path episode needs a path");
  std::string err;
  if (!options_.sim.IsValid(&err)) throw FieldError("sim", 0, err);
  options_.pmtg.control_period_s = options_.sim.control_period_s;
  sim_ = std::make_unique<MinitaurSim>(RobotModel::Create(options_.sim.model), options_.sim);
  task_ = std::make_unique<PathTask>(path_, options_.task);
}

void PathEpisode::Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
  HRLQ_CHECK(obs.size() == kObsDim, "a path episode's observation has 16 values");
  const BaseState b = sim_->TrueBase();
  PolicySpec view;
  view.high_level_input = options_.input;
  const PolicyObservation o = PolicyView(view, *path_, b.position.head<2>(), RollPitchYaw(b.orientation)[2],
                                         sim_->Observe().Imu());
  obs[0] = o.x_m;
  obs[1] = o.y_m;
  obs[2] = std::cos(o.yaw_rad);
  obs[3] = std::sin(o.yaw_rad);
  pmtg_.Observe(pmtg_state_, obs.segment(4, kPmtgStateDim));
  obs.segment(4 + kPmtgStateDim, kImuDim) = o.imu;
}

void PathEpisode::Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs) {
  const Pose2& start = path_->start();
  sim_->Reset(start.xy.x(), start.xy.y(), start.yaw_rad, noise_seed);
  task_->Reset(sim_->CenterOfMass().head<2>());
  pmtg_.Reset(&pmtg_state_);
  steps_ = 0;
  Observe(obs);
}

PathEpisodeStep PathEpisode::Step(const Eigen::Ref<const Vec16>& action, Eigen::Ref<Eigen::VectorXd> obs) {
  HRLQ_CHECK(!task_->done(), "a path episode is not stepped once it is over");
  const PmtgOutput out = pmtg_.Step(action, &pmtg_state_);
  sim_->Step(out.motor_angles);
  ++steps_;
  const PathTaskStep ts = task_->Step(sim_->CenterOfMass().head<2>(), sim_->HasFallen(), sim_->time_s());
  PathEpisodeStep r;
  r.reward = ts.reward;
  r.termination = task_->termination();
  r.truncated = r.termination == Termination::kTimeLimit;
  r.terminated = task_->done() && !r.truncated;
  Observe(obs);
  return r;
}

Vec16 FlatLowLevelOutputs(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                          const Eigen::Ref<const Eigen::VectorXd>& obs) {
  if (policy.method() != PolicyMethod::kFlat)
    throw InputError("policy", 0, "method",
                     fmt::format("a {} policy has a high level; the low-level path episode needs a flat one",
                                 MethodName(policy.method())));
  HRLQ_CHECK(obs.size() == PathEpisode::kObsDim, "a flat policy reads 16 values");
  // As HierarchicalPolicy::Act for a flat policy: every input normalised.
  Eigen::VectorXd z = obs;
  z.array() = (z.array() - norm.mean.array()) / norm.std.array();
  Eigen::VectorXd y(kPmtgActionDim);
  policy.low_level().linear.Apply(z, y);
  return y;
}

}  // namespace hrlq
