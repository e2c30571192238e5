#include "io/sim_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace hrlq {
namespace {
using ::testing::HasSubstr;

std::string Dump(const SimOptions& o) { return YAML::Dump(SimOptionsToYaml(o)); }

// Reads `text` as a config and returns the error it must raise.
InputError ErrorOf(const std::string& text) {
  try {
    SimOptionsFromYaml(YAML::Load(text), "sim.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, "", "");
}

TEST(SimConfig, AnEmptyOrNullConfigIsTheDefaults) {
  EXPECT_EQ(Dump(SimOptionsFromYaml(YAML::Node(), "sim.yaml")), Dump(SimOptions()));
  EXPECT_EQ(Dump(SimOptionsFromYaml(YAML::Load("{}"), "sim.yaml")), Dump(SimOptions()));
}

TEST(SimConfig, EveryFieldRoundTripsThroughYaml) {
  // Off the defaults in every section, so a field the writer or the reader
  // skipped would show.
  SimOptions o;
  o.model.merge_fixed_links = !o.model.merge_fixed_links;
  o.model.ground_contact = GroundContact::kLowerLegs;
  o.physics.time_step_s = 0.0005;
  o.physics.solver_iterations = 77;
  o.physics.ground_friction = 0.8125;
  o.physics.planar_loops = !o.physics.planar_loops;
  o.physics.self_collision = !o.physics.self_collision;
  o.physics.cone_friction = !o.physics.cone_friction;
  o.physics.ground_shape = o.physics.ground_shape == GroundShape::kBox ? GroundShape::kPlane : GroundShape::kBox;
  o.model.inertia = InertiaSource::kPybullet;
  o.motor.kp = 1.375;
  o.motor.kd = 0.0175;
  o.sensors.pd_latency_s = 0.002;
  o.sensors.noise_rpy_rad = 0.01;
  o.control_period_s = 0.01;
  o.settle_s = 0.25;
  std::string err;
  ASSERT_TRUE(o.IsValid(&err)) << err;

  const SimOptions back = SimOptionsFromYaml(SimOptionsToYaml(o), "sim.yaml");
  EXPECT_EQ(Dump(back), Dump(o));
  EXPECT_NE(Dump(back), Dump(SimOptions()));
  EXPECT_EQ(back.model.inertia, InertiaSource::kPybullet);
  EXPECT_EQ(back.physics.self_collision, o.physics.self_collision);
  EXPECT_EQ(back.physics.cone_friction, o.physics.cone_friction);
  EXPECT_EQ(back.physics.ground_shape, o.physics.ground_shape);
  EXPECT_EQ(back.model.ground_contact, GroundContact::kLowerLegs);
  EXPECT_EQ(back.physics.time_step_s, 0.0005);
  EXPECT_EQ(back.physics.solver_iterations, 77);
  EXPECT_EQ(back.motor.kd, 0.0175);
  EXPECT_EQ(back.sensors.noise_rpy_rad, 0.01);
  EXPECT_EQ(back.settle_s, 0.25);
}

TEST(SimConfig, APresetIsTheStartAndFieldsOverrideIt) {
  const SimOptions o = SimOptionsFromYaml(YAML::Load("preset: pybullet\n"
                                                     "physics:\n"
                                                     "  solver_iterations: 90\n"),
                                          "sim.yaml");
  SimOptions expected = SimOptions::Preset("pybullet");
  EXPECT_NE(Dump(expected), Dump(SimOptions()));
  expected.physics.solver_iterations = 90;
  EXPECT_EQ(Dump(o), Dump(expected));
}

// The fields added since v1 (PhysicsV1): a physics section without them
// reads as v1 did, whatever today's defaults; a config without a physics
// section, or one that names a preset, starts from the defaults or the preset.
TEST(SimConfig, APhysicsSectionWithoutTheNewFieldsReadsAsV1) {
  const SimOptions o = SimOptionsFromYaml(YAML::Load("physics:\n  solver_iterations: 30\n"), "sim.yaml");
  EXPECT_EQ(o.physics.solver_iterations, 30);
  EXPECT_EQ(o.physics.self_collision, PhysicsV1::kSelfCollision);
  EXPECT_EQ(o.physics.cone_friction, PhysicsV1::kConeFriction);
  EXPECT_EQ(o.physics.ground_shape, PhysicsV1::kGroundShape);
  // Given, they are read.
  const SimOptions given = SimOptionsFromYaml(
      YAML::Load("physics:\n  self_collision: true\n  cone_friction: false\n  ground_shape: box\n"), "sim.yaml");
  EXPECT_TRUE(given.physics.self_collision);
  EXPECT_FALSE(given.physics.cone_friction);
  EXPECT_EQ(given.physics.ground_shape, GroundShape::kBox);
  // No physics section: today's defaults.
  const SimOptions none = SimOptionsFromYaml(YAML::Load("settle_s: 0.3\n"), "sim.yaml");
  EXPECT_EQ(none.physics.self_collision, SimOptions().physics.self_collision);
  EXPECT_EQ(none.physics.cone_friction, SimOptions().physics.cone_friction);
  // A preset's values stay when a physics section overrides other fields.
  const SimOptions py =
      SimOptionsFromYaml(YAML::Load("preset: pybullet\nphysics:\n  solver_iterations: 90\n"), "sim.yaml");
  EXPECT_EQ(py.physics.self_collision, SimOptions::Preset("pybullet").physics.self_collision);
  EXPECT_EQ(py.physics.cone_friction, SimOptions::Preset("pybullet").physics.cone_friction);
  EXPECT_NE(py.physics.cone_friction, PhysicsV1::kConeFriction);
  EXPECT_THAT(ErrorOf("physics:\n  ground_shape: hill\n").problem(), HasSubstr("plane, box"));
}

// Every field is written, the ones added since v1 too; a physics section
// without them (a config written before them) reads as v1.
TEST(SimConfig, EveryFieldIsWrittenAndAnOldSectionReadsAsV1) {
  const std::string v1 = Dump(SimOptions::Preset("v1"));
  for (const char* key : {"self_collision", "cone_friction", "ground_shape"}) {
    EXPECT_NE(v1.find(key), std::string::npos) << key;
    EXPECT_NE(Dump(SimOptions::Preset("pybullet")).find(key), std::string::npos) << key;
  }
  EXPECT_EQ(Dump(SimOptionsFromYaml(SimOptionsToYaml(SimOptions::Preset("v1")), "sim.yaml")), v1);
  EXPECT_EQ(Dump(SimOptionsFromYaml(SimOptionsToYaml(SimOptions::Preset("pybullet")), "sim.yaml")),
            Dump(SimOptions::Preset("pybullet")));
  // A committed resolved config (v1) reads as v1 and is written back unchanged.
  const std::string committed = std::string(HRLQ_SOURCE_DIR) + "/tests/fuzz/seeds/sim_config/resolved.yaml";
  const SimOptions c = LoadSimOptions(committed);
  EXPECT_EQ(c.physics.cone_friction, PhysicsV1::kConeFriction);
  EXPECT_EQ(c.physics.self_collision, PhysicsV1::kSelfCollision);
  EXPECT_THAT(Dump(c), HasSubstr("cone_friction: true"));
}

TEST(SimConfig, AnUnknownPresetNamesTheFileLineAndField) {
  const InputError e = ErrorOf("physics:\n  solver_iterations: 90\npreset: fastest\n");
  EXPECT_EQ(e.source(), "sim.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "preset");
  EXPECT_THAT(e.problem(), HasSubstr("unknown preset 'fastest'"));
  EXPECT_EQ(ErrorOf("preset: [a, b]\n").field(), "preset");
}

TEST(SimConfig, UnknownFieldsAndBadValuesNameTheirLineAndField) {
  const InputError unknown = ErrorOf("physics:\n  time_step: 0.001\n");
  EXPECT_EQ(unknown.line(), 2);
  EXPECT_THAT(unknown.what(), HasSubstr("time_step"));

  const InputError not_number = ErrorOf("motor:\n  kp: 1.0\n  kd: [0.02]\n");
  EXPECT_EQ(not_number.line(), 3);
  EXPECT_EQ(not_number.field(), "motor.kd");

  const InputError enumeration = ErrorOf("model:\n  ground_contact: feet\n");
  EXPECT_EQ(enumeration.line(), 2);
  EXPECT_EQ(enumeration.field(), "model.ground_contact");

  const InputError integer = ErrorOf("physics:\n  solver_iterations: 12.5\n");
  EXPECT_EQ(integer.field(), "physics.solver_iterations");
}

TEST(SimConfig, ValuesOutOfRangeAreRefusedByIsValid) {
  const InputError e = ErrorOf("settle_s: 11\n");
  EXPECT_EQ(e.source(), "sim.yaml");
  EXPECT_THAT(e.problem(), HasSubstr("settle_s"));
  EXPECT_THAT(ErrorOf("physics:\n  time_step_s: -0.001\n").problem(), HasSubstr("time_step_s"));
}

TEST(SimConfig, LoadSimOptionsReadsAFileAndNamesItInErrors) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hrlq_sim_config_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string good = (dir / "good.yaml").string(), bad = (dir / "bad.yaml").string();
  std::ofstream(good) << "control_period_s: 0.01\n";
  std::ofstream(bad) << "sensors:\n  noise_rpy: 0.1\n";
  EXPECT_EQ(LoadSimOptions(good).control_period_s, 0.01);
  try {
    LoadSimOptions(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), bad);
    EXPECT_EQ(e.line(), 2);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hrlq
