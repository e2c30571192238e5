#include "sim/world.h"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyPoint2Point.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.h"

// Bullet's dynamic-AABB-tree margin is a process-wide global; pybullet sets it
// to zero. It is written once, before any world exists.
extern btScalar gDbvtMargin;

namespace hrlq {
namespace {

constexpr int kGroundGroup = 1;
constexpr int kRobotGroup = 2;

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
btQuaternion Bt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Eigen::Vector3d Eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
Eigen::Quaterniond Eig(const btQuaternion& q) { return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()); }
btTransform Bt(const Eigen::Isometry3d& t) {
  return btTransform(Bt(Eigen::Quaterniond(t.linear()).normalized()), Bt(Eigen::Vector3d(t.translation())));
}
Eigen::Isometry3d Eig(const btTransform& t) {
  Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
  r.linear() = Eig(t.getRotation()).toRotationMatrix();
  r.translation() = Eig(t.getOrigin());
  return r;
}

// The knee loop closure of one leg in the plane of the leg. All four joints
// of a Minitaur leg turn about parallel axes, so the loop can only open in
// the plane normal to them: a point-to-point constraint's third row (along
// the axis) has a zero Jacobian and only costs solver time. This one has the
// two in-plane rows.
ATTRIBUTE_ALIGNED16(class)
PlanarLoopConstraint : public btMultiBodyConstraint {
 public:
  BT_DECLARE_ALIGNED_ALLOCATOR();
  PlanarLoopConstraint(btMultiBody * body, int link_a, int link_b, const btVector3& pivot_a, const btVector3& pivot_b,
                       const btVector3& axis_in_a)
      : btMultiBodyConstraint(body, body, link_a, link_b, 2, false, MULTIBODY_CONSTRAINT_POINT_TO_POINT),
        pivot_a_(pivot_a),
        pivot_b_(pivot_b),
        axis_in_a_(axis_in_a.normalized()) {
    m_data.resize(2);
  }
  void finalizeMultiDof() override {}
  int getIslandIdA() const override { return IslandOf(m_bodyA, m_linkA); }
  int getIslandIdB() const override { return IslandOf(m_bodyB, m_linkB); }
  void debugDraw(btIDebugDraw*) override {}
  void createConstraintRows(btMultiBodyConstraintArray & rows, btMultiBodyJacobianData & data,
                            const btContactSolverInfo& info) override {
    const btVector3 pa = m_bodyA->localPosToWorld(m_linkA, pivot_a_);
    const btVector3 pb = m_bodyB->localPosToWorld(m_linkB, pivot_b_);
    const btVector3 axis = m_bodyA->localDirToWorld(m_linkA, axis_in_a_);
    btVector3 n[2];
    btPlaneSpace1(axis, n[0], n[1]);
    for (int i = 0; i < 2; ++i) {
      btMultiBodySolverConstraint& row = rows.expandNonInitializing();
      row.m_orgConstraint = this;
      row.m_orgDofIndex = i;
      row.m_relpos1CrossNormal.setValue(0, 0, 0);
      row.m_contactNormal1.setValue(0, 0, 0);
      row.m_relpos2CrossNormal.setValue(0, 0, 0);
      row.m_contactNormal2.setValue(0, 0, 0);
      row.m_angularComponentA.setValue(0, 0, 0);
      row.m_angularComponentB.setValue(0, 0, 0);
      row.m_solverBodyIdA = data.m_fixedBodyId;
      row.m_solverBodyIdB = data.m_fixedBodyId;
      const btVector3 normal = -n[i];
      fillMultiBodyConstraint(row, data, nullptr, nullptr, btVector3(0, 0, 0), normal, pa, pb, (pa - pb).dot(normal),
                              info, -m_maxAppliedImpulse, m_maxAppliedImpulse);
    }
  }

 private:
  static int IslandOf(const btMultiBody* mb, int link) {
    const btMultiBodyLinkCollider* c = link < 0 ? mb->getBaseCollider() : mb->getLink(link).m_collider;
    return c ? c->getIslandTag() : -1;
  }
  btVector3 pivot_a_, pivot_b_, axis_in_a_;
};

// A body's collider that also skips the bodies in `exempt` (Bullet's own
// ignore list is not consulted by multibody link colliders).
class RobotLinkCollider : public btMultiBodyLinkCollider {
 public:
  using btMultiBodyLinkCollider::btMultiBodyLinkCollider;
  std::vector<const btCollisionObject*> exempt;
  bool checkCollideWithOverride(const btCollisionObject* co) const override {
    if (std::find(exempt.begin(), exempt.end(), co) != exempt.end()) return false;
    return btMultiBodyLinkCollider::checkCollideWithOverride(co);
  }
};

void SetGlobalsOnce() {
  static std::once_flag once;
  std::call_once(once, [] { gDbvtMargin = btScalar(0); });
}

}  // namespace

struct World::Impl {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<RobotLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> loops;
  std::unique_ptr<btCollisionShape> ground_shape;
  std::unique_ptr<btCollisionObject> ground;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;

  ~Impl() {
    for (auto& c : loops) world.removeMultiBodyConstraint(c.get());
    if (body) world.removeMultiBody(body.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    if (ground) world.removeCollisionObject(ground.get());
  }

  btCollisionShape* MakeShape(const ModelBody& b) {
    if (b.shapes.empty()) return nullptr;
    auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false);
    compound->setMargin(kCollisionMargin);
    for (const auto& s : b.shapes) {
      std::unique_ptr<btCollisionShape> child;
      switch (s.kind) {
        case CollisionShape::Kind::kBox:
          child = std::make_unique<btBoxShape>(Bt(Eigen::Vector3d(0.5 * s.box_size)));
          break;
        case CollisionShape::Kind::kCylinder: {
          // A 32-sided convex hull, as pybullet builds URDF cylinders.
          auto hull = std::make_unique<btConvexHullShape>();
          constexpr int kSides = 32;
          for (int i = 0; i < kSides; ++i) {
            const double a = 2.0 * M_PI * i / kSides;
            for (double z : {-0.5 * s.length_m, 0.5 * s.length_m})
              hull->addPoint(btVector3(s.radius_m * std::sin(a), s.radius_m * std::cos(a), z), false);
          }
          hull->recalcLocalAabb();
          child = std::move(hull);
          break;
        }
        case CollisionShape::Kind::kSphere: child = std::make_unique<btSphereShape>(s.radius_m); break;
      }
      child->setMargin(kCollisionMargin);
      compound->addChildShape(Bt(s.origin), child.get());
      shapes.push_back(std::move(child));
    }
    btCollisionShape* out = compound.get();
    shapes.push_back(std::move(compound));
    return out;
  }
};

World::World(std::shared_ptr<const RobotModel> model, const PhysicsOptions& options)
    : model_(std::move(model)), options_(options), impl_(std::make_unique<Impl>()) {
  SetGlobalsOnce();
  std::string err;
  HRLQ_CHECK(options_.IsValid(&err), err);
  auto& w = impl_->world;
  w.setGravity(btVector3(0, 0, -options_.gravity_mps2));
  btContactSolverInfo& si = w.getSolverInfo();
  si.m_numIterations = options_.solver_iterations;
  si.m_leastSquaresResidualThreshold = options_.residual_threshold;
  si.m_erp2 = options_.erp2;
  si.m_frictionERP = options_.friction_erp;
  si.m_linearSlop = options_.linear_slop;
  si.m_warmstartingFactor = options_.warmstarting_factor;
  si.m_minimumSolverBatchSize = 0;
  si.m_erp = options_.loop_erp;
  si.m_numNonContactInnerIterations = options_.loop_inner_iterations;
  if (!options_.warmstarting) si.m_solverMode &= ~SOLVER_USE_WARMSTARTING;
  if (!options_.cone_friction) si.m_solverMode |= SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
  // Warm starting of multibody contacts is a separate switch in Bullet 3
  // (off by default, and off in pybullet).
  if (options_.articulated_warmstarting_factor > 0) {
    si.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    si.m_articulatedWarmstartingFactor = options_.articulated_warmstarting_factor;
  }

  // Ground: a static plane z = 0, or pybullet's box with its top there.
  impl_->ground = std::make_unique<btCollisionObject>();
  if (options_.ground_shape == GroundShape::kBox) {
    constexpr double kHalfSide = 15, kHalfDepth = 5;  // m
    impl_->ground_shape = std::make_unique<btBoxShape>(btVector3(kHalfSide, kHalfSide, kHalfDepth));
    impl_->ground_shape->setMargin(kCollisionMargin);
    impl_->ground->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -kHalfDepth)));
  } else {
    impl_->ground_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
  }
  impl_->ground->setCollisionShape(impl_->ground_shape.get());
  impl_->ground->setFriction(options_.ground_friction);
  impl_->ground->setRestitution(options_.ground_restitution);
  w.addCollisionObject(impl_->ground.get(), kGroundGroup, kRobotGroup);

  // The multibody.
  const auto& bodies = model_->bodies();
  const int n = model_->num_links();
  const ModelBody& base = bodies[0];
  impl_->body = std::make_unique<btMultiBody>(n, base.mass_kg, Bt(base.inertia_diag), false, false);
  btMultiBody* mb = impl_->body.get();
  for (int i = 1; i <= n; ++i) {
    const ModelBody& b = bodies[i];
    // The last argument exempts a body and its parent from colliding
    // (self-collision; pybullet's rule).
    if (b.fixed_joint) {
      mb->setupFixed(i - 1, b.mass_kg, Bt(b.inertia_diag), b.parent - 1, Bt(b.rot_parent_to_this),
                     Bt(b.parent_com_to_pivot), Bt(b.pivot_to_com), true);
    } else {
      mb->setupRevolute(i - 1, b.mass_kg, Bt(b.inertia_diag), b.parent - 1, Bt(b.rot_parent_to_this), Bt(b.axis),
                        Bt(b.parent_com_to_pivot), Bt(b.pivot_to_com), true);
    }
    mb->getLink(i - 1).m_jointDamping = 0;
    mb->getLink(i - 1).m_jointFriction = 0;
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(options_.body_damping);
  mb->setAngularDamping(options_.body_damping);
  mb->setHasSelfCollision(options_.self_collision);
  mb->setCanSleep(false);
  w.addMultiBody(mb);

  // Colliders: one compound shape per body, in the body (COM) frame.
  for (int i = 0; i <= n; ++i) {
    const ModelBody& b = bodies[i];
    btCollisionShape* shape = impl_->MakeShape(b);
    if (!shape) continue;
    auto col = std::make_unique<RobotLinkCollider>(mb, i - 1);
    col->setCollisionShape(shape);
    const double mu = b.contact.present ? b.contact.lateral_friction : 0.5;
    col->setFriction(mu);
    col->setRestitution(0);
    if (options_.soft_contact && b.contact.has_stiffness)
      col->setContactStiffnessAndDamping(b.contact.stiffness, b.contact.damping);
    if (options_.friction_anchors && b.contact.present)
      col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    const int mask = (b.touches_ground ? kGroundGroup : 0) | (options_.self_collision ? kRobotGroup : 0);
    w.addCollisionObject(col.get(), kRobotGroup, mask);
    if (i == 0)
      mb->setBaseCollider(col.get());
    else
      mb->getLink(i - 1).m_collider = col.get();
    impl_->colliders.push_back(std::move(col));
  }

  // Knee loop closures. The two lower legs of a loop do not collide with
  // each other: the loop joins them at the toe.
  auto collider_of = [&](int body) -> RobotLinkCollider* {
    for (auto& c : impl_->colliders)
      if (c->m_link == body - 1) return c.get();
    return nullptr;
  };
  for (const LoopClosure& lc : model_->loops()) {
    RobotLinkCollider* ca = collider_of(lc.body_a);
    RobotLinkCollider* cb = collider_of(lc.body_b);
    if (ca && cb) {
      ca->exempt.push_back(cb);
      cb->exempt.push_back(ca);
    }
    std::unique_ptr<btMultiBodyConstraint> c;
    if (options_.planar_loops)
      c = std::make_unique<PlanarLoopConstraint>(mb, lc.body_a - 1, lc.body_b - 1, Bt(lc.pivot_a), Bt(lc.pivot_b),
                                                 Bt(model_->bodies()[lc.body_a].axis));
    else
      c = std::make_unique<btMultiBodyPoint2Point>(mb, lc.body_a - 1, mb, lc.body_b - 1, Bt(lc.pivot_a),
                                                   Bt(lc.pivot_b));
    c->setMaxAppliedImpulse(options_.loop_max_impulse);
    w.addMultiBodyConstraint(c.get());
    impl_->loops.push_back(std::move(c));
  }
  SetResetPose();
}

World::~World() = default;

void World::SetPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation, const Vec8& motor_angles,
                    const Vec8& knee_angles) {
  btMultiBody* mb = impl_->body.get();
  Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
  link.linear() = orientation.normalized().toRotationMatrix();
  link.translation() = position;
  const Eigen::Isometry3d body = link * model_->bodies()[0].link_in_body.inverse();
  mb->setBaseWorldTransform(Bt(body));
  mb->setBaseVel(btVector3(0, 0, 0));
  mb->setBaseOmega(btVector3(0, 0, 0));
  for (int i = 0; i < mb->getNumLinks(); ++i) {
    if (mb->getLink(i).m_jointType == btMultibodyLink::eRevolute) {
      mb->setJointPos(i, 0);
      mb->setJointVel(i, 0);
    }
  }
  for (int k = 0; k < 8; ++k) {
    mb->setJointPos(model_->motor_bodies()[k] - 1, motor_angles[k]);
    mb->setJointPos(model_->knee_bodies()[k] - 1, knee_angles[k]);
  }
  mb->clearForcesAndTorques();
  mb->clearVelocities();
  mb->updateCollisionObjectWorldTransforms(impl_->scratch_q, impl_->scratch_v);
  mb->forwardKinematics(impl_->scratch_q, impl_->scratch_v);
  impl_->world.updateAabbs();
}

void World::SetResetPose(double x, double y, double yaw) {
  Vec8 motors, knees;
  for (int k = 0; k < 8; ++k) {
    const double dir = MinitaurLayout::kMotorDirection[k];
    motors[k] = dir * MinitaurLayout::kResetMotorAngle;
    knees[k] = dir * MinitaurLayout::kResetKneeAngle;
  }
  SetPose(Eigen::Vector3d(x, y, MinitaurLayout::kResetBaseHeight),
          Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())), motors, knees);
}

void World::SetMotorTorques(const Vec8& torques) {
  btMultiBody* mb = impl_->body.get();
  for (int k = 0; k < 8; ++k) {
    const int link = model_->motor_bodies()[k] - 1;
    mb->addJointTorque(link, torques[k]);
  }
}

void World::Step() {
  impl_->world.stepSimulation(options_.time_step_s, 0, options_.time_step_s);
  ++steps_;
  time_s_ = steps_ * options_.time_step_s;
}

BaseState World::Base() const {
  const btMultiBody* mb = impl_->body.get();
  BaseState s;
  const Eigen::Isometry3d body = Eig(mb->getBaseWorldTransform());
  const Eigen::Isometry3d link = body * model_->bodies()[0].link_in_body;
  s.position = link.translation();
  s.orientation = Eigen::Quaterniond(link.linear()).normalized();
  s.linear_velocity = Eig(mb->getBaseVel());
  s.angular_velocity = Eig(mb->getBaseOmega());
  return s;
}

Vec8 World::MotorJointAngles() const {
  Vec8 q;
  for (int k = 0; k < 8; ++k) q[k] = impl_->body->getJointPos(model_->motor_bodies()[k] - 1);
  return q;
}
Vec8 World::MotorJointVelocities() const {
  Vec8 v;
  for (int k = 0; k < 8; ++k) v[k] = impl_->body->getJointVel(model_->motor_bodies()[k] - 1);
  return v;
}
Vec8 World::KneeJointAngles() const {
  Vec8 q;
  for (int k = 0; k < 8; ++k) q[k] = impl_->body->getJointPos(model_->knee_bodies()[k] - 1);
  return q;
}

Eigen::Isometry3d World::BodyPose(int body) const {
  const btMultiBody* mb = impl_->body.get();
  if (body == 0) return Eig(mb->getBaseWorldTransform());
  return Eig(mb->getLink(body - 1).m_cachedWorldTransform);
}

Eigen::Isometry3d World::LinkPose(const std::string& urdf_link) const {
  const int b = model_->BodyOfLink(urdf_link);
  HRLQ_CHECK(b >= 0, "unknown link " + urdf_link);
  return BodyPose(b) * model_->LinkInBody(urdf_link);
}

Eigen::Vector3d World::CenterOfMass() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double m = 0;
  const auto& bodies = model_->bodies();
  for (size_t i = 0; i < bodies.size(); ++i) {
    c += bodies[i].mass_kg * BodyPose(static_cast<int>(i)).translation();
    m += bodies[i].mass_kg;
  }
  return c / m;
}

double World::LoopClosureError() const {
  double worst = 0;
  for (const LoopClosure& lc : model_->loops()) {
    const Eigen::Vector3d a = BodyPose(lc.body_a) * lc.pivot_a;
    const Eigen::Vector3d b = BodyPose(lc.body_b) * lc.pivot_b;
    worst = std::max(worst, (a - b).norm());
  }
  return worst;
}

namespace {
// Touching contact points of the manifolds that `pick` selects.
template <class Pick>
int CountContacts(btDispatcher* d, Pick pick) {
  int n = 0;
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* m = d->getManifoldByIndexInternal(i);
    if (!pick(m)) continue;
    for (int j = 0; j < m->getNumContacts(); ++j)
      if (m->getContactPoint(j).getDistance() <= 0) ++n;
  }
  return n;
}
}  // namespace

int World::GroundContacts() const {
  const btCollisionObject* ground = impl_->ground.get();
  return CountContacts(impl_->world.getDispatcher(), [ground](const btPersistentManifold* m) {
    return m->getBody0() == ground || m->getBody1() == ground;
  });
}

int World::SelfContacts() const {
  const btCollisionObject* ground = impl_->ground.get();
  return CountContacts(impl_->world.getDispatcher(), [ground](const btPersistentManifold* m) {
    return m->getBody0() != ground && m->getBody1() != ground;
  });
}

int World::LastSolverIterations() const {
  btAlignedObjectArray<btSolverAnalyticsData> islands;
  impl_->world.getAnalyticsData(islands);
  int most = 0;
  for (int i = 0; i < islands.size(); ++i) most = std::max(most, islands[i].m_numIterationsUsed);
  return most;
}

Eigen::Vector3d RollPitchYaw(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw);
}

}  // namespace hrlq
