#include "render/scene_renderer.h"

#include <optional>

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/error.h"
#include "sim/sim_options.h"
#include "sim/world.h"

namespace hrlq::render {

bool RenderOptions::IsValid(std::string* error) const {
  auto fail = [error](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (width_px < 16 || height_px < 16 || width_px > 4096 || height_px > 4096)
    return fail(fmt::format("size {}x{} is not within 16..4096 px", width_px, height_px));
  if (!(follow_distance_m > 0) || !(follow_height_m > 0)) return fail("follow distance and height must be > 0");
  if (!(fov_y_deg > 1 && fov_y_deg < 170)) return fail("fov_y_deg must be in (1, 170)");
  return true;
}

std::vector<RobotPose> PosesFromTrajectory(std::shared_ptr<const RobotModel> model, const TrajectoryCsv& tr,
                                           int every) {
  if (!tr.has_joint_angles)
    throw InputError(
        tr.source, 1, "motor_joint_0",
        "no joint angles (written before they were recorded): re-run its policy (hrl render --replay policy.json)");
  HRLQ_CHECK(every >= 1, "every >= 1");
  World world(model, SimOptions{}.physics);
  std::vector<RobotPose> out;
  for (size_t i = 0; i < tr.samples.size(); ++i) {
    if (i % every != 0 && i + 1 != tr.samples.size()) continue;
    const TrajectorySample& s = tr.samples[i];
    const Eigen::Quaterniond q = Eigen::AngleAxisd(s.rpy[2], Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(s.rpy[1], Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(s.rpy[0], Eigen::Vector3d::UnitX());
    world.SetPose(s.base, q, s.motor_joint, s.knee_joint);
    RobotPose p;
    for (size_t b = 0; b < model->bodies().size(); ++b) p.bodies.push_back(world.BodyPose(static_cast<int>(b)));
    p.t_s = s.t_s;
    p.base = s.base;
    p.yaw_rad = s.rpy[2];
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

struct Rgb {
  float r, g, b;
};

Rgb BodyColour(const ModelBody& b) {
  const std::string& n = b.name;
  if (b.parent < 0) return {0.35f, 0.45f, 0.60f};                              // base: steel blue
  if (n.find("lower_leg") != std::string::npos) return {0.95f, 0.55f, 0.15f};  // lower legs: orange
  if (n.find("upper_leg") != std::string::npos || n.find("leg") != std::string::npos)
    return {0.85f, 0.85f, 0.82f};  // upper legs: light grey
  return {0.18f, 0.18f, 0.20f};    // motor housings: near black
}

void Box(const Eigen::Vector3d& size) {
  const double x = 0.5 * size.x(), y = 0.5 * size.y(), z = 0.5 * size.z();
  const double v[8][3] = {{-x, -y, -z}, {x, -y, -z}, {x, y, -z}, {-x, y, -z},
                          {-x, -y, z},  {x, -y, z},  {x, y, z},  {-x, y, z}};
  const int f[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  const double n[6][3] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}};
  glBegin(GL_QUADS);
  for (int i = 0; i < 6; ++i) {
    glNormal3dv(n[i]);
    for (int j = 0; j < 4; ++j) glVertex3dv(v[f[i][j]]);
  }
  glEnd();
}

void Cylinder(double r, double len, int segments = 20) {
  const double h = 0.5 * len;
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments, c = std::cos(a), s = std::sin(a);
    glNormal3d(c, s, 0);
    glVertex3d(r * c, r * s, -h);
    glVertex3d(r * c, r * s, h);
  }
  glEnd();
  for (int side : {-1, 1}) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, 0, side);
    glVertex3d(0, 0, side * h);
    for (int i = 0; i <= segments; ++i) {
      const double a = side * 2 * std::numbers::pi * i / segments;
      glVertex3d(r * std::cos(a), r * std::sin(a), side * h);
    }
    glEnd();
  }
}

void Sphere(double r, int n = 12) {
  for (int i = 0; i < n; ++i) {
    const double t0 = std::numbers::pi * i / n - std::numbers::pi / 2,
                 t1 = std::numbers::pi * (i + 1) / n - std::numbers::pi / 2;
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= 2 * n; ++j) {
      const double p = std::numbers::pi * j / n;
      for (double t : {t0, t1}) {
        const double x = std::cos(t) * std::cos(p), y = std::cos(t) * std::sin(p), z = std::sin(t);
        glNormal3d(x, y, z);
        glVertex3d(r * x, r * y, r * z);
      }
    }
    glEnd();
  }
}

void MultMatrix(const Eigen::Isometry3d& T) {
  const Eigen::Matrix4d m = T.matrix();  // column-major, as GL wants
  glMultMatrixd(m.data());
}

// Camera: a right-handed look-at (as gluLookAt) and a perspective (glFrustum).
void LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m.block<3, 1>(0, 3) = -m.block<3, 3>(0, 0) * eye;
  glLoadMatrixd(m.data());
}

}  // namespace

struct SceneRenderer::Impl {
  std::shared_ptr<const RobotModel> model;
  std::shared_ptr<const Path> path;
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> rgba, rgb;
  Eigen::Vector3d light_dir = Eigen::Vector3d(0.45, 0.3, 1.0).normalized();  // towards the light
  Eigen::Vector2d scene_min{-1, -1}, scene_max{5, 3};
  // The last render's camera, for PixelOf.
  Eigen::Vector3d eye = Eigen::Vector3d::Zero(), target = Eigen::Vector3d::UnitX(), up = Eigen::Vector3d::UnitZ();
  bool rendered = false;

  void DrawRobot(const RobotPose& pose, bool shadow) {
    const auto& bodies = model->bodies();
    for (size_t b = 0; b < bodies.size() && b < pose.bodies.size(); ++b) {
      if (!shadow) {
        const Rgb c = BodyColour(bodies[b]);
        glColor3f(c.r, c.g, c.b);
      }
      for (const CollisionShape& s : bodies[b].shapes) {
        glPushMatrix();
        MultMatrix(pose.bodies[b] * s.origin);
        switch (s.kind) {
          case CollisionShape::Kind::kBox: Box(s.box_size); break;
          case CollisionShape::Kind::kCylinder: Cylinder(s.radius_m, s.length_m); break;
          case CollisionShape::Kind::kSphere: Sphere(s.radius_m); break;
        }
        glPopMatrix();
      }
    }
  }

  void DrawGround() {
    glDisable(GL_LIGHTING);
    const double tile = 0.5;
    const double x0 = std::floor((scene_min.x() - 6) / tile) * tile, x1 = scene_max.x() + 6;
    const double y0 = std::floor((scene_min.y() - 6) / tile) * tile, y1 = scene_max.y() + 6;
    glBegin(GL_QUADS);
    glNormal3d(0, 0, 1);
    for (double x = x0; x < x1; x += tile)
      for (double y = y0; y < y1; y += tile) {
        const bool dark =
            (static_cast<long>(std::lround((x - x0) / tile)) + static_cast<long>(std::lround((y - y0) / tile))) % 2;
        if (dark)
          glColor3f(0.80f, 0.80f, 0.78f);
        else
          glColor3f(0.90f, 0.90f, 0.88f);
        glVertex3d(x, y, 0);
        glVertex3d(x + tile, y, 0);
        glVertex3d(x + tile, y + tile, 0);
        glVertex3d(x, y + tile, 0);
      }
    glEnd();
    if (path) {
      // The region as a strip along the centreline (its radius of curvature
      // is at least the half-width, so the strip does not fold).
      const auto& p = path->samples();
      const double h = path->half_width_m();
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(-1, -1);
      glColor3f(0.22f, 0.22f, 0.24f);
      glBegin(GL_QUAD_STRIP);
      for (size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d d = (p[std::min(i + 1, p.size() - 1)] - p[i > 0 ? i - 1 : 0]).normalized();
        const Eigen::Vector2d n(-d.y(), d.x());
        glVertex3d(p[i].x() + h * n.x(), p[i].y() + h * n.y(), 0.001);
        glVertex3d(p[i].x() - h * n.x(), p[i].y() - h * n.y(), 0.001);
      }
      glEnd();
      glPolygonOffset(-2, -2);
      glColor3f(0.75f, 0.75f, 0.75f);
      glLineWidth(2);
      glBegin(GL_LINE_STRIP);
      for (const auto& q : p) glVertex3d(q.x(), q.y(), 0.003);
      glEnd();
      // The goal disc.
      glColor3f(0.35f, 0.75f, 0.40f);
      glBegin(GL_TRIANGLE_FAN);
      glVertex3d(path->goal().x(), path->goal().y(), 0.002);
      for (int i = 0; i <= 32; ++i) {
        const double a = 2 * std::numbers::pi * i / 32;
        glVertex3d(path->goal().x() + 0.5 * path->goal_radius_m() * std::cos(a),
                   path->goal().y() + 0.5 * path->goal_radius_m() * std::sin(a), 0.002);
      }
      glEnd();
      glDisable(GL_POLYGON_OFFSET_FILL);
    }
  }
};

SceneRenderer::SceneRenderer(std::shared_ptr<const RobotModel> model, std::shared_ptr<const Path> path,
                             RenderOptions options)
    : impl_(std::make_unique<Impl>()), options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("render options", 0, "", error);
  impl_->model = std::move(model);
  impl_->path = std::move(path);
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!impl_->ctx) throw std::runtime_error("OSMesa: cannot create a GL context");
  impl_->rgba.assign(static_cast<size_t>(options_.width_px) * options_.height_px * 4, 0);
  impl_->rgb.assign(static_cast<size_t>(options_.width_px) * options_.height_px * 3, 0);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->rgba.data(), GL_UNSIGNED_BYTE, options_.width_px, options_.height_px))
    throw std::runtime_error("OSMesa: cannot make the context current");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // rows top first, as image files
  if (impl_->path) {
    Eigen::Vector2d lo = impl_->path->samples().front(), hi = lo;
    for (const auto& q : impl_->path->RegionOutline()) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    impl_->scene_min = lo, impl_->scene_max = hi;
  }
}

SceneRenderer::~SceneRenderer() {
  if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

std::vector<RobotPose> CompositePoses(const std::vector<RobotPose>& poses, int count, double min_spacing_m) {
  std::vector<RobotPose> out;
  if (poses.empty() || count < 1) return out;
  auto ground = [](const RobotPose& p) { return Eigen::Vector2d(p.base.x(), p.base.y()); };
  double length = 0;
  for (size_t i = 1; i < poses.size(); ++i) length += (ground(poses[i]) - ground(poses[i - 1])).norm();
  const double spacing = std::max(min_spacing_m, count > 1 ? length / (count - 1) : length + 1);
  out.push_back(poses.front());
  double since = 0;
  for (size_t i = 1; i < poses.size() && static_cast<int>(out.size()) < count; ++i) {
    since += (ground(poses[i]) - ground(poses[i - 1])).norm();
    // The last pose is taken a little short of a full spacing (rounding of
    // the track's length), but never closer than min_spacing_m.
    const bool last = i + 1 == poses.size();
    if (since >= spacing - 1e-9 || (last && (ground(poses[i]) - ground(out.back())).norm() >= min_spacing_m)) {
      out.push_back(poses[i]);
      since = 0;
    }
  }
  return out;
}

std::optional<Eigen::Vector2d> SceneRenderer::PixelOf(const Eigen::Vector3d& world) const {
  const Impl& m = *impl_;
  if (!m.rendered) return std::nullopt;
  // The look-at frame and the symmetric frustum of Render, by hand.
  const Eigen::Vector3d f = (m.target - m.eye).normalized(), s = f.cross(m.up).normalized(), u = s.cross(f);
  const Eigen::Vector3d d = world - m.eye;
  const double depth = f.dot(d);
  if (depth <= 0) return std::nullopt;
  const double t = std::tan(0.5 * options_.fov_y_deg * std::numbers::pi / 180);
  const double aspect = static_cast<double>(options_.width_px) / options_.height_px;
  const double x_ndc = s.dot(d) / (depth * t * aspect), y_ndc = u.dot(d) / (depth * t);
  return Eigen::Vector2d(0.5 * (x_ndc + 1) * options_.width_px, 0.5 * (1 - y_ndc) * options_.height_px);
}

const std::vector<uint8_t>& SceneRenderer::Render(const std::vector<RobotPose>& robots) {
  Impl& m = *impl_;
  OSMesaMakeCurrent(m.ctx, m.rgba.data(), GL_UNSIGNED_BYTE, options_.width_px, options_.height_px);
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  glViewport(0, 0, options_.width_px, options_.height_px);
  glClearColor(0.78f, 0.86f, 0.95f, 1);  // sky
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_NORMALIZE);

  // Camera.
  const double aspect = static_cast<double>(options_.width_px) / options_.height_px;
  Eigen::Vector3d eye, target, up(0, 0, 1);
  double near_m = 0.05, far_m = 100;
  if (options_.camera == CameraMode::kFollow) {
    const RobotPose* r = robots.empty() ? nullptr : &robots.back();
    const Eigen::Vector3d base = r ? r->base : Eigen::Vector3d(0, 0, 0.2);
    const double yaw = r ? r->yaw_rad : 0.0;
    target = Eigen::Vector3d(base.x(), base.y(), 0.12);
    eye = target + Eigen::Vector3d(-std::cos(yaw - 0.5) * options_.follow_distance_m,
                                   -std::sin(yaw - 0.5) * options_.follow_distance_m, options_.follow_height_m);
  } else {
    const Eigen::Vector2d c = 0.5 * (m.scene_min + m.scene_max);
    const Eigen::Vector2d ext = (m.scene_max - m.scene_min).cwiseMax(Eigen::Vector2d(1, 1)) + Eigen::Vector2d(0.8, 0.8);
    const double half_fov = 0.5 * options_.fov_y_deg * std::numbers::pi / 180;
    const double h = 0.5 * std::max(ext.y(), ext.x() / aspect) / std::tan(half_fov);
    target = Eigen::Vector3d(c.x(), c.y(), 0);
    eye = Eigen::Vector3d(c.x(), c.y() - 0.25 * h, h);  // slightly tilted, so that legs show
    up = Eigen::Vector3d(0, 1, 0);
    far_m = 4 * h + 10;
  }
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double top = near_m * std::tan(0.5 * options_.fov_y_deg * std::numbers::pi / 180);
  glFrustum(-top * aspect, top * aspect, -top, top, near_m, far_m);
  glMatrixMode(GL_MODELVIEW);
  LookAt(eye, target, up);
  m.eye = eye, m.target = target, m.up = up, m.rendered = true;

  // Light (directional, set after the view so that it is fixed in the world).
  const GLfloat light_pos[4] = {static_cast<GLfloat>(m.light_dir.x()), static_cast<GLfloat>(m.light_dir.y()),
                                static_cast<GLfloat>(m.light_dir.z()), 0.0f};
  const GLfloat ambient[4] = {0.35f, 0.35f, 0.35f, 1}, diffuse[4] = {0.75f, 0.75f, 0.72f, 1},
                specular[4] = {0.3f, 0.3f, 0.3f, 1};
  glLightfv(GL_LIGHT0, GL_POSITION, light_pos);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
  glEnable(GL_LIGHT0);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const GLfloat spec_mat[4] = {0.25f, 0.25f, 0.25f, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec_mat);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24);

  m.DrawGround();

  if (options_.shadows) {
    // Planar shadows: the robot squashed onto z = 0 along the light, drawn
    // once per pixel (stencil), translucent black.
    const Eigen::Vector3d L = m.light_dir;
    Eigen::Matrix4d S = Eigen::Matrix4d::Zero();  // projects p to p - (p_z / L_z) L
    S(0, 0) = 1, S(0, 2) = -L.x() / L.z();
    S(1, 1) = 1, S(1, 2) = -L.y() / L.z();
    S(2, 2) = 0, S(2, 3) = 0.004;  // just above the region
    S(3, 3) = 1;
    glDisable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    glDepthMask(GL_FALSE);
    glColor4f(0.0f, 0.0f, 0.0f, 0.45f);
    glPushMatrix();
    glMultMatrixd(S.data());
    for (const RobotPose& r : robots) m.DrawRobot(r, true);
    glPopMatrix();
    glDepthMask(GL_TRUE);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_BLEND);
  }

  glEnable(GL_LIGHTING);
  for (const RobotPose& r : robots) m.DrawRobot(r, false);
  glFinish();

  const size_t n = static_cast<size_t>(options_.width_px) * options_.height_px;
  for (size_t i = 0; i < n; ++i) {
    m.rgb[3 * i] = m.rgba[4 * i];
    m.rgb[3 * i + 1] = m.rgba[4 * i + 1];
    m.rgb[3 * i + 2] = m.rgba[4 * i + 2];
  }
  return m.rgb;
}

}  // namespace hrlq::render
