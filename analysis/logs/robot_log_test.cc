#include "logs/robot_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cli_fixture.h"
#include "core/error.h"
#include "minitaur_log.pb.h"

namespace hrlq::logs {
namespace {
namespace pb = robotics::reinforcement_learning::minitaur::envs;

RobotLog SmallLog() {
  RobotLog log;
  for (int i = 0; i < 4; ++i) {
    RobotLogStep s;
    s.t_s = 0.006 * i + 1.25;
    s.valid = i != 2;  // a communication drop
    s.base_position = {0.1 * i, -0.2, 0.19};
    s.base_rpy = {0.01, -0.02, 0.3 + i};
    s.angle = Vec8::Constant(1.5 + i);
    s.action = Vec8::Constant(-i);
    log.steps.push_back(s);
  }
  log.preallocated_unused = 5;
  return log;
}

std::string ErrorOf(const std::string& bytes) {
  try {
    ParseRobotLog(bytes, "log.pb");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotLog, RoundTripKeepsValuesDropsPreallocatedStepsKeepsGaps) {
  const RobotLog in = SmallLog();
  const RobotLog out = ParseRobotLog(SerialiseRobotLog(in), "log.pb");
  ASSERT_EQ(out.steps.size(), 4u);
  EXPECT_EQ(out.preallocated_unused, 5);
  EXPECT_TRUE(out.position_measured);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(out.steps[i].t_s, in.steps[i].t_s, 1e-9);
    EXPECT_EQ(out.steps[i].valid, in.steps[i].valid);
    EXPECT_EQ(out.steps[i].base_rpy, in.steps[i].base_rpy);
    EXPECT_EQ(out.steps[i].angle, in.steps[i].angle);
    EXPECT_EQ(out.steps[i].action, in.steps[i].action);
  }
  const RobotLogSummary s = Summarise(out);
  EXPECT_EQ(s.valid_steps, 3);
  ASSERT_EQ(s.gaps.size(), 1u);
  EXPECT_EQ(s.gaps[0].first_step, 2);
  EXPECT_NEAR(s.gaps[0].duration_s, 0.012, 1e-9);
  EXPECT_NEAR(s.rate_hz, 1 / 0.006, 1e-3);
  EXPECT_NEAR(s.duration_s, 0.018, 1e-9);
}

TEST(RobotLog, HardwareLogWithoutPositionSaysSo) {
  RobotLog in = SmallLog();
  for (auto& s : in.steps) s.base_position.setZero();
  EXPECT_FALSE(ParseRobotLog(SerialiseRobotLog(in), "log.pb").position_measured);
}

TEST(RobotLog, BadLogsNameFileAndStep) {
  EXPECT_NE(ErrorOf("\xff\xff\xff\xff").find("log.pb: not a MinitaurEpisode protocol buffer"), std::string::npos);
  const std::string good = SerialiseRobotLog(SmallLog());
  // Cut in the middle of a message: the parse fails (protobuf sees the
  // length prefix of a sub-message run past the end).
  EXPECT_NE(ErrorOf(good.substr(0, good.size() / 2 + 3)).find("parse failed"), std::string::npos);

  pb::MinitaurEpisode e;
  ASSERT_TRUE(e.ParseFromString(good));
  pb::MinitaurEpisode wrong_motors = e;
  wrong_motors.mutable_state_action(1)->mutable_motor_states()->RemoveLast();
  EXPECT_EQ(ErrorOf(wrong_motors.SerializeAsString()), "log.pb: step 1: 7 motor states, expected 8");

  pb::MinitaurEpisode nan = e;
  nan.mutable_state_action(3)->mutable_motor_states(4)->set_torque(NAN);
  EXPECT_EQ(ErrorOf(nan.SerializeAsString()), "log.pb: step 3: a value is not finite (NaN or infinite)");

  pb::MinitaurEpisode back = e;
  back.mutable_state_action(3)->mutable_time()->set_nanos(0);
  EXPECT_NE(ErrorOf(back.SerializeAsString()).find("log.pb: step 3: time 1.000000000 s is not after"),
            std::string::npos);

  pb::MinitaurEpisode none;
  none.add_state_action()->set_info_valid(false);
  EXPECT_EQ(ErrorOf(none.SerializeAsString()), "log.pb: no valid step in 1 steps");
  EXPECT_EQ(ErrorOf(""), "log.pb: no valid step in 0 steps");
}

TEST(RobotLog, FromTrajectoryRecordsTruthAndCommands) {
  std::vector<TrajectorySample> traj(3);
  for (int i = 0; i < 3; ++i) {
    traj[i].t_s = 0.006 * i;
    traj[i].rpy = {0, 0, 0.06 * i};
    traj[i].motor_command = Vec8::Constant(i);
    traj[i].motor_angle = Vec8::Constant(10 + i);
  }
  const RobotLog log = RobotLogFromTrajectory(traj);
  ASSERT_EQ(log.steps.size(), 3u);
  EXPECT_NEAR(log.steps[2].base_rpy_rate.z(), 10.0, 1e-9);
  EXPECT_EQ(log.steps[0].action, traj[1].motor_command);
  EXPECT_EQ(log.steps[2].action, traj[2].motor_command);
  EXPECT_EQ(log.steps[1].angle, traj[1].motor_angle);
}

class LogCli : public hrlq::testing::CliTest {};

TEST_F(LogCli, EvalWritesAProtoLogThatShowAndConvertRead) {
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + Path("p.json")).status, 0);
  const auto r = Hrl("eval --policy " + Path("p.json") + " --path " + Source("paths/path1.yaml") +
                     " --time-limit 0.3 --log-proto " + Path("sim.pb"));
  ASSERT_EQ(r.status, 0) << r.err;
  const RobotLog log = ReadRobotLog(Path("sim.pb"));
  EXPECT_EQ(log.steps.size(), 51u);  // t = 0 and 50 steps of 6 ms
  EXPECT_TRUE(log.position_measured);

  const auto show = Hrl("log show " + Path("sim.pb"));
  ASSERT_EQ(show.status, 0) << show.err;
  EXPECT_NE(show.out.find("steps: 51 (51 valid, 0 invalid"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("rate: 166.67 Hz"), std::string::npos) << show.out;

  const auto conv = Hrl("log convert " + Path("sim.pb") + " --out " + Path("sim.csv"));
  ASSERT_EQ(conv.status, 0) << conv.err;
  const std::string csv = Read(Path("sim.csv"));
  EXPECT_EQ(csv.substr(0, 20), "t_s,valid,x_m,y_m,z_");
  EXPECT_EQ(Lines(csv), 52);
}

TEST_F(LogCli, BadLogExitsTwoAndWritesNothing) {
  Write("bad.pb", "\xff\xff\xff\xff");
  const auto r = Hrl("log convert " + Path("bad.pb") + " --out " + Path("out.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.pb: not a MinitaurEpisode"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1);
  EXPECT_FALSE(std::filesystem::exists(Path("out.csv")));
}

TEST_F(LogCli, MocapShowNeedsDeclaredUnitsOrAFlag) {
  const std::string csv = "# kind: markers\n# up: y\ntime_s,marker_id,x,y,z,confidence\n1,1,0,0,0,1\n";
  Write("cap.csv", csv);
  auto r = Hrl("log show " + Path("cap.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cap.csv: units: not declared"), std::string::npos) << r.err;
  r = Hrl("log show " + Path("cap.csv") + " --mocap-units mm");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("kind: motion capture, markers (units mm, y up)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames: 1"), std::string::npos) << r.out;
  r = Hrl("log show " + Path("cap.csv") + " --mocap-units inch");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--mocap-units: unknown value 'inch'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hrlq::logs
