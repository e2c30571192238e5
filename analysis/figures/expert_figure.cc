#include "figures/expert_figure.h"

#include <fmt/format.h>

#include <algorithm>

#include "control/rollout.h"
#include "core/error.h"
#include "core/random.h"
#include "sim/minitaur_sim.h"

namespace hrlq::figures {

std::vector<SteeringTrack> RunSteeringTracks(const HierarchicalPolicy& expert, int count, int steps,
                                             const SimOptions& options, uint64_t seed) {
  if (expert.method() != PolicyMethod::kExpert)
    throw InputError("--policy", 0, "method",
                     fmt::format("a {} policy has no steering input; this figure needs an expert policy",
                                 MethodName(expert.method())));
  HRLQ_CHECK(count >= 2 && steps >= 1, "count >= 2 and steps >= 1");
  MinitaurSim sim(RobotModel::Create(options.model), options);
  std::vector<SteeringTrack> out;
  for (int i = 0; i < count; ++i) {
    SteeringTrack t;
    t.steering = -1.0 + 2.0 * i / (count - 1);
    const FixedCommandEpisode e =
        RunFixedCommandEpisode(expert, expert.normalisation(), sim, Eigen::VectorXd::Constant(1, t.steering), steps,
                               Pose2{}, DeriveSeed(seed, {static_cast<uint64_t>(i)}));
    t.fell = e.fell;
    for (const TrajectorySample& s : e.trajectory) t.com_xy.push_back(s.com);
    out.push_back(std::move(t));
  }
  return out;
}

plot::Color SteeringColor(double s) {
  const plot::Color blue{30, 90, 220}, grey{120, 120, 120}, red{220, 40, 30};
  return s < 0 ? plot::Mix(grey, blue, -s) : plot::Mix(grey, red, s);
}

plot::Panel SteeringPanel(const std::vector<SteeringTrack>& tracks, const std::string& title) {
  plot::Panel p;
  p.title = title;
  p.x_label = "x (m)";
  p.y_label = "y (m)";
  p.equal_aspect = true;
  p.grid = true;
  p.legend = plot::LegendPosition::kOutsideRight;
  for (const SteeringTrack& t : tracks) {
    plot::Line l;
    l.color = SteeringColor(t.steering);
    l.width = 2;
    l.label = fmt::format("steering {:+.2f}{}", t.steering, t.fell ? " (fell)" : "");
    for (const auto& q : t.com_xy) l.x.push_back(q.x()), l.y.push_back(q.y());
    p.Add(l);
  }
  plot::Markers start;
  start.x = {0};
  start.y = {0};
  start.shape = plot::MarkerShape::kTriangle;
  p.Add(start);
  // Tracks run mostly along x: with equal axes a data-fitted y range would
  // squash the panel into a strip. Hold y to at least 0.6 of the x span,
  // centred on the tracks, so that the turns stay readable.
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (const SteeringTrack& t : tracks)
    for (const auto& q : t.com_xy) {
      x0 = std::min(x0, q.x()), x1 = std::max(x1, q.x());
      y0 = std::min(y0, q.y()), y1 = std::max(y1, q.y());
    }
  const double margin = 0.05 * std::max(x1 - x0, 1e-3);
  const double height = std::max(y1 - y0, 0.6 * (x1 - x0)) + 2 * margin, mid = 0.5 * (y0 + y1);
  p.x_range = plot::AxisRange{x0 - margin, x1 + margin};
  p.y_range = plot::AxisRange{mid - 0.5 * height, mid + 0.5 * height};
  return p;
}

}  // namespace hrlq::figures
