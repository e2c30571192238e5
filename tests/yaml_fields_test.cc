// The strict field reader (io/yaml_fields.h) on its own: every rule it
// enforces, each with the one-line error it gives (file, line, field).
#include "io/yaml_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/sim_config.h"

namespace hrlq {
namespace {
using ::testing::HasSubstr;

struct Options {
  double kd = 0.5;
  int iterations = 3;
  int64_t steps = 0;
  uint64_t seed = 1;
  bool fast = false;
  std::string name = "x";
  std::vector<double> gains;
  std::vector<int> sizes;
  struct {
    double rate = 1;
  } inner;
};

void Visit(YamlFields& f, Options* o) {
  f.Field("kd", &o->kd);
  f.Field("iterations", &o->iterations);
  f.Field("steps", &o->steps);
  f.Field("seed", &o->seed);
  f.Field("fast", &o->fast);
  f.Field("name", &o->name);
  f.Field("gains", &o->gains);
  f.Field("sizes", &o->sizes);
  f.Section("inner", [&](YamlFields& s) { s.Field("rate", &o->inner.rate); });
}

Options Read(const std::string& text) {
  const YAML::Node n = LoadYamlString(text, "opts.yaml");
  Options o;
  YamlFields f(n, "opts.yaml", "");
  Visit(f, &o);
  f.Finish();
  return o;
}

// The error reading `text` must raise, as its one line.
std::string ErrorOf(const std::string& text) {
  try {
    Read(text);
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(YamlFields, ReadsEveryKindOfField) {
  const Options o = Read(
      "kd: 0.02\niterations: 7\nsteps: -5\nseed: 18446744073709551615\nfast: true\nname: run 1\n"
      "gains: [1, 2.5]\nsizes: 4\ninner: {rate: +3e-2}\n");
  EXPECT_EQ(o.kd, 0.02);
  EXPECT_EQ(o.iterations, 7);
  EXPECT_EQ(o.steps, -5);
  EXPECT_EQ(o.seed, UINT64_MAX);
  EXPECT_TRUE(o.fast);
  EXPECT_EQ(o.name, "run 1");
  EXPECT_EQ(o.gains, (std::vector<double>{1, 2.5}));
  EXPECT_EQ(o.sizes, (std::vector<int>{4}));  // one value stands for a list of one
  EXPECT_EQ(o.inner.rate, 0.03);
}

TEST(YamlFields, AbsentFieldsKeepTheirDefaults) {
  const Options o = Read("{}\n");
  EXPECT_EQ(o.kd, 0.5);
  EXPECT_EQ(o.name, "x");
}

TEST(YamlFields, QuotedNumbersAreStringsAndRefused) {
  EXPECT_EQ(ErrorOf("iterations: 2\nkd: \"0.02\"\n"), "opts.yaml:2: kd: expected a number, got the string \"0.02\"");
  EXPECT_EQ(ErrorOf("kd: '0.02'\n"), "opts.yaml:1: kd: expected a number, got the string \"0.02\"");
  EXPECT_EQ(ErrorOf("kd: !!str 0.02\n"), "opts.yaml:1: kd: expected a number, got the string \"0.02\"");
  EXPECT_EQ(ErrorOf("iterations: \"7\"\n"), "opts.yaml:1: iterations: expected an integer, got the string \"7\"");
  EXPECT_EQ(ErrorOf("seed: \"1\"\n"), "opts.yaml:1: seed: expected a non-negative integer, got the string \"1\"");
  EXPECT_EQ(ErrorOf("fast: \"true\"\n"), "opts.yaml:1: fast: expected true or false, got the string \"true\"");
  EXPECT_EQ(ErrorOf("gains: [1, \"2\"]\n"), "opts.yaml:1: gains[1]: expected a number, got the string \"2\"");
  EXPECT_EQ(ErrorOf("sizes: [1, \"2\"]\n"), "opts.yaml:1: sizes[1]: expected an integer, got the string \"2\"");
  EXPECT_EQ(ErrorOf("inner:\n  rate: \"1\"\n"), "opts.yaml:2: inner.rate: expected a number, got the string \"1\"");
  // An explicit numeric tag is a number; a quoted name stays a name.
  EXPECT_EQ(Read("kd: !!float 0.25\n").kd, 0.25);
  EXPECT_EQ(Read("name: \"0.02\"\n").name, "0.02");
}

TEST(YamlFields, QuotedNumbersInASimulationConfig) {
  try {
    SimOptionsFromYaml(LoadYamlString("motor:\n  kp: 1.2\n  kd: \"0.02\"\n", "sim.yaml"), "sim.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sim.yaml:3: motor.kd: expected a number, got the string \"0.02\"");
  }
}

TEST(YamlFields, NumbersMustBeFiniteAndInRange) {
  for (const char* v : {".nan", ".inf", "-.Inf", "nan", "infinity"})
    EXPECT_THAT(ErrorOf(std::string("kd: ") + v + "\n"), HasSubstr("kd: must be a finite number, got '"));
  EXPECT_THAT(ErrorOf("kd: 1e999\n"), HasSubstr("kd: '1e999' is out of the range of a double"));
  EXPECT_EQ(ErrorOf("kd: wide\n"), "opts.yaml:1: kd: expected a number, got 'wide'");
  EXPECT_EQ(ErrorOf("kd: [1]\n"), "opts.yaml:1: kd: expected a number, got a list");
  EXPECT_EQ(ErrorOf("kd:\n"), "opts.yaml:1: kd: expected a number, got no value");
  EXPECT_EQ(ErrorOf("iterations: 2.5\n"), "opts.yaml:1: iterations: expected an integer, got '2.5'");
  EXPECT_EQ(ErrorOf("seed: -1\n"), "opts.yaml:1: seed: expected a non-negative integer, got '-1'");
  EXPECT_EQ(ErrorOf("fast: maybe\n"), "opts.yaml:1: fast: expected true or false, got 'maybe'");
  EXPECT_EQ(ErrorOf("name: [a]\n"), "opts.yaml:1: name: expected text, got a list");
}

TEST(YamlFields, UnknownFieldsNameTheClosestSpelling) {
  EXPECT_THAT(ErrorOf("kd: 1\niteratons: 2\n"),
              HasSubstr("opts.yaml:2: iteratons: unknown field (did you mean 'iterations'?); known fields: kd, "));
  EXPECT_THAT(ErrorOf("inner: {rat: 1}\n"), HasSubstr("opts.yaml:1: inner.rat: unknown field (did you mean 'rate'?)"));
  // Nothing close: no suggestion, the list.
  EXPECT_THAT(ErrorOf("colour: red\n"), HasSubstr("opts.yaml:1: colour: unknown field; known fields: kd, iterations"));
}

TEST(YamlFields, AFieldReadOnlyWhenPresentIsStillSuggested) {
  // A visitor that reads `kd` twice and `fast` only when it is there (as
  // optional fields written only away from their default are read).
  auto error_of = [](const std::string& text) -> std::string {
    const YAML::Node n = LoadYamlString(text, "opts.yaml");
    Options o;
    YamlFields f(n, "opts.yaml", "");
    f.Field("kd", &o.kd);
    f.Field("kd", &o.kd);
    if (f.Has("fast")) f.Field("fast", &o.fast);
    try {
      f.Finish();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("kd: 1\nfsat: true\n"),
            "opts.yaml:2: fsat: unknown field (did you mean 'fast'?); known fields: kd, fast");
  EXPECT_EQ(error_of("kd: 1\nfast: true\n"), "");
}

TEST(YamlFields, RepeatedKeysAreRefusedAnywhereInTheFile) {
  EXPECT_EQ(ErrorOf("kd: 1\niterations: 2\nkd: 3\n"), "opts.yaml:3: kd: repeated field (first on line 1)");
  EXPECT_EQ(ErrorOf("inner:\n  rate: 1\n  rate: 2\n"), "opts.yaml:3: inner.rate: repeated field (first on line 2)");
  // Also inside lists and in mappings no visitor reads.
  try {
    LoadYamlString("a:\n  - {b: 1, b: 2}\n", "any.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "any.yaml:2: a[0].b: repeated field (first on line 2)");
  }
}

TEST(YamlFields, KeysChecksUnknownThenRequiredBeforeValues) {
  auto keys = [](const std::string& text) {
    const YAML::Node n = LoadYamlString(text, "k.yaml");
    YamlFields f(n, "k.yaml", "");
    f.Keys({"width_m", "start"}, {"name"});
  };
  try {
    keys("widht_m: x\nstart: 1\n");  // the typo first, not the missing width_m or the bad value
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("k.yaml:1: widht_m: unknown field (did you mean 'width_m'?)"));
  }
  try {
    keys("name: a\nstart: 1\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "k.yaml:1: width_m: missing required field");
  }
  EXPECT_NO_THROW(keys("width_m: 1\nstart: 2\n"));
}

TEST(YamlFields, SectionsMustBeMappings) {
  EXPECT_EQ(ErrorOf("inner: 3\n"), "opts.yaml:1: inner: expected a mapping of fields, got '3'");
  EXPECT_EQ(ErrorOf("inner:\n"), "opts.yaml:1: inner: expected a mapping of fields, got no value");
  try {
    Options o;
    YamlFields f(LoadYamlString("[1, 2]\n", "list.yaml"), "list.yaml", "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "list.yaml:1: (top level): expected a mapping of fields, got a list");
  }
}

TEST(YamlFields, WritingThenReadingGivesTheSameFields) {
  Options o;
  o.kd = 0.1 + 0.2;  // not a short decimal
  o.iterations = -4;
  o.seed = UINT64_MAX;
  o.fast = true;
  o.name = "0.5";  // a name that looks like a number stays a name
  o.gains = {1e-300, -2};
  o.inner.rate = 7;
  YAML::Node out(YAML::NodeType::Map);
  YamlFields w(&out);
  Visit(w, &o);
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << out;
  const Options r = Read(e.c_str());
  EXPECT_EQ(r.kd, o.kd);
  EXPECT_EQ(r.iterations, o.iterations);
  EXPECT_EQ(r.seed, o.seed);
  EXPECT_EQ(r.fast, o.fast);
  EXPECT_EQ(r.name, o.name);
  EXPECT_EQ(r.gains, o.gains);
  EXPECT_EQ(r.inner.rate, o.inner.rate);
}

TEST(YamlFields, UnknownFieldMessageSuggestsOnlyCloseSpellings) {
  EXPECT_EQ(UnknownFieldMessage("stpe_size", {"step_size", "noise_std"}),
            "unknown field (did you mean 'step_size'?); known fields: step_size, noise_std");
  EXPECT_EQ(UnknownFieldMessage("zzz", {"step_size"}), "unknown field; known fields: step_size");
}

}  // namespace
}  // namespace hrlq
