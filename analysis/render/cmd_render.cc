// hrl render: replay a trajectory (or re-run a policy from its seed) off
// screen: PNG frames, a video, a composite still of several poses.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "core/checks.h"
#include "core/error.h"
#include "core/folder_lock.h"
#include "core/progress_line.h"
#include "core/staged_folder.h"
#include "figures/figure_inputs.h"
#include "render/frame_output.h"
#include "render/scene_renderer.h"
#include "sim/sim_options.h"
#include "task/path_io.h"

namespace hrlq::cli {
namespace {

namespace fs = std::filesystem;

// Poses on the composite still are at least this far apart (the Minitaur's
// body with its legs is about 0.4 m long), so that none covers another.
constexpr double kCompositeSpacingM = 0.45;

void RegisterRender(CLI::App& app) {
  auto* sub =
      app.add_subcommand("render", "Off-screen 3-D replay of an episode (OSMesa): PNG frames, video, composite still");
  struct Args {
    std::string item, path, out, camera = "follow", video = "render.mp4";
    uint64_t seed = 0;
    double fps = 30;
    int width = 640, height = 480, composite = 6;
    bool frames = false, no_frames = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--replay", a->item,
                  "a trajectory CSV (with joint angles), a run folder (its eval_trajectory.csv), or a policy file "
                  "re-run on the path from --seed")
      ->required();
  sub->add_option("--path", a->path, "path file (YAML)")->required();
  sub->add_option("--seed", a->seed, "sensor-noise seed when re-running a policy")->check(hrlq::cli::SeedValue());
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_option("--fps", a->fps, "frames per second of episode time")->check(cli::FiniteRange(1.0, 166.0));
  sub->add_option("--width", a->width, "frame width, px")->check(CLI::Range(16, 4096));
  sub->add_option("--height", a->height, "frame height, px")->check(CLI::Range(16, 4096));
  sub->add_option("--camera", a->camera, "follow | overhead")->check(CLI::IsMember({"follow", "overhead"}));
  sub->add_option("--video", a->video, "video file name in the output folder (.mp4 or .avi; empty: none)");
  sub->add_option(
         "--composite", a->composite,
         "at most this many poses on the composite still (overhead, evenly along the track and at least 0.45 m "
         "apart, each with its time; 0: none)")
      ->check(CLI::Range(0, 50));
  auto* frames = sub->add_flag("--frames", a->frames,
                               "also write every frame as a PNG (frame_00000.png ...; a few MB per episode)");
  sub->add_flag("--no-frames", a->no_frames, "no PNG frames (the default; kept for old scripts)")->excludes(frames);
  AddRunner(sub, [a] {
    // The video is one of the output folder's files, never a path out of it.
    std::string why;
    if (!a->video.empty() && !IsFolderName(a->video, &why))
      throw InputError("--video", 0, "", fmt::format("'{}' must be a file name inside --out: {}", a->video, why));
    const auto path = LoadPathFile(a->path);
    const figures::LabelledTrajectory t = figures::LoadTrajectoryItem(a->item, path, a->seed);
    const auto model = RobotModel::Create(SimOptions{}.model);
    const double dt =
        t.trajectory.samples.size() > 1 ? t.trajectory.samples[1].t_s - t.trajectory.samples[0].t_s : 0.006;
    const int every = std::max(1, static_cast<int>(std::lround(1.0 / (a->fps * dt))));
    const std::vector<render::RobotPose> poses = render::PosesFromTrajectory(model, t.trajectory, every);
    const fs::path out(a->out);
    std::error_code ec;
    fs::create_directories(out, ec);
    {
      std::ofstream probe(out / ".hrl_write_probe");
      if (!probe) throw InputError("--out", 0, "", fmt::format("cannot write into {}", out.string()));
    }
    fs::remove(out / ".hrl_write_probe", ec);
    const FolderLock lock(out);  // one writer per folder: frames of two renders never mix
    // Frames, video and composite go to a staging folder swapped in at the
    // end: a render stopped half-way leaves the old result whole.
    StagedFolder staged(out);
    const fs::path dir = staged.dir();

    render::RenderOptions ro;
    ro.width_px = a->width, ro.height_px = a->height;
    ro.camera = a->camera == "overhead" ? render::CameraMode::kOverhead : render::CameraMode::kFollow;
    render::SceneRenderer renderer(model, path, ro);
    std::unique_ptr<render::VideoFile> video;
    if (!a->video.empty())
      video = std::make_unique<render::VideoFile>(dir / a->video, 1.0 / (every * dt), a->width, a->height);
    const auto t0 = std::chrono::steady_clock::now();
    ProgressLine progress("render: frame", static_cast<long>(poses.size()));
    for (size_t i = 0; i < poses.size(); ++i) {
      const auto& img = renderer.Render({poses[i]});
      if (a->frames) render::SavePng(img, a->width, a->height, dir / fmt::format("frame_{:05d}.png", i));
      if (video) video->Add(img);
      progress.Report(static_cast<long>(i + 1), 30);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("{} frames ({:.1f} s of episode at {:.1f} frames/s) in {:.1f} s\n", poses.size(),
               poses.back().t_s - poses.front().t_s, 1.0 / (every * dt), wall);
    if (video) video->Finish();
    std::string composite_note;
    if (a->composite > 0) {
      render::RenderOptions co = ro;
      co.camera = render::CameraMode::kOverhead;
      co.width_px = std::max(a->width, 960), co.height_px = std::max(a->height, 720);
      render::SceneRenderer still(model, path, co);
      const std::vector<render::RobotPose> some = render::CompositePoses(poses, a->composite, kCompositeSpacingM);
      std::vector<uint8_t> image = still.Render(some);
      // Each pose's time beside it, and a length scale: what the still is
      // of, without the video.
      std::vector<render::ImageLabel> labels;
      for (const render::RobotPose& p : some)
        if (const auto px = still.PixelOf(p.base + Eigen::Vector3d(0, 0.3, 0)))
          labels.push_back({px->x(), px->y(), fmt::format("{:.1f} s", p.t_s)});
      // The scale in the bottom-left corner: 1 m on the ground at the path's
      // middle (the overhead camera is tilted a little, so it holds there).
      std::vector<render::ImageSegment> bar;
      const Eigen::Vector2d mid = path->samples()[path->samples().size() / 2];
      const auto b0 = still.PixelOf(Eigen::Vector3d(mid.x(), mid.y(), 0)),
                 b1 = still.PixelOf(Eigen::Vector3d(mid.x() + 1, mid.y(), 0));
      if (b0 && b1) {
        const double px = (*b1 - *b0).norm(), row = co.height_px - 0.06 * co.height_px, col = 0.04 * co.width_px;
        bar.push_back({col, row, col + px, row});
        labels.push_back({col + 0.5 * px, row - 0.04 * co.height_px, "1 m"});
      }
      render::DrawOverlay(&image, co.width_px, co.height_px, labels, bar);
      render::SavePng(image, co.width_px, co.height_px, dir / "composite.png");
      composite_note = fmt::format(
          "wrote {} ({} pose{}, {:.1f} s to {:.1f} s, at least {:g} m apart; times beside them, a 1 m scale)\n",
          (out / "composite.png").string(), some.size(), some.size() == 1 ? "" : "s", some.front().t_s, some.back().t_s,
          kCompositeSpacingM);
    }
    staged.Commit();
    if (video)
      fmt::print("wrote {} (codec {}{})\n", (out / a->video).string(), video->codec(),
                 video->codec() == "avc1" || video->codec() == "MJPG" ? "" : ", the H.264 encoder is missing here");
    if (a->frames) fmt::print("wrote {}/frame_*.png\n", out.string());
    if (!composite_note.empty()) fmt::print("{}", composite_note);
    return 0;
  });
}

const CommandRegistrar kRegisterRender{"render", &RegisterRender};

}  // namespace
}  // namespace hrlq::cli
