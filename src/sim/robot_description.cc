#include "sim/robot_description.h"

#include <fmt/format.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

// <contact> tags per link name, read with tinyxml2 (urdfdom ignores them).
std::map<std::string, ContactProperties> ReadContactTags(const std::string& xml, const std::string& source) {
  std::map<std::string, ContactProperties> out;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(source, doc.ErrorLineNum(), "", std::string("malformed XML: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(source, 0, "robot", "no <robot> element");
  for (auto* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const auto* contact = link->FirstChildElement("contact");
    if (!contact) continue;
    ContactProperties c;
    c.present = true;
    auto read = [&](const char* tag, double* v) {
      const auto* e = contact->FirstChildElement(tag);
      if (!e) return false;
      if (e->QueryDoubleAttribute("value", v) != tinyxml2::XML_SUCCESS || !std::isfinite(*v))
        throw InputError(source, e->GetLineNum(), std::string("contact/") + tag,
                         "attribute 'value' missing or not a finite number");
      return true;
    };
    read("lateral_friction", &c.lateral_friction);
    const bool ks = read("stiffness", &c.stiffness);
    const bool kd = read("damping", &c.damping);
    if (ks != kd)
      throw InputError(source, contact->GetLineNum(), "contact", "stiffness and damping must be given together");
    c.has_stiffness = ks && kd;
    out[link->Attribute("name") ? link->Attribute("name") : ""] = c;
  }
  return out;
}

}  // namespace

Eigen::Matrix3d InertiaFromCollisionShapes(double mass, const std::vector<CollisionShape>& shapes) {
  // Bounding box of all shapes in the link frame. Each shape's box includes its
  // margin (a box's margin lies inside its extents; a convex hull's outside),
  // and the enclosing compound adds its own margin on each side.
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  bool any = false;
  for (const auto& s : shapes) {
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    switch (s.kind) {
      case CollisionShape::Kind::kBox: half = 0.5 * s.box_size; break;
      case CollisionShape::Kind::kCylinder:
        // pybullet's 32-sided hull has vertices on both axes: extents +-r.
        half = Eigen::Vector3d(s.radius_m, s.radius_m, 0.5 * s.length_m) + Eigen::Vector3d::Constant(kCollisionMargin);
        break;
      case CollisionShape::Kind::kSphere: half = Eigen::Vector3d::Constant(s.radius_m); break;
    }
    // Box of the rotated shape.
    const Eigen::Matrix3d a = s.origin.linear().cwiseAbs();
    const Eigen::Vector3d ext = a * half;
    const Eigen::Vector3d c = s.origin.translation();
    if (!any) {
      lo = c - ext;
      hi = c + ext;
      any = true;
    } else {
      lo = lo.cwiseMin(c - ext);
      hi = hi.cwiseMax(c + ext);
    }
  }
  const Eigen::Vector3d l = (hi - lo) + Eigen::Vector3d::Constant(2 * kCollisionMargin);
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  inertia(0, 0) = mass / 12.0 * (l.y() * l.y() + l.z() * l.z());
  inertia(1, 1) = mass / 12.0 * (l.x() * l.x() + l.z() * l.z());
  inertia(2, 2) = mass / 12.0 * (l.x() * l.x() + l.y() * l.y());
  return inertia;
}

Eigen::Matrix3d InertiaOfBareShape(double mass, const CollisionShape& s) {
  Eigen::Vector3d l = Eigen::Vector3d::Zero();  // box side lengths, m
  switch (s.kind) {
    case CollisionShape::Kind::kBox: l = s.box_size; break;  // a box's margin lies inside its extents
    case CollisionShape::Kind::kCylinder:
      // The hull's cached bounds hold its margin, its bounding box adds one and
      // the inertia rule another.
      l = 2 *
          (Eigen::Vector3d(s.radius_m, s.radius_m, 0.5 * s.length_m) + Eigen::Vector3d::Constant(3 * kCollisionMargin));
      break;
    case CollisionShape::Kind::kSphere: return Eigen::Matrix3d::Identity() * 0.4 * mass * s.radius_m * s.radius_m;
  }
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  inertia(0, 0) = mass / 12.0 * (l.y() * l.y() + l.z() * l.z());
  inertia(1, 1) = mass / 12.0 * (l.x() * l.x() + l.z() * l.z());
  inertia(2, 2) = mass / 12.0 * (l.x() * l.x() + l.y() * l.y());
  return inertia;
}

int RobotDescription::FindLink(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}
int RobotDescription::FindJoint(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}
double RobotDescription::TotalMass() const {
  double m = 0;
  for (const auto& l : links) m += l.mass_kg;
  return m;
}

RobotDescription ParseUrdf(const std::string& xml, const std::string& source, InertiaSource inertia_source) {
  const auto contacts = ReadContactTags(xml, source);  // also validates the XML
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw InputError(source, 0, "", "urdfdom could not parse this URDF");
  if (!model->getRoot()) throw InputError(source, 0, "", "URDF has no root link");

  RobotDescription d;
  d.name = model->getName();
  d.source = source;
  std::map<std::string, int> index;
  // Root first, then depth-first order, so parents precede children.
  std::vector<urdf::LinkConstSharedPtr> stack{model->getRoot()};
  while (!stack.empty()) {
    auto l = stack.back();
    stack.pop_back();
    LinkDescription ld;
    ld.name = l->name;
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape s;
      s.origin = ToIsometry(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          auto b = std::static_pointer_cast<urdf::Box>(c->geometry);
          s.kind = CollisionShape::Kind::kBox;
          s.box_size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
          if (!(s.box_size.minCoeff() > 0))
            throw InputError(source, 0, "link " + l->name + "/collision/box", "non-positive size");
          break;
        }
        case urdf::Geometry::CYLINDER: {
          auto cy = std::static_pointer_cast<urdf::Cylinder>(c->geometry);
          s.kind = CollisionShape::Kind::kCylinder;
          s.radius_m = cy->radius;
          s.length_m = cy->length;
          if (!(s.radius_m > 0 && s.length_m > 0))
            throw InputError(source, 0, "link " + l->name + "/collision/cylinder", "non-positive radius or length");
          break;
        }
        case urdf::Geometry::SPHERE: {
          auto sp = std::static_pointer_cast<urdf::Sphere>(c->geometry);
          s.kind = CollisionShape::Kind::kSphere;
          s.radius_m = sp->radius;
          break;
        }
        default:
          throw InputError(source, 0, "link " + l->name + "/collision",
                           "only box, cylinder and sphere collision shapes are supported");
      }
      ld.collisions.push_back(s);
    }
    if (l->inertial) {
      ld.mass_kg = l->inertial->mass;
      ld.com = ToIsometry(l->inertial->origin).translation();
      const auto& in = *l->inertial;
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::Matrix3d r = ToIsometry(l->inertial->origin).linear();
      ld.inertia = r * I * r.transpose();
    }
    if (!(ld.mass_kg >= 0) || !std::isfinite(ld.mass_kg))
      throw InputError(source, 0, "link " + l->name + "/inertial/mass", "negative or not finite");
    if (inertia_source == InertiaSource::kCollisionShapes)
      ld.inertia = InertiaFromCollisionShapes(ld.mass_kg, ld.collisions);
    if (inertia_source == InertiaSource::kPybullet) {
      const Eigen::Isometry3d inertial = l->inertial ? ToIsometry(l->inertial->origin) : Eigen::Isometry3d::Identity();
      if (ld.collisions.size() == 1 &&
          (inertial.inverse() * ld.collisions[0].origin).isApprox(Eigen::Isometry3d::Identity(), 1e-12)) {
        const Eigen::Matrix3d r = inertial.linear();
        ld.inertia = r * InertiaOfBareShape(ld.mass_kg, ld.collisions[0]) * r.transpose();
      } else {
        ld.inertia = InertiaFromCollisionShapes(ld.mass_kg, ld.collisions);
      }
    }
    if (auto it = contacts.find(l->name); it != contacts.end()) ld.contact = it->second;
    index[l->name] = static_cast<int>(d.links.size());
    d.links.push_back(std::move(ld));
    // Push children in reverse so that they come out in file order.
    for (auto it = l->child_links.rbegin(); it != l->child_links.rend(); ++it) stack.push_back(*it);
  }
  for (const auto& l : d.links) {
    auto ul = model->getLink(l.name);
    auto j = ul->parent_joint;
    if (!j) continue;
    JointDescription jd;
    jd.name = j->name;
    jd.parent = index.at(j->parent_link_name);
    jd.child = index.at(j->child_link_name);
    jd.origin = ToIsometry(j->parent_to_joint_origin_transform);
    jd.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
    switch (j->type) {
      case urdf::Joint::FIXED: jd.type = JointDescription::Type::kFixed; break;
      case urdf::Joint::REVOLUTE: jd.type = JointDescription::Type::kRevolute; break;
      case urdf::Joint::CONTINUOUS: jd.type = JointDescription::Type::kContinuous; break;
      default:
        throw InputError(source, 0, "joint " + j->name, "only fixed, revolute and continuous joints are supported");
    }
    if (jd.type != JointDescription::Type::kFixed) {
      if (!(jd.axis.norm() > 0)) throw InputError(source, 0, "joint " + j->name + "/axis", "zero axis");
      jd.axis.normalize();
    }
    if (jd.type == JointDescription::Type::kRevolute && j->limits && j->limits->lower < j->limits->upper) {
      jd.has_limits = true;
      jd.lower = j->limits->lower;
      jd.upper = j->limits->upper;
    }
    d.joints.push_back(jd);
  }
  return d;
}

RobotDescription LoadMinitaurDescription(const std::string& urdf_file, InertiaSource inertia) {
  if (urdf_file.empty()) return ParseUrdf(EmbeddedMinitaurUrdf(), "<embedded minitaur.urdf>", inertia);
  return ParseUrdf(ReadFileOrThrow(urdf_file, InputKind::kUrdf), urdf_file, inertia);
}

}  // namespace hrlq
