#include "task/path_task.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"

namespace hrlq {

const char* ToString(Termination t) {
  switch (t) {
    case Termination::kRunning: return "running";
    case Termination::kLeftPath: return "left_path";
    case Termination::kFell: return "fell";
    case Termination::kGoal: return "goal";
    case Termination::kTimeLimit: return "time_limit";
    case Termination::kNoProgress: return "no_progress";
  }
  return "unknown";
}

std::optional<Termination> TerminationFromString(std::string_view s) {
  for (Termination t : {Termination::kRunning, Termination::kLeftPath, Termination::kFell, Termination::kGoal,
                        Termination::kTimeLimit, Termination::kNoProgress})
    if (s == ToString(t)) return t;
  return std::nullopt;
}

bool PathTaskOptions::IsValid(std::string* error) const {
  if (goal_radius_m && !(std::isfinite(*goal_radius_m) && *goal_radius_m > 0)) {
    if (error) *error = fmt::format("goal_radius_m = {}: must be a finite number > 0", *goal_radius_m);
    return false;
  }
  if (time_limit_s && !(std::isfinite(*time_limit_s) && *time_limit_s > 0)) {
    if (error) *error = fmt::format("time_limit_s = {}: must be a finite number > 0", *time_limit_s);
    return false;
  }
  if (!(std::isfinite(no_progress_s) && no_progress_s >= 0)) {
    if (error) *error = fmt::format("no_progress_s = {}: must be a finite number >= 0 (0: off)", no_progress_s);
    return false;
  }
  if (!(std::isfinite(no_progress_m) && no_progress_m > 0)) {
    if (error) *error = fmt::format("no_progress_m = {}: must be a finite number > 0", no_progress_m);
    return false;
  }
  return true;
}

PathTask::PathTask(std::shared_ptr<const Path> path, const PathTaskOptions& options) : path_(std::move(path)) {
  HRLQ_CHECK(path_ != nullptr, "PathTask needs a path");
  std::string error;
  if (!options.IsValid(&error)) throw InputError("path task options", 0, "", error);
  goal_radius_m_ = options.goal_radius_m.value_or(path_->goal_radius_m());
  time_limit_s_ = options.time_limit_s.value_or(path_->time_limit_s());
  no_progress_s_ = options.no_progress_s;
  no_progress_m_ = options.no_progress_m;
  Reset(path_->start().xy);
}

void PathTask::Observe(const Eigen::Vector2d& xy) {
  state_.position = xy;
  state_.goal_distance_m = (xy - path_->goal()).norm();
  state_.projection = path_->Project(xy);
  state_.inside = path_->Inside(state_.projection);
}

void PathTask::Reset(const Eigen::Vector2d& xy) {
  HRLQ_CHECK(std::isfinite(xy.x()) && std::isfinite(xy.y()), "PathTask::Reset: position not finite");
  state_ = PathTaskState{};
  Observe(xy);
  state_.start_s_m = state_.projection.s_m;
  state_.max_s_m = state_.projection.s_m;
  state_.progress_mark_s_m = state_.max_s_m;
}

PathTaskStep PathTask::Step(const Eigen::Vector2d& xy, bool fallen, double time_s) {
  HRLQ_CHECK(!done(), "PathTask::Step after the episode ended; call Reset");
  HRLQ_CHECK(std::isfinite(xy.x()) && std::isfinite(xy.y()) && std::isfinite(time_s),
             "PathTask::Step: position or time not finite");
  const double before = state_.goal_distance_m;
  Observe(xy);
  PathTaskStep out;
  out.reward = before - state_.goal_distance_m;
  state_.episode_return += out.reward;
  state_.steps += 1;
  state_.time_s = time_s;
  // The arc length of a point off the region means nothing (it may project
  // onto another part of the path), so only positions inside count.
  if (state_.inside) state_.max_s_m = std::max(state_.max_s_m, state_.projection.s_m);
  if (state_.max_s_m >= state_.progress_mark_s_m + no_progress_m_) {
    state_.progress_mark_s_m = state_.max_s_m;
    state_.progress_mark_time_s = time_s;
  }

  Termination t = Termination::kRunning;
  if (fallen)
    t = Termination::kFell;
  else if (state_.goal_distance_m <= goal_radius_m_)
    t = Termination::kGoal;
  else if (!state_.inside)
    t = Termination::kLeftPath;
  else if (time_s >= time_limit_s_ - 1e-9)
    t = Termination::kTimeLimit;
  else if (no_progress_s_ > 0 && time_s - state_.progress_mark_time_s >= no_progress_s_ - 1e-9)
    t = Termination::kNoProgress;
  state_.termination = t;
  out.termination = t;
  out.done = t != Termination::kRunning;
  return out;
}

}  // namespace hrlq
