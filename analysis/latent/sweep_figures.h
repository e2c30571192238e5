#pragma once
// Figures of a latent sweep: the arrow field (one arrow per latent command at
// its place in the latent plane, pointing where the robot went from its start
// heading, which is up; length proportional to the distance covered; coloured
// by its place, plot::LatentColor) and the tracks of the same commands in the
// same colours, in the start frame (start at the origin heading up).
#include "latent/latent_sweep.h"
#include "plot/figure.h"

namespace hrlq::latent {

plot::Panel ArrowFieldPanel(const SweepResult& result, SweepSet set, const std::string& title);
plot::Panel TracksPanel(const SweepResult& result, SweepSet set, const std::string& title);
// Both side by side.
plot::Figure SweepFigure(const SweepResult& result, SweepSet set, const std::string& title);

}  // namespace hrlq::latent
