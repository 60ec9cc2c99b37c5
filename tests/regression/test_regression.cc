// The example cases' key numbers against reviewed answer files (STYLE.md habit 9).
//
// tests/regression/answers/<case>.json holds, per case, the summary.json values that matter
// with their tolerances: floats with an absolute tolerance, integrator step counts with a
// relative one (they move with compiler and library versions; the physics must not).
// A changed answer is its own commit saying why the physics changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "json_path.h"
#include "panto/cases/run.h"
#include "panto/cases/summary_json.h"
#include "panto/flow/flow_case.h"

namespace fs = std::filesystem;

namespace panto {
namespace {

const std::string kSource = PANTO_SOURCE_DIR;

using testing::At;

class Regression : public ::testing::TestWithParam<std::string> {};

TEST_P(Regression, KeyNumbersMatchTheAnswerFile) {
  const std::string name = GetParam();
  std::ifstream in(kSource + "/tests/regression/answers/" + name + ".json");
  ASSERT_TRUE(in) << "no answer file for " << name;
  const nlohmann::json answers = nlohmann::json::parse(in);
  const RunResult r = RunCase(LoadCase(kSource + "/data/cases/" + name + ".yaml", {}), "");
  ASSERT_TRUE(r.summary.ok()) << r.summary.outcome.failure;
  const nlohmann::json summary = ToJson(r.summary);  // what summary.json says
  for (const auto& [key, a] : answers["values"].items()) {
    const double got = At(summary, key).get<double>();
    const double want = a.at("value").get<double>();
    const double tol = a.contains("abs_tol") ? a["abs_tol"].get<double>()
                                             : a.at("rel_tol").get<double>() * std::fabs(want);
    EXPECT_NEAR(got, want, tol) << name << ": " << key;
  }
  for (const auto& [key, want] : answers["exact"].items())
    EXPECT_EQ(At(summary, key), want) << name << ": " << key;
}

std::vector<std::string> CasesWithAnswers() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSource + "/tests/regression/answers"))
    names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Cases, Regression, ::testing::ValuesIn(CasesWithAnswers()),
                         [](const auto& param_info) { return param_info.param; });

// Flow cases (panto flow) are checked against their published benchmark instead, by the
// long-labelled tests of tests/flow/test_flow_benchmarks.cc; coupled full-order cases
// (aero_model: cfd, an hour each) by tests/coupling/ and `panto verify` on short versions.
TEST(Regression, EveryExampleCaseHasAnAnswerFile) {
  for (const auto& e : fs::directory_iterator(kSource + "/data/cases")) {
    if (flow::IsFlowCaseFile(e.path().string())) continue;
    if (LoadCase(e.path().string(), {}).options.windowed()) continue;
    EXPECT_TRUE(
        fs::exists(kSource + "/tests/regression/answers/" + e.path().stem().string() + ".json"))
        << e.path();
  }
}

}  // namespace
}  // namespace panto
