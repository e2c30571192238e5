#pragma once
// The robot as its URDF describes it: links, joints, collision shapes, masses.
// Plain data, no Bullet. Parsed with urdfdom; Bullet's <contact> extension
// (lateral friction, contact stiffness and damping), which urdfdom drops, is
// read with tinyxml2.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace hrlq {

struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();        // full extents (box), m
  double radius_m = 0;                                       // cylinder, sphere
  double length_m = 0;                                       // cylinder, along local z
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the owning frame
};

struct ContactProperties {
  bool present = false;           // a <contact> tag was given
  double lateral_friction = 0.5;  // Bullet's default when absent
  bool has_stiffness = false;     // soft contact (stiffness and damping given)
  double stiffness = 0;           // N/m
  double damping = 0;             // N s/m
};

struct LinkDescription {
  std::string name;
  double mass_kg = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // centre of mass, link frame, m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  // about the COM, link axes, kg m^2
  std::vector<CollisionShape> collisions;                 // link frame
  ContactProperties contact;
};

struct JointDescription {
  enum class Type { kFixed, kRevolute, kContinuous };
  std::string name;
  Type type = Type::kFixed;
  int parent = -1;                                           // link index
  int child = -1;                                            // link index
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame in parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // child frame, unit
  // urdfdom reports lower = upper = 0 for an absent limit: treated as no limit.
  bool has_limits = false;
  double lower = 0, upper = 0;  // rad
};

enum class InertiaSource {
  // Computed from the collision shapes, as pybullet does by default: the box
  // inertia of the link's axis-aligned bounding box, grown by collision margins.
  kCollisionShapes,
  // The <inertial> tags of the file.
  kFile,
  // pybullet's rule exactly: as kCollisionShapes, except that a link whose one
  // collision shape sits at its inertial frame gets that shape's own inertia
  // (pybullet then uses the bare shape, not a compound): a box its solid-box
  // inertia without margins, a cylinder (a convex hull) the box inertia of its
  // bounds grown by three margins on each side. For the Minitaur it changes the
  // motors' and upper legs' inertia by 4-44% (the values pybullet reports).
  kPybullet,
};

struct RobotDescription {
  std::string name;
  std::string source;                  // file name or "<embedded>", for messages
  std::vector<LinkDescription> links;  // links[0] is the root
  std::vector<JointDescription> joints;

  int FindLink(const std::string& name) const;   // -1 if absent
  int FindJoint(const std::string& name) const;  // -1 if absent
  double TotalMass() const;
};

// Parses URDF text. Throws InputError naming `source` on malformed input.
RobotDescription ParseUrdf(const std::string& xml, const std::string& source,
                           InertiaSource inertia = InertiaSource::kCollisionShapes);

// The Minitaur description compiled into the program (src/sim/minitaur.urdf).
const char* EmbeddedMinitaurUrdf();
RobotDescription LoadMinitaurDescription(const std::string& urdf_file = "",
                                         InertiaSource inertia = InertiaSource::kCollisionShapes);

// The inertia rule of pybullet for a link's shapes (see InertiaSource).
Eigen::Matrix3d InertiaFromCollisionShapes(double mass, const std::vector<CollisionShape>& shapes);
// pybullet's inertia of one bare shape about its own origin, in its axes
// (InertiaSource::kPybullet).
Eigen::Matrix3d InertiaOfBareShape(double mass, const CollisionShape& shape);

// Collision margin Bullet and pybullet use for these shapes, m.
inline constexpr double kCollisionMargin = 0.001;

}  // namespace hrlq
