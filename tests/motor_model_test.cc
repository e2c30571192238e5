#include "sim/motor_model.h"

#include <gtest/gtest.h>

namespace hrlq {
namespace {

MotorOptions Opts() {
  MotorOptions m;
  m.kp = 1.2;
  m.kd = 0.02;
  return m;
}

TEST(MotorModel, DefaultsAreValid) {
  std::string err;
  EXPECT_TRUE(MotorOptions().IsValid(&err)) << err;
}

TEST(MotorModel, TorqueTableInterpolatesAndHolds) {
  const MotorOptions m = Opts();
  EXPECT_DOUBLE_EQ(TorqueFromCurrent(m, 0), 0.0);
  EXPECT_DOUBLE_EQ(TorqueFromCurrent(m, 10), 1.0);
  EXPECT_DOUBLE_EQ(TorqueFromCurrent(m, 15), 1.45);   // halfway between 1 and 1.9
  EXPECT_DOUBLE_EQ(TorqueFromCurrent(m, 35), 2.725);  // between 2.45 and 3.0
  EXPECT_DOUBLE_EQ(TorqueFromCurrent(m, 60), 3.5);
  EXPECT_DOUBLE_EQ(TorqueFromCurrent(m, 1000), 3.5);  // held at the last value
}

TEST(MotorModel, SmallErrorByHand) {
  // q error 0.1 rad, at rest: pwm = 1.2 * 0.1 = 0.12; V = 0.12 * 16 = 1.92 V;
  // I = 1.92 / 0.186 = 10.3226 A -> torque 1 + 0.3226 * 0.09 = 1.029032 N m.
  const MotorOutput o = MotorTorque(Opts(), 0.1, 0.0, 0.0, 0.0);
  EXPECT_NEAR(o.pwm, 0.12, 1e-15);
  const double current = 0.12 * 16.0 / 0.186;
  EXPECT_NEAR(o.current_a, current, 1e-12);
  EXPECT_NEAR(o.torque_nm, 1.0 + (current - 10.0) / 10.0 * 0.9, 1e-12);
  EXPECT_NEAR(o.observed_torque_nm, 0.0954 * current, 1e-12);
}

TEST(MotorModel, DampingAndBackEmfByHand) {
  // Observed velocity 2 rad/s through kd: pwm = 1.2 * 0.5 - 0.02 * 2 = 0.56.
  // Back-EMF from the true velocity 3 rad/s: V = 0.56 * 16 - 0.0954 * 3.
  const MotorOutput o = MotorTorque(Opts(), 0.5, 0.0, 2.0, 3.0);
  EXPECT_NEAR(o.pwm, 0.56, 1e-15);
  const double v = 0.56 * 16 - 0.0954 * 3;
  EXPECT_NEAR(o.current_a, v / 0.186, 1e-12);
  const double i = v / 0.186;  // 46.6 A: between 40 (3.0) and 50 (3.25)
  EXPECT_NEAR(o.torque_nm, 3.0 + (i - 40) / 10 * 0.25, 1e-12);
}

TEST(MotorModel, SaturationOfPwmVoltageAndSensor) {
  // Large error: PWM clipped at 1 -> 16 V -> 86 A -> table end 3.5 N m; the
  // sensor clips at 5.7 N m (0.0954 * 86 = 8.2).
  const MotorOutput o = MotorTorque(Opts(), 10.0, 0.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(o.pwm, 1.0);
  EXPECT_DOUBLE_EQ(o.torque_nm, 3.5);
  EXPECT_DOUBLE_EQ(o.observed_torque_nm, 5.7);
  // Negative side, symmetric.
  const MotorOutput n = MotorTorque(Opts(), -10.0, 0.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(n.pwm, -1.0);
  EXPECT_DOUBLE_EQ(n.torque_nm, -3.5);
  EXPECT_DOUBLE_EQ(n.observed_torque_nm, -5.7);
  // Net voltage clipped at 50 V: PWM -1 while spinning forward at 500 rad/s:
  // -16 - 47.7 = -63.7 V -> -50 V -> -268.8 A -> -3.5 N m.
  const MotorOutput c = MotorTorque(Opts(), -10.0, 0.0, 0.0, 500.0);
  EXPECT_DOUBLE_EQ(c.current_a, -50.0 / 0.186);
  EXPECT_DOUBLE_EQ(c.torque_nm, -3.5);
}

TEST(MotorModel, BackEmfCanReverseTheTorque) {
  // Commanding forward while spinning fast forward: net voltage negative.
  const MotorOutput o = MotorTorque(Opts(), 0.05, 0.0, 0.0, 200.0);
  EXPECT_GT(o.pwm, 0);
  EXPECT_LT(o.current_a, 0);
  EXPECT_LT(o.torque_nm, 0);
}

TEST(MotorModel, StrengthRatioScales) {
  MotorOptions m = Opts();
  m.strength_ratio = 0.5;
  EXPECT_DOUBLE_EQ(MotorTorque(m, 10.0, 0.0, 0.0, 0.0).torque_nm, 1.75);
}

TEST(MotorModel, InvalidTablesAreRejected) {
  MotorOptions m;
  m.current_table_a = {0, 10, 10};
  m.torque_table_nm = {0, 1, 2};
  std::string err;
  EXPECT_FALSE(m.IsValid(&err));
  EXPECT_NE(err.find("current_table_a"), std::string::npos) << err;
  m = MotorOptions();
  m.kp = -1;
  EXPECT_FALSE(m.IsValid(&err));
  EXPECT_NE(err.find("motor.kp"), std::string::npos) << err;
}

}  // namespace
}  // namespace hrlq
