#include "control/policy_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/random.h"
#include "temp_dir_test.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

class PolicyIoTest : public testing::TempDirTest {
 protected:
};

HierarchicalPolicy RandomPolicy(PolicyMethod m, int k, bool bias, uint64_t seed) {
  PolicySpec spec;
  spec.method = m;
  spec.latent_dim = k;
  spec.high_level_bias = bias && m != PolicyMethod::kFlat;
  spec.low_level_bias = bias;
  spec.min_duration_steps = 150;
  spec.pmtg = PmtgOptions::PerLegDefaults();  // the per-leg format (files without "generator")
  spec.pmtg.walking_height = 0.35;
  spec.pmtg.frequency_hz.default_value = 1.75;
  HierarchicalPolicy p(spec);
  Rng rng(seed);
  Eigen::VectorXd theta(p.NumParameters());
  for (int i = 0; i < theta.size(); ++i) theta[i] = rng.Normal() * std::pow(10.0, rng.Uniform(-12, 3));
  // Awkward values: negative zero, the smallest subnormal, a 17-digit value.
  theta[0] = -0.0;
  theta[1] = std::numeric_limits<double>::denorm_min();
  theta[2] = 0.1 + 0.2;
  p.SetParameters(theta);
  ObsNormalisation norm;
  norm.mean.resize(kObsStatsDim);
  norm.std.resize(kObsStatsDim);
  for (int i = 0; i < kObsStatsDim; ++i) {
    norm.mean[i] = rng.Normal();
    norm.std[i] = 0.01 + rng.Uniform();
  }
  p.SetNormalisation(norm, 123456789012LL);
  return p;
}

bool BitEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The InputError message for `text`, or "" if it loads.
std::string LoadError(const std::string& text) {
  try {
    ParsePolicy(text, "policy.json");
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos);
    EXPECT_EQ(what.rfind("policy.json", 0), 0u) << what;
    return what;
  }
  return "";
}

Json Valid(PolicyMethod m = PolicyMethod::kLatent) {
  return Json::parse(SerialisePolicy(RandomPolicy(m, 4, false, 1)));
}

TEST_F(PolicyIoTest, RoundTripIsBitExactForEveryMethod) {
  for (PolicyMethod m : {PolicyMethod::kFlat, PolicyMethod::kExpert, PolicyMethod::kLatent})
    for (bool bias : {false, true}) {
      const HierarchicalPolicy p = RandomPolicy(m, 3, bias, 17);
      const fs::path file = dir_ / "p.json";
      SavePolicy(p, file);
      const HierarchicalPolicy q = LoadPolicy(file);
      EXPECT_EQ(q.method(), m);
      EXPECT_EQ(q.spec().CommandDim(), p.spec().CommandDim());
      EXPECT_EQ(q.spec().high_level_bias, p.spec().high_level_bias);
      EXPECT_EQ(q.spec().low_level_bias, bias);
      if (m != PolicyMethod::kFlat) {
        EXPECT_EQ(q.spec().min_duration_steps, 150);
      }
      EXPECT_EQ(q.spec().pmtg.walking_height, 0.35);
      EXPECT_EQ(q.spec().pmtg.frequency_hz.default_value, 1.75);
      EXPECT_TRUE(BitEqual(q.GetParameters(), p.GetParameters())) << MethodName(m);
      EXPECT_TRUE(std::signbit(q.GetParameters()[0]));
      EXPECT_TRUE(BitEqual(q.normalisation().mean, p.normalisation().mean));
      EXPECT_TRUE(BitEqual(q.normalisation().std, p.normalisation().std));
      EXPECT_EQ(q.low_level().obs_count, 123456789012LL);
      // Writing again gives the same bytes.
      EXPECT_EQ(SerialisePolicy(q), ReadFileOrThrow(file));
    }
}

TEST_F(PolicyIoTest, WrongDimensionSaysWhatDoesNotMatch) {
  Json j = Valid();
  j["low_level"]["weights"]["values"].erase(0);
  EXPECT_EQ(LoadError(j.dump()), "policy.json: low_level.weights: expected 16 x 16 = 256 values, found 255");

  j = Valid();
  j["dimensions"]["low_level_inputs"] = 17;
  EXPECT_EQ(LoadError(j.dump()),
            "policy.json: dimensions.low_level_inputs: expected 16 for method latent with "
            "command_dim 4, found 17");

  j = Valid();
  j["high_level"]["weights"]["rows"] = 4;
  EXPECT_EQ(LoadError(j.dump()), "policy.json: high_level.weights.rows: expected 5 (outputs), found 4");

  j = Valid();
  j["low_level"]["normaliser"]["std"].push_back(1.0);
  EXPECT_EQ(LoadError(j.dump()), "policy.json: low_level.normaliser.std: expected 12 values, found 13");

  j = Valid(PolicyMethod::kExpert);
  j["dimensions"]["command_dim"] = 2;
  EXPECT_EQ(LoadError(j.dump()), "policy.json: dimensions.command_dim: expected 1 for method expert, found 2");

  j = Valid();
  j["dimensions"]["parameters"] = 1;
  EXPECT_NE(LoadError(j.dump()).find("dimensions.parameters: expected 276"), std::string::npos);
}

TEST_F(PolicyIoTest, MissingFieldAndWrongType) {
  Json j = Valid();
  j["pmtg"].erase("walking_height");
  EXPECT_EQ(LoadError(j.dump()), "policy.json: pmtg.walking_height: missing field");

  j = Valid();
  j.erase("low_level");
  EXPECT_EQ(LoadError(j.dump()), "policy.json: low_level: missing field");

  j = Valid();
  j["low_level"].erase("bias");
  EXPECT_EQ(LoadError(j.dump()), "policy.json: low_level.bias: missing field");

  j = Valid();
  j["low_level"]["weights"]["rows"] = "16";
  EXPECT_EQ(LoadError(j.dump()), "policy.json: low_level.weights.rows: expected an integer, found string");

  j = Valid();
  j["pmtg"]["frequency_hz"] = 2.5;
  EXPECT_EQ(LoadError(j.dump()), "policy.json: pmtg.frequency_hz: expected an object, found number");

  j = Valid();
  j["pmtg"]["swing_stance_ratio"] = 9.0;  // well-formed but invalid
  EXPECT_EQ(LoadError(j.dump()), "policy.json: pmtg.swing_stance_ratio: 9 is not in [0.2, 5]");

  j = Valid();
  j["low_level"]["normaliser"]["std"][3] = 0.0;
  EXPECT_EQ(LoadError(j.dump()), "policy.json: low_level.normaliser.std[3]: 0 is not positive");

  EXPECT_EQ(LoadError("[1, 2]"), "policy.json: expected a JSON object, found array");
}

TEST_F(PolicyIoTest, NonFiniteWeightsAreRejected) {
  Json j = Valid();
  j["low_level"]["weights"]["values"][7] = nullptr;  // how JSON writers spell NaN
  EXPECT_EQ(LoadError(j.dump()),
            "policy.json: low_level.weights.values[7]: expected a number, found null (NaN and "
            "missing values are not allowed)");

  std::string text = Valid().dump();
  const std::string key = "\"values\":[";
  const auto at = text.find(key) + key.size();
  EXPECT_NE(LoadError(text.substr(0, at) + "1e999," + text.substr(at)).find("number overflow"), std::string::npos);
  EXPECT_NE(LoadError(text.substr(0, at) + "NaN," + text.substr(at)).find("invalid JSON"), std::string::npos);
}

TEST_F(PolicyIoTest, TruncatedFileGivesLineAndByte) {
  const std::string text = SerialisePolicy(RandomPolicy(PolicyMethod::kLatent, 4, false, 2));
  const std::string cut = text.substr(0, text.size() / 2);
  try {
    ParsePolicy(cut, "policy.json");
    FAIL();
  } catch (const InputError& e) {
    const int lines = 1 + static_cast<int>(std::count(cut.begin(), cut.end(), '\n'));
    EXPECT_EQ(e.line(), lines);
    EXPECT_NE(std::string(e.what()).find("invalid JSON at byte"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unexpected end of input"), std::string::npos) << e.what();
  }
  EXPECT_EQ(LoadError(""), "policy.json:1: empty file, expected a JSON policy");
}

TEST_F(PolicyIoTest, UnknownMethodAndFormat) {
  Json j = Valid();
  j["method"] = "hierarchical";
  EXPECT_EQ(LoadError(j.dump()),
            "policy.json: method: unknown method 'hierarchical' (expected flat, expert or latent)");
  j = Valid();
  j["format_version"] = 2;
  EXPECT_EQ(LoadError(j.dump()), "policy.json: format_version: 2 is not supported (this program reads version 1)");
  j = Valid();
  j["format"] = "ars";
  EXPECT_EQ(LoadError(j.dump()), "policy.json: format: 'ars' is not 'hrlq-policy'");
  j = Valid(PolicyMethod::kFlat);
  j["high_level"] = Valid()["high_level"];
  EXPECT_EQ(LoadError(j.dump()), "policy.json: high_level: a flat policy has no high level");
}

TEST_F(PolicyIoTest, MissingFileIsAnInputError) { EXPECT_THROW(LoadPolicy(dir_ / "absent.json"), InputError); }

TEST_F(PolicyIoTest, SavingANonFinitePolicyWritesNothing) {
  HierarchicalPolicy p = RandomPolicy(PolicyMethod::kLatent, 4, false, 3);
  Eigen::VectorXd theta = p.GetParameters();
  theta[40] = std::numeric_limits<double>::quiet_NaN();
  p.SetParameters(theta);
  const fs::path fresh = dir_ / "fresh.json";
  try {
    SavePolicy(p, fresh);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("low_level.weights.values[20]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fresh));

  // An existing file is left as it was.
  const fs::path existing = dir_ / "existing.json";
  SavePolicy(RandomPolicy(PolicyMethod::kLatent, 4, false, 4), existing);
  const std::string before = ReadFileOrThrow(existing);
  EXPECT_THROW(SavePolicy(p, existing), std::invalid_argument);
  EXPECT_EQ(ReadFileOrThrow(existing), before);
  // And no temporary files are left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(PolicyIoTest, LowLevelLoadsAloneAndTransfers) {
  const HierarchicalPolicy original = RandomPolicy(PolicyMethod::kLatent, 4, true, 5);
  Json j = Json::parse(SerialisePolicy(original));
  j.erase("high_level");  // alone: the high level is not needed
  const fs::path file = dir_ / "trained.json";
  WriteFileAtomic(file, j.dump(1));

  const TransferableLowLevel low = LoadLowLevel(file);
  EXPECT_EQ(low.spec.method, PolicyMethod::kLatent);
  EXPECT_EQ(low.spec.latent_dim, 4);
  EXPECT_EQ(low.source, file.string());
  Eigen::VectorXd a(low.level.linear.NumParameters()), b(a.size());
  low.level.linear.GetParameters(a);
  original.low_level().linear.GetParameters(b);
  EXPECT_TRUE(BitEqual(a, b));

  const HierarchicalPolicy transferred = TransferLowLevel(low);
  // A fresh (zero) high level, the trained low level, its statistics.
  EXPECT_EQ(transferred.high_level().linear.weights(), RowMatrixXd::Zero(5, 4));
  EXPECT_EQ(transferred.high_level().obs_std, Eigen::VectorXd::Ones(4));
  EXPECT_TRUE(BitEqual(transferred.normalisation().mean.tail(12), original.normalisation().mean.tail(12)));
  EXPECT_EQ(transferred.layout().FreeMask({"low_level"}).sum(), 20);
  // Same low-level behaviour under the same command.
  PolicyState s1 = original.NewState(), s2 = transferred.NewState();
  const Eigen::Vector4d command(0.5, -0.5, 0.25, 1.0);
  original.SetCommand(&s1, command);
  transferred.SetCommand(&s2, command);
  PolicyObservation o;
  o.imu << 0.01, -0.02, 0.3, -0.1;
  for (int t = 0; t < 20; ++t) ASSERT_EQ(original.Act(o, &s1).motor_angles(), transferred.Act(o, &s2).motor_angles());

  // New high-level settings are allowed; a different latent dimension is not.
  PolicySpec spec = low.spec;
  spec.max_duration_steps = 300;
  spec.high_level_bias = true;
  EXPECT_EQ(TransferLowLevel(low, spec).spec().max_duration_steps, 300);
  spec.latent_dim = 2;
  try {
    TransferLowLevel(low, spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "dimensions.command_dim");
  }
  spec = low.spec;
  spec.pmtg.residual_range = 0.2;
  try {
    TransferLowLevel(low, spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ": pmtg.residual_range: the new policy has 0.2, the transferred low level 0.15");
  }

  // A flat policy has no low level to transfer.
  const fs::path flat = dir_ / "flat.json";
  SavePolicy(RandomPolicy(PolicyMethod::kFlat, 4, false, 6), flat);
  try {
    LoadLowLevel(flat);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "method");
  }
}

TEST(PolicyIo, UnknownKeysAreRefusedAtEveryLevel) {
  // Nested objects were not checked before; a typo there is refused too, with
  // the closest known spelling.
  Json j = Valid();
  j["pmtg"]["walking_heigth"] = 0.3;
  j["pmtg"].erase("walking_height");
  EXPECT_EQ(LoadError(j.dump()), "policy.json: pmtg.walking_height: missing field");
  j = Valid();
  j["pmtg"]["frequency_hz"]["minn"] = 1;
  EXPECT_EQ(
      LoadError(j.dump()),
      "policy.json: pmtg.frequency_hz.minn: unknown field (did you mean 'min'?); known fields: default, max, min");
  j = Valid();
  j["low_level"]["normaliser"]["counts"] = 0;
  EXPECT_EQ(LoadError(j.dump()),
            "policy.json: low_level.normaliser.counts: unknown field (did you mean 'count'?); known fields: count, "
            "mean, std");
}

// frequency_coupling came after format 1's first files: a file without it
// loads as 0, and 0 is not written (such files keep their bytes); any other
// value round-trips, is range-checked, and is a PMTG setting a transfer
// must match.
TEST(PolicyIo, FrequencyCouplingIsOptionalAndWrittenOnlyWhenSet) {
  Json j = Valid();
  ASSERT_FALSE(j["pmtg"].contains("frequency_coupling"));
  EXPECT_EQ(ParsePolicy(j.dump(), "policy.json").spec().pmtg.frequency_coupling, 0.0);

  PolicySpec spec;
  spec.method = PolicyMethod::kLatent;
  spec.pmtg = PmtgOptions::PerLegDefaults();
  EXPECT_EQ(SerialisePolicy(HierarchicalPolicy(spec, "mem")).find("frequency_coupling"), std::string::npos);
  spec.pmtg.frequency_coupling = 0.75;
  const std::string text = SerialisePolicy(HierarchicalPolicy(spec, "mem"));
  EXPECT_NE(text.find("\"frequency_coupling\": 0.75"), std::string::npos);
  EXPECT_EQ(ParsePolicy(text, "policy.json").spec().pmtg.frequency_coupling, 0.75);

  j["pmtg"]["frequency_coupling"] = 2;
  EXPECT_EQ(LoadError(j.dump()), "policy.json: pmtg.frequency_coupling: 2 is not in [0, 1]");

  const TransferableLowLevel low = ParseLowLevel(text, "low.json");
  PolicySpec other = low.spec;
  other.pmtg.frequency_coupling = 0;
  try {
    TransferLowLevel(low, other);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "low.json: pmtg.frequency_coupling: the new policy has 0, the transferred low level 0.75");
  }
}

// high_level_input came later too: absent reads as the pose and the pose is
// not written; "path" round-trips for a hierarchical and a flat policy;
// anything else is named. A low level transfers under either input (it never
// sees the pose).
TEST(PolicyIo, HighLevelInputIsOptionalAndWrittenOnlyForThePathFrame) {
  Json j = Valid();
  ASSERT_FALSE(j.contains("high_level_input"));
  EXPECT_EQ(ParsePolicy(j.dump(), "policy.json").spec().high_level_input, HighLevelInput::kPose);
  for (PolicyMethod m : {PolicyMethod::kLatent, PolicyMethod::kFlat}) {
    PolicySpec spec;
    spec.method = m;
    EXPECT_EQ(SerialisePolicy(HierarchicalPolicy(spec, "mem")).find("\"high_level_input\""), std::string::npos);
    spec.high_level_input = HighLevelInput::kPathFrame;
    const std::string text = SerialisePolicy(HierarchicalPolicy(spec, "mem"));
    EXPECT_NE(text.find("\"high_level_input\": \"path\""), std::string::npos);
    EXPECT_EQ(ParsePolicy(text, "policy.json").spec().high_level_input, HighLevelInput::kPathFrame);
    if (m == PolicyMethod::kLatent) {
      PolicySpec pose = spec;
      pose.high_level_input = HighLevelInput::kPose;
      EXPECT_EQ(TransferLowLevel(ParseLowLevel(text, "low.json"), pose).spec().high_level_input, HighLevelInput::kPose);
    }
  }
  j["high_level_input"] = "world";
  EXPECT_EQ(LoadError(j.dump()), "policy.json: high_level_input: unknown input 'world' (expected pose or path)");
  j["high_level_input"] = 3;
  EXPECT_THAT(LoadError(j.dump()), ::testing::StartsWith("policy.json: high_level_input: "));
}

TEST(PolicyIo, LowLevelMirrorIsOptionalWrittenOnlyWhenSetAndComesWithTheLowLevel) {
  PolicySpec expert;
  expert.method = PolicyMethod::kExpert;
  const std::string plain = SerialisePolicy(HierarchicalPolicy(expert, "mem"));
  EXPECT_EQ(plain.find("low_level_mirror"), std::string::npos);
  EXPECT_FALSE(ParsePolicy(plain, "policy.json").spec().low_level_mirror);
  PolicySpec mirrored = expert;
  mirrored.low_level_mirror = true;
  const std::string text = SerialisePolicy(HierarchicalPolicy(mirrored, "mem"));
  EXPECT_NE(text.find("\"low_level_mirror\": true"), std::string::npos);
  EXPECT_TRUE(ParsePolicy(text, "policy.json").spec().low_level_mirror);
  // A high-level stage over a mirrored low level gets the mirror from the
  // file, without asking; one that asks cannot take an unmirrored low level.
  EXPECT_TRUE(TransferLowLevel(ParseLowLevel(text, "low.json"), expert).spec().low_level_mirror);
  try {
    TransferLowLevel(ParseLowLevel(plain, "low.json"), mirrored);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "low.json: low_level_mirror: the new policy has a mirrored low level, the transferred low level none "
                 "(it was trained without low_level_mirror)");
  }
  Json j = Valid(PolicyMethod::kLatent);
  j["low_level_mirror"] = true;
  EXPECT_EQ(LoadError(j.dump()), "policy.json: low_level_mirror: only an expert low level can be mirrored, not latent");
  j = Json::parse(text);
  j["low_level_mirror"] = "yes";
  EXPECT_THAT(LoadError(j.dump()), ::testing::StartsWith("policy.json: low_level_mirror: expected true or false"));
}

TEST(PolicyIo, TransferNamesTheFirstPmtgLeafThatDiffers) {
  PolicySpec latent;
  latent.method = PolicyMethod::kLatent;
  latent.pmtg = PmtgOptions::PerLegDefaults();
  const HierarchicalPolicy p(latent, "mem");
  const TransferableLowLevel low = ParseLowLevel(SerialisePolicy(p), "low.json");
  PolicySpec spec = low.spec;
  spec.pmtg.frequency_hz.default_value = 2;
  try {
    TransferLowLevel(low, spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "low.json: pmtg.frequency_hz.default: the new policy has 2, the transferred low level 2.5");
  }
  spec = low.spec;
  spec.pmtg.leg_phase_offsets[1] = 0.25;
  try {
    TransferLowLevel(low, spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "low.json: pmtg.leg_phase_offsets: the new policy has [0, 0.25, 0.5, 0], the transferred low level "
                 "[0, 0.5, 0.5, 0]");
  }
}

}  // namespace
}  // namespace hrlq

namespace hrlq {
namespace {

// The published TG (tg_simple, the default): its file names the generator,
// every one of its settings round-trips, a per-leg file (no "generator")
// still loads as per_leg, and a transfer across generators is refused
// naming pmtg.generator.
TEST(PolicyIo, TgSimpleRoundTripsAndPerLegFilesKeepTheirMeaning) {
  PolicySpec spec;
  spec.method = PolicyMethod::kLatent;
  spec.pmtg.walking_height_coupling = LegCoupling::kDiagonal;
  spec.pmtg.filter_order = 2;
  spec.pmtg.filter_cutoff_hz = 4.5;
  spec.pmtg.time_scale_hz.max = 2.75;
  spec.pmtg.intensity_rate_cap = 0.05;
  const std::string text = SerialisePolicy(HierarchicalPolicy(spec, "mem"));
  EXPECT_NE(text.find("\"generator\": \"tg_simple\""), std::string::npos);
  EXPECT_EQ(text.find("frequency_hz"), std::string::npos);  // per-leg fields are not written
  const PolicySpec back = ParsePolicy(text, "p.json").spec();
  EXPECT_EQ(back.pmtg.generator, TgGenerator::kTgSimple);
  EXPECT_EQ(back.pmtg.walking_height_coupling, LegCoupling::kDiagonal);
  EXPECT_EQ(back.pmtg.filter_order, 2);
  EXPECT_EQ(back.pmtg.filter_cutoff_hz, 4.5);
  EXPECT_EQ(back.pmtg.time_scale_hz.max, 2.75);
  EXPECT_EQ(back.pmtg.intensity_rate_cap, 0.05);
  EXPECT_EQ(SerialisePolicy(HierarchicalPolicy(back, "mem")), text);

  Json j = Json::parse(text);
  j["pmtg"]["integrator_coupling"] = "diagonall";
  EXPECT_THAT(LoadError(j.dump()), ::testing::StartsWith("policy.json: pmtg.integrator_coupling: unknown value"));
  j = Json::parse(text);
  j["pmtg"].erase("filter_order");
  EXPECT_EQ(LoadError(j.dump()), "policy.json: pmtg.filter_order: missing field");
  j = Json::parse(text);
  j["pmtg"]["walking_height_coupling"] = "decoupled";  // 4 + 1 + 4 + 1 = 10 parameters
  EXPECT_THAT(LoadError(j.dump()), ::testing::StartsWith("policy.json: pmtg.walking_height_coupling:"));

  // A per-leg file: no generator key, read as per_leg.
  const Json old = Valid();
  ASSERT_FALSE(old["pmtg"].contains("generator"));
  EXPECT_EQ(ParsePolicy(old.dump(), "old.json").spec().pmtg.generator, TgGenerator::kPerLeg);

  // Transfer across generators.
  const TransferableLowLevel low = ParseLowLevel(old.dump(), "low.json");
  PolicySpec other = low.spec;
  other.pmtg = PmtgOptions{};
  try {
    TransferLowLevel(low, other);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "low.json: pmtg.generator: the new policy has tg_simple, the transferred low level per_leg");
  }
}

}  // namespace
}  // namespace hrlq
