#include <gtest/gtest.h>

#include "core/error.h"
#include "sim/robot_model.h"

namespace hrlq {
namespace {
TEST(RobotModel, MergedMinitaurHas16Links) {
  auto model = RobotModel::Create();
  EXPECT_EQ(model->num_links(), 16);
  EXPECT_NEAR(model->total_mass(), 6.0, 1e-12);
}

// The body's mass and its centre (ModelOptions::payload_kg at
// payload_position_m): the base gains the mass, its centre moves to the
// mass-weighted mean, and the other bodies are untouched.
TEST(RobotModel, PayloadAddsItsMassAndMovesTheBasesCentre) {
  const auto plain = RobotModel::Create();
  ModelOptions o;
  o.payload_kg = 0.5;
  o.payload_position_m = {0.1, -0.04, 0.02};
  const auto loaded = RobotModel::Create(o);
  EXPECT_NEAR(loaded->total_mass(), plain->total_mass() + 0.5, 1e-12);
  const ModelBody& a = plain->bodies()[0];
  const ModelBody& b = loaded->bodies()[0];
  EXPECT_NEAR(b.mass_kg, a.mass_kg + 0.5, 1e-12);
  // The body frame's origin is its centre of mass; link_in_body maps the
  // base link's frame into it, so its inverse's translation is the centre.
  const Eigen::Vector3d ca = a.link_in_body.inverse().translation();
  const Eigen::Vector3d cb = b.link_in_body.inverse().translation();
  const Eigen::Vector3d expected = (a.mass_kg * ca + 0.5 * Eigen::Vector3d(0.1, -0.04, 0.02)) / (a.mass_kg + 0.5);
  EXPECT_LT((cb - expected).norm(), 1e-12);
  EXPECT_GT(b.inertia_diag.sum(), a.inertia_diag.sum());  // a point mass away from the centre
  for (size_t i = 1; i < plain->bodies().size(); ++i)
    EXPECT_EQ(loaded->bodies()[i].mass_kg, plain->bodies()[i].mass_kg) << i;
}

TEST(RobotModel, PayloadThatLeavesTheBaseWithoutMassIsAnInputError) {
  ModelOptions o;
  o.payload_kg = -50;
  EXPECT_THROW(RobotModel::Create(o), InputError);
  o.payload_kg = 0.1;
  o.payload_position_m = {0, 0};
  EXPECT_THROW(RobotModel::Create(o), InputError);
}
}  // namespace
}  // namespace hrlq
