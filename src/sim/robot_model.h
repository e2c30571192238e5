#pragma once
// The immutable robot model shared by all rollouts (like MuJoCo's mjModel):
// the URDF description turned into a tree of rigid bodies ready for Bullet's
// Featherstone multibody, plus the Minitaur's motor, knee and loop-closure
// bookkeeping. No Bullet types here; each World builds its own Bullet objects
// from this, so that any number of threads can share one RobotModel.
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sim/robot_description.h"

namespace hrlq {

using Vec8 = Eigen::Matrix<double, 8, 1>;

// Which bodies may touch the ground (the "contact pairs" lever).
enum class GroundContact {
  kAll,          // every body with a collision shape (as pybullet)
  kLegsAndBody,  // the lower legs and the base; the motor housings (which
                 // only reach the ground after the body) pass through it
  kLowerLegs,    // only the 8 lower legs (the feet)
};

struct ModelOptions {
  // Fold links attached by fixed joints into their parent (exact rigid-body
  // algebra). A fixed joint still costs a whole link in Featherstone's
  // algorithm; merging takes the Minitaur from 26 links to 16.
  bool merge_fixed_links = true;
  InertiaSource inertia = InertiaSource::kCollisionShapes;
  // Every body near the ground costs a narrow-phase test per physics step
  // against the (infinite) ground plane, contact or not.
  GroundContact ground_contact = GroundContact::kLegsAndBody;
  std::string urdf_file;  // empty: the description compiled into the program
  // A point mass added to the base (the URDF's root link), for the body's
  // mass and its centre: a battery, a payload, or the real robot's own
  // difference from its URDF (the hardware emulator's mass perturbation). kg;
  // negative for a lighter body, as long as the base keeps a positive mass
  // and inertia. The base's mass, centre and inertia (parallel axes) are
  // recomputed exactly; 0: the URDF's.
  double payload_kg = 0;
  // Where it sits, in the base link's frame (x forward, y left, z up), m.
  std::vector<double> payload_position_m = {0, 0, 0};

  bool IsValid(std::string* error) const;
};

// One rigid body of the multibody. Its frame is its principal inertial frame
// (origin at the centre of mass, axes along the principal axes), because
// btMultiBody takes diagonal inertias.
struct ModelBody {
  std::string name;                       // the URDF link that roots this body
  std::vector<std::string> merged_links;  // URDF links folded into it (incl. its own)
  int parent = -1;                        // body index; -1 for the base (body 0)
  bool fixed_joint = false;               // only when links are not merged
  std::string joint_name;                 // joint to the parent ("" for the base)
  double mass_kg = 0;
  Eigen::Vector3d inertia_diag = Eigen::Vector3d::Zero();  // principal moments, kg m^2
  // Pose of the URDF link frame (of `name`) in this body's frame.
  Eigen::Isometry3d link_in_body = Eigen::Isometry3d::Identity();
  // Joint data, Bullet's convention (setupRevolute / setupFixed):
  Eigen::Quaterniond rot_parent_to_this = Eigen::Quaterniond::Identity();  // at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                         // this body frame
  Eigen::Vector3d parent_com_to_pivot = Eigen::Vector3d::Zero();           // parent body frame, m
  Eigen::Vector3d pivot_to_com = Eigen::Vector3d::Zero();                  // this body frame, m
  bool has_limits = false;
  double lower = 0, upper = 0;
  std::vector<CollisionShape> shapes;  // this body frame
  ContactProperties contact;
  bool touches_ground = false;
};

// Facts of the Minitaur that the simulation needs by name.
struct MinitaurLayout {
  // Motor order of the public environment: front_left L/R, back_left L/R,
  // front_right L/R, back_right L/R.
  static const std::array<const char*, 8> kMotorJointNames;
  static const std::array<const char*, 8> kKneeJointNames;
  // Motor angle convention: joint angle times this sign.
  static constexpr std::array<double, 8> kMotorDirection = {-1, -1, -1, -1, 1, 1, 1, 1};
  static constexpr double kResetMotorAngle = 1.5707963267948966;  // pi/2, motor convention
  static constexpr double kResetKneeAngle = -2.1834;              // times the direction sign
  static constexpr double kResetBaseHeight = 0.2;                 // m
  // Loop closure at the toe: point on the R lower leg and on the L lower leg,
  // in their URDF link frames.
  static constexpr std::array<double, 3> kToeOnRightLowerLeg = {0, 0.005, 0.2};
  static constexpr std::array<double, 3> kToeOnLeftLowerLeg = {0, 0.01, 0.2};
};

struct LoopClosure {
  int body_a = -1, body_b = -1;                       // R and L lower legs
  Eigen::Vector3d pivot_a = Eigen::Vector3d::Zero();  // body_a frame, m
  Eigen::Vector3d pivot_b = Eigen::Vector3d::Zero();  // body_b frame, m
};

class RobotModel {
 public:
  // Builds the model; throws InputError if the description is not a Minitaur
  // (missing motor or knee joints) or is malformed.
  static std::shared_ptr<const RobotModel> Create(const ModelOptions& options = {});
  static std::shared_ptr<const RobotModel> FromDescription(RobotDescription description, const ModelOptions& options);

  const ModelOptions& options() const { return options_; }
  const RobotDescription& description() const { return description_; }
  const std::vector<ModelBody>& bodies() const { return bodies_; }
  int num_links() const { return static_cast<int>(bodies_.size()) - 1; }  // excl. base
  double total_mass() const;

  // Body index of each motor joint and each knee joint (motor order).
  const std::array<int, 8>& motor_bodies() const { return motor_bodies_; }
  const std::array<int, 8>& knee_bodies() const { return knee_bodies_; }
  const std::array<LoopClosure, 4>& loops() const { return loops_; }  // leg order
  int BodyOfLink(const std::string& urdf_link) const;                 // -1 if absent
  // Pose of a URDF link's frame in the frame of the body that holds it.
  Eigen::Isometry3d LinkInBody(const std::string& urdf_link) const;

 private:
  RobotModel() = default;
  ModelOptions options_;
  RobotDescription description_;
  std::vector<ModelBody> bodies_;
  std::vector<std::pair<std::string, std::pair<int, Eigen::Isometry3d>>> link_to_body_;
  std::array<int, 8> motor_bodies_{};
  std::array<int, 8> knee_bodies_{};
  std::array<LoopClosure, 4> loops_{};
};

}  // namespace hrlq
