// KeySchema: declaration, assignment, range checks and the messages a user sees.
#include <gtest/gtest.h>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto {
namespace {

struct Fixture {
  double speed = 100.0;
  int count = 3;
  bool flag = true;
  std::vector<double> masses = {1.0, 2.0};
  enum class Mode { kA, kB } mode = Mode::kA;
  KeySchema schema;
  Fixture() {
    schema.Section("run", "doc");
    schema.Real("run.speed_mps", &speed, "m/s", Range::Positive(), "speed");
    schema.Integer("run.count", &count, Range::AtLeast(1), "count");
    schema.Bool("run.flag", &flag, "flag");
    schema.RealList("run.masses_kg", &masses, "kg", Range::Positive(), "masses");
    schema.Choice("run.mode", &mode, {{Mode::kA, "alpha"}, {Mode::kB, "beta"}}, "mode");
  }
  // The message of the panto::Error thrown by assigning `text` to `key`.
  std::string ErrorOf(const std::string& key, const std::string& text) {
    try {
      schema.Assign(key, YAML::Load(text), ValueOrigin{"case.yaml", ""});
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST(Range, DescribesAndContains) {
  EXPECT_EQ(Range::Positive().Describe(), "> 0");
  EXPECT_EQ(Range::NonNegative().Describe(), ">= 0");
  EXPECT_EQ(Range::Closed(0, 1).Describe(), "in [0, 1]");
  EXPECT_EQ(Range::ClosedOpen(0, 1).Describe(), "in [0, 1)");
  EXPECT_FALSE(Range::Positive().Contains(0.0));
  EXPECT_TRUE(Range::NonNegative().Contains(0.0));
  EXPECT_FALSE(Range::ClosedOpen(0, 1).Contains(1.0));
  EXPECT_FALSE(Range::Any().Contains(std::nan("")));
}

TEST(KeySchema, AssignsValidValues) {
  Fixture f;
  const ValueOrigin origin{"case.yaml", ""};
  f.schema.Assign("run.speed_mps", YAML::Load("116.7"), origin);
  f.schema.Assign("run.count", YAML::Load("5"), origin);
  f.schema.Assign("run.flag", YAML::Load("false"), origin);
  f.schema.Assign("run.masses_kg", YAML::Load("[3, 4, 5]"), origin);
  f.schema.Assign("run.mode", YAML::Load("beta"), origin);
  EXPECT_DOUBLE_EQ(f.speed, 116.7);
  EXPECT_EQ(f.count, 5);
  EXPECT_FALSE(f.flag);
  EXPECT_EQ(f.masses, (std::vector<double>{3, 4, 5}));
  EXPECT_EQ(f.mode, Fixture::Mode::kB);
}

TEST(KeySchema, DefaultsComeFromTheBoundField) {
  Fixture f;
  EXPECT_EQ(f.schema.Keys()[0].default_text, "100");
  EXPECT_EQ(f.schema.Keys()[3].default_text, "[1, 2]");
  EXPECT_EQ(f.schema.Keys()[4].default_text, "alpha");
}

TEST(KeySchema, RefusesOutOfRangeWithKeyValueAndLimit) {
  Fixture f;
  EXPECT_EQ(f.ErrorOf("run.speed_mps", "-3"), "case.yaml: run.speed_mps = -3: must be > 0");
  EXPECT_EQ(f.ErrorOf("run.masses_kg", "[1, -6]"), "case.yaml: run.masses_kg[1] = -6: must be > 0");
  EXPECT_EQ(f.ErrorOf("run.count", "0"), "case.yaml: run.count = 0: must be >= 1");
}

TEST(KeySchema, RefusesWrongTypes) {
  Fixture f;
  EXPECT_EQ(f.ErrorOf("run.speed_mps", "fast"),
            "case.yaml: run.speed_mps = 'fast': expected a number");
  EXPECT_EQ(f.ErrorOf("run.count", "2.5"), "case.yaml: run.count = 2.5: expected a whole number");
  EXPECT_EQ(f.ErrorOf("run.flag", "maybe"),
            "case.yaml: run.flag = 'maybe': expected true or false");
  EXPECT_EQ(f.ErrorOf("run.masses_kg", "3"),
            "case.yaml: run.masses_kg = 3: expected a list such as [1.0, 2.0]");
  EXPECT_EQ(f.ErrorOf("run.masses_kg", "[]"), "case.yaml: run.masses_kg = []: must not be empty");
  EXPECT_EQ(f.ErrorOf("run.mode", "betta"),
            "case.yaml: run.mode = 'betta': must be one of alpha, beta (did you mean 'beta'?)");
  EXPECT_EQ(f.ErrorOf("run.speed_mps", "~"), "case.yaml: run.speed_mps has no value");
}

TEST(KeySchema, UnknownKeySuggestsTheNearest) {
  Fixture f;
  EXPECT_EQ(f.ErrorOf("run.sped_mps", "1"),
            "case.yaml: unknown key 'run.sped_mps' (did you mean 'run.speed_mps'?)");
  // The right name in the wrong section is a near miss too.
  EXPECT_EQ(f.ErrorOf("run.masses", "[1]"),
            "case.yaml: unknown key 'run.masses' (did you mean 'run.masses_kg'?)");
  EXPECT_EQ(f.ErrorOf("run.zzzzzzzzzzzz", "1"),
            "case.yaml: unknown key 'run.zzzzzzzzzzzz' (see `panto keys` for the valid keys)");
}

TEST(KeySchema, AssignsOneElementOfAListKeepingTheOthers) {
  Fixture f;
  f.schema.Assign("run.masses_kg[1]", YAML::Load("5.5"), ValueOrigin{"--set", ""});
  EXPECT_EQ(f.masses, (std::vector<double>{1.0, 5.5}));
  long element = -1;
  const KeyInfo* info = f.schema.Lookup("run.masses_kg[1]", &element);
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->name, "run.masses_kg");
  EXPECT_EQ(element, 1);
  EXPECT_EQ(f.schema.Lookup("run.speed_mps[0]"), nullptr);
  EXPECT_EQ(f.schema.Current("run.masses_kg"), "[1, 5.5]");
  EXPECT_EQ(f.ErrorOf("run.masses_kg[2]", "1"),
            "case.yaml: run.masses_kg[2]: the list has 2 elements (indices from 0)");
  EXPECT_EQ(f.ErrorOf("run.masses_kg[0]", "-1"), "case.yaml: run.masses_kg[0] = -1: must be > 0");
  EXPECT_EQ(f.ErrorOf("run.speed_mps[0]", "1"),
            "case.yaml: run.speed_mps[0]: run.speed_mps is a real key, not a list of reals (only "
            "those take an element index)");
}

TEST(KeySchema, EditDistance) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("same", "same"), 0);
}

TEST(KeySchema, MarkdownListsEveryKey) {
  Fixture f;
  const std::string md = f.schema.Markdown();
  for (const auto& k : f.schema.Keys())
    EXPECT_NE(md.find("`" + k.name + "`"), std::string::npos) << k.name;
}

}  // namespace
}  // namespace panto
