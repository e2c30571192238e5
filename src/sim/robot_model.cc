#include "sim/robot_model.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.h"

namespace hrlq {

const std::array<const char*, 8> MinitaurLayout::kMotorJointNames = {
    "motor_front_leftL_joint",  "motor_front_leftR_joint",  "motor_back_leftL_joint",  "motor_back_leftR_joint",
    "motor_front_rightL_joint", "motor_front_rightR_joint", "motor_back_rightL_joint", "motor_back_rightR_joint"};
const std::array<const char*, 8> MinitaurLayout::kKneeJointNames = {
    "knee_front_leftL_link",  "knee_front_leftR_link",  "knee_back_leftL_link",  "knee_back_leftR_link",
    "knee_front_rightL_link", "knee_front_rightR_link", "knee_back_rightL_link", "knee_back_rightR_link"};

bool ModelOptions::IsValid(std::string* error) const {
  if (!std::isfinite(payload_kg) || std::abs(payload_kg) > 100) {
    *error = fmt::format("model.payload_kg must be finite and within +-100 kg, got {}", payload_kg);
    return false;
  }
  if (payload_position_m.size() != 3) {
    *error = fmt::format("model.payload_position_m must be [x, y, z] in m, got {} values", payload_position_m.size());
    return false;
  }
  for (double v : payload_position_m)
    if (!std::isfinite(v) || std::abs(v) > 10) {
      *error = fmt::format("model.payload_position_m must be finite and within +-10 m, got {}", v);
      return false;
    }
  return true;
}

namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Principal frame of an inertia tensor: rotation whose columns are principal
// axes, chosen as close to the identity as the eigenvectors allow, so that an
// already diagonal tensor keeps its axes.
void PrincipalFrame(const Eigen::Matrix3d& inertia, Eigen::Matrix3d* rotation, Eigen::Vector3d* moments) {
  const double scale = std::max(inertia.trace(), 1e-300);
  const double off = std::max({std::abs(inertia(0, 1)), std::abs(inertia(0, 2)), std::abs(inertia(1, 2))});
  if (off <= 1e-12 * scale) {
    *rotation = Eigen::Matrix3d::Identity();
    *moments = inertia.diagonal();
    return;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia);
  const Eigen::Matrix3d v = es.eigenvectors();
  const Eigen::Vector3d e = es.eigenvalues();
  std::array<int, 3> pick{-1, -1, -1};
  std::array<bool, 3> used{false, false, false};
  for (int axis = 0; axis < 3; ++axis) {
    int best = -1;
    double best_dot = -1;
    for (int k = 0; k < 3; ++k) {
      if (used[k]) continue;
      const double d = std::abs(v(axis, k));
      if (d > best_dot) {
        best_dot = d;
        best = k;
      }
    }
    pick[axis] = best;
    used[best] = true;
  }
  Eigen::Matrix3d r;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d col = v.col(pick[axis]);
    if (col(axis) < 0) col = -col;
    r.col(axis) = col;
    (*moments)(axis) = e(pick[axis]);
  }
  if (r.determinant() < 0) r.col(2) = -r.col(2);
  *rotation = r;
}

struct Group {
  int root_link = -1;
  std::vector<int> links;
  std::vector<Eigen::Isometry3d> link_in_root;  // pose of each link in the root link frame
  int parent_group = -1;
  int joint = -1;  // description joint that attaches the root link to its parent
};

// The payload point mass folded into the root link: its mass, centre and
// inertia about the new centre (parallel axes).
void AddPayload(const ModelOptions& o, RobotDescription* d) {
  LinkDescription& l = d->links.at(0);
  const Eigen::Vector3d p(o.payload_position_m[0], o.payload_position_m[1], o.payload_position_m[2]);
  const double mass = l.mass_kg + o.payload_kg;
  const std::string field = "model.payload_kg";
  if (!(mass > 0))
    throw InputError(
        d->source, 0, field,
        fmt::format("{} kg leaves the base link {} ({} kg) without mass", o.payload_kg, l.name, l.mass_kg));
  const Eigen::Vector3d c = (l.mass_kg * l.com + o.payload_kg * p) / mass;
  const Eigen::Vector3d a = l.com - c, b = p - c;
  const Eigen::Matrix3d inertia = l.inertia - l.mass_kg * Skew(a) * Skew(a) - o.payload_kg * Skew(b) * Skew(b);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia);
  if (!(es.eigenvalues().minCoeff() > 0))
    throw InputError(d->source, 0, field,
                     fmt::format("{} kg at ({}, {}, {}) m leaves the base link {} without a positive inertia",
                                 o.payload_kg, p.x(), p.y(), p.z(), l.name));
  l.mass_kg = mass;
  l.com = c;
  l.inertia = inertia;
}

}  // namespace

std::shared_ptr<const RobotModel> RobotModel::Create(const ModelOptions& options) {
  return FromDescription(LoadMinitaurDescription(options.urdf_file, options.inertia), options);
}

std::shared_ptr<const RobotModel> RobotModel::FromDescription(RobotDescription d, const ModelOptions& options) {
  std::shared_ptr<RobotModel> m(new RobotModel());
  m->options_ = options;
  const std::string& src = d.source;
  std::string problem;
  if (!options.IsValid(&problem)) throw InputError(src, 0, "model", problem);
  if (options.payload_kg != 0) AddPayload(options, &d);

  // 1. Group links into bodies.
  std::vector<int> group_of(d.links.size(), -1);
  std::vector<Eigen::Isometry3d> pose_in_group(d.links.size(), Eigen::Isometry3d::Identity());
  std::vector<Group> groups;
  groups.push_back(Group{0, {0}, {Eigen::Isometry3d::Identity()}, -1, -1});
  group_of[0] = 0;
  std::vector<int> joint_of_child(d.links.size(), -1);
  for (size_t j = 0; j < d.joints.size(); ++j) joint_of_child[d.joints[j].child] = static_cast<int>(j);
  for (size_t li = 1; li < d.links.size(); ++li) {
    const int j = joint_of_child[li];
    if (j < 0) throw InputError(src, 0, "link " + d.links[li].name, "link has no parent joint");
    const auto& jd = d.joints[j];
    const int pg = group_of[jd.parent];
    HRLQ_CHECK(pg >= 0, "links must be ordered parents first");
    if (jd.type == JointDescription::Type::kFixed && options.merge_fixed_links) {
      group_of[li] = pg;
      pose_in_group[li] = pose_in_group[jd.parent] * jd.origin;
      groups[pg].links.push_back(static_cast<int>(li));
      groups[pg].link_in_root.push_back(pose_in_group[li]);
    } else {
      group_of[li] = static_cast<int>(groups.size());
      groups.push_back(Group{static_cast<int>(li), {static_cast<int>(li)}, {Eigen::Isometry3d::Identity()}, pg, j});
    }
  }

  // 2. Mass properties and principal frames; body frame in root-link frame.
  std::vector<Eigen::Isometry3d> body_in_root(groups.size(), Eigen::Isometry3d::Identity());
  m->bodies_.resize(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    const Group& gr = groups[g];
    ModelBody& b = m->bodies_[g];
    b.name = d.links[gr.root_link].name;
    double mass = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < gr.links.size(); ++k) {
      const auto& l = d.links[gr.links[k]];
      b.merged_links.push_back(l.name);
      mass += l.mass_kg;
      c += l.mass_kg * (gr.link_in_root[k] * l.com);
    }
    if (!(mass > 0)) throw InputError(src, 0, "link " + b.name + "/inertial/mass", "body has no mass");
    c /= mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (size_t k = 0; k < gr.links.size(); ++k) {
      const auto& l = d.links[gr.links[k]];
      const Eigen::Matrix3d r = gr.link_in_root[k].linear();
      const Eigen::Vector3d off = gr.link_in_root[k] * l.com - c;
      inertia += r * l.inertia * r.transpose() - l.mass_kg * Skew(off) * Skew(off);
      for (auto s : l.collisions) {
        s.origin = gr.link_in_root[k] * s.origin;
        b.shapes.push_back(s);
      }
      if (l.contact.present && !b.contact.present) b.contact = l.contact;
    }
    Eigen::Matrix3d rot;
    PrincipalFrame(inertia, &rot, &b.inertia_diag);
    body_in_root[g].linear() = rot;
    body_in_root[g].translation() = c;
    b.mass_kg = mass;
    b.link_in_body = body_in_root[g].inverse();
    for (auto& s : b.shapes) s.origin = b.link_in_body * s.origin;
    for (size_t k = 0; k < gr.links.size(); ++k)
      m->link_to_body_.push_back(
          {d.links[gr.links[k]].name, {static_cast<int>(g), b.link_in_body * gr.link_in_root[k]}});
  }

  // 3. Joints in Bullet's convention.
  for (size_t g = 1; g < groups.size(); ++g) {
    const Group& gr = groups[g];
    ModelBody& b = m->bodies_[g];
    const auto& jd = d.joints[gr.joint];
    b.parent = gr.parent_group;
    b.joint_name = jd.name;
    b.fixed_joint = jd.type == JointDescription::Type::kFixed;
    // Joint frame (= child link frame at q = 0) in the parent body frame.
    const Eigen::Isometry3d x = m->bodies_[b.parent].link_in_body * pose_in_group[jd.parent] * jd.origin;
    const Eigen::Isometry3d child_in_parent = x * body_in_root[g];
    b.rot_parent_to_this = Eigen::Quaterniond(child_in_parent.linear().transpose()).normalized();
    b.parent_com_to_pivot = x.translation();
    b.pivot_to_com = body_in_root[g].linear().transpose() * body_in_root[g].translation();
    b.axis = body_in_root[g].linear().transpose() * jd.axis;
    b.has_limits = jd.has_limits;
    b.lower = jd.lower;
    b.upper = jd.upper;
  }

  // 4. Minitaur bookkeeping.
  auto body_of_joint = [&](const char* name) {
    const int j = d.FindJoint(name);
    if (j < 0) throw InputError(src, 0, std::string("joint ") + name, "missing (not a Minitaur?)");
    if (d.joints[j].type == JointDescription::Type::kFixed)
      throw InputError(src, 0, std::string("joint ") + name, "must be revolute or continuous");
    return group_of[d.joints[j].child];
  };
  for (int i = 0; i < 8; ++i) {
    m->motor_bodies_[i] = body_of_joint(MinitaurLayout::kMotorJointNames[i]);
    m->knee_bodies_[i] = body_of_joint(MinitaurLayout::kKneeJointNames[i]);
  }
  for (int leg = 0; leg < 4; ++leg) {
    LoopClosure& lc = m->loops_[leg];
    const int r = 2 * leg + 1, l = 2 * leg;
    lc.body_a = m->knee_bodies_[r];
    lc.body_b = m->knee_bodies_[l];
    const auto& pr = MinitaurLayout::kToeOnRightLowerLeg;
    const auto& pl = MinitaurLayout::kToeOnLeftLowerLeg;
    lc.pivot_a = m->bodies_[lc.body_a].link_in_body * Eigen::Vector3d(pr[0], pr[1], pr[2]);
    lc.pivot_b = m->bodies_[lc.body_b].link_in_body * Eigen::Vector3d(pl[0], pl[1], pl[2]);
  }
  for (size_t g = 0; g < m->bodies_.size(); ++g) {
    ModelBody& b = m->bodies_[g];
    bool is_lower_leg = false;
    for (int k : m->knee_bodies_) is_lower_leg |= (k == static_cast<int>(g));
    const bool allowed = options.ground_contact == GroundContact::kAll || is_lower_leg ||
                         (options.ground_contact == GroundContact::kLegsAndBody && g == 0);
    b.touches_ground = !b.shapes.empty() && allowed;
  }
  m->description_ = std::move(d);
  return m;
}

double RobotModel::total_mass() const {
  double s = 0;
  for (const auto& b : bodies_) s += b.mass_kg;
  return s;
}

int RobotModel::BodyOfLink(const std::string& urdf_link) const {
  for (const auto& [name, v] : link_to_body_)
    if (name == urdf_link) return v.first;
  return -1;
}

Eigen::Isometry3d RobotModel::LinkInBody(const std::string& urdf_link) const {
  for (const auto& [name, v] : link_to_body_)
    if (name == urdf_link) return v.second;
  HRLQ_CHECK(false, "unknown link " + urdf_link);
  return Eigen::Isometry3d::Identity();
}

}  // namespace hrlq
