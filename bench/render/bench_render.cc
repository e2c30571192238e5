// Off-screen rendering speed (OSMesa, llvmpipe): frames per second of the
// follow camera at 640x480 and 1280x720 over a recorded-like walk (the robot
// in its reset pose moved along path 1), PNG encoding excluded and included.
// Target: >= 30 frames/s at 640x480 on 2 cores.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>

#include "render/frame_output.h"
#include "render/scene_renderer.h"
#include "sim/sim_options.h"
#include "sim/world.h"
#include "task/path_io.h"

int main(int argc, char** argv) {
  CLI::App app{"bench_render: off-screen rendering frames per second"};
  int frames = 120;
  std::string path_file = "paths/path1.yaml";
  app.add_option("--frames", frames, "frames per size");
  app.add_option("--path", path_file, "path file");
  CLI11_PARSE(app, argc, argv);
  using namespace hrlq;
  const auto model = RobotModel::Create(SimOptions{}.model);
  const auto path = LoadPathFile(path_file);
  World w(model, SimOptions{}.physics);
  std::vector<render::RobotPose> poses;
  for (int i = 0; i < frames; ++i) {
    const double s = path->Length() * i / frames;
    const Eigen::Vector2d p = path->PointAt(s);
    w.SetResetPose(p.x(), p.y(), path->HeadingAt(s));
    render::RobotPose r;
    for (size_t b = 0; b < model->bodies().size(); ++b) r.bodies.push_back(w.BodyPose(static_cast<int>(b)));
    r.base = w.Base().position;
    r.yaw_rad = path->HeadingAt(s);
    poses.push_back(std::move(r));
  }
  const auto tmp = std::filesystem::temp_directory_path() / "bench_render_frame.png";
  for (auto [wpx, hpx] : {std::pair{640, 480}, std::pair{1280, 720}}) {
    render::RenderOptions o;
    o.width_px = wpx, o.height_px = hpx;
    render::SceneRenderer r(model, path, o);
    r.Render({poses[0]});  // first frame: context and state set-up
    auto t0 = std::chrono::steady_clock::now();
    for (const auto& p : poses) r.Render({p});
    const double render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    for (const auto& p : poses) render::SavePng(r.Render({p}), wpx, hpx, tmp);
    const double png_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("{}x{}: {:.1f} frames/s rendering, {:.1f} frames/s with PNG output ({} frames)\n", wpx, hpx,
               frames / render_s, frames / png_s, frames);
  }
  std::filesystem::remove(tmp);
  return 0;
}
