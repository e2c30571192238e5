#pragma once
// Figures of a replay, through the analysis plotting layer (plot/figure.h,
// figures/path_figure.h):
//  - the hardware figure (the paper's): the path region, the real runs
//    (bright, with a dot at each reconstructed high-level decision) and the
//    simulated runs (thin, grey-blue), all segments on one top-down panel;
//  - the reconstructed high-level timeline: each latent command component
//    over time, held between decisions, a dot at each decision, one panel
//    per real run (up to 4), then the first segment's first simulated run
//    of each simulation (nominal, identified), whose decisions are its own;
//  - per-motor angles, real (the robot log) against the first simulated run
//    (of each simulation: nominal and identified), of the first real run of
//    the first segment: 8 panels.
#include <filesystem>
#include <vector>

#include "plot/figure.h"
#include "replay/replay.h"

namespace hrlq::replay {

plot::Figure HardwareFigure(const std::vector<SegmentResult>& segments, const Path& path, int width_px = 900,
                            int height_px = 700);
plot::Figure TimelineFigure(const std::vector<SegmentResult>& segments, int command_dim, int width_px = 900,
                            int height_px = 500);
// The first `window_s` seconds (a few gait cycles; more is unreadable).
plot::Figure MotorFigure(const SegmentResult& segment, int width_px = 1200, int height_px = 600, double window_s = 3.0);

// hardware.png, timeline.png, motors.png (and .pdf with `pdf`) in `dir`.
std::vector<std::filesystem::path> WriteReplayFigures(const std::vector<SegmentResult>& segments, const Path& path,
                                                      int command_dim, const std::filesystem::path& dir, bool pdf);

}  // namespace hrlq::replay
