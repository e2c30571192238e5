#include <gtest/gtest.h>

#include "sim/robot_model.h"

namespace hrlq {
namespace {
TEST(RobotModel, MergedMinitaurHas16Links) {
  auto model = RobotModel::Create();
  EXPECT_EQ(model->num_links(), 16);
  EXPECT_NEAR(model->total_mass(), 6.0, 1e-12);
}
}  // namespace
}  // namespace hrlq
