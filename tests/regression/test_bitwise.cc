// The example cases' statistics against their bitwise answers (tests/regression/bitwise/, from
// make_bitwise.py): what a change that must change no numbers (a refactoring) is held to.
//
// Built twice: with PANTO_EXACT=1 (label `bitwise`, `ctest -L bitwise`) every value must equal
// its answer bit for bit; in the default suite to 1e-12 relative, since another CPU's libm may
// round a last bit of exp or sin differently and that must not fail CI, while any change of the
// physics or of the order of operations moves the statistics far more.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "json_path.h"
#include "panto/cases/run.h"
#include "panto/cases/summary_json.h"

namespace fs = std::filesystem;

namespace panto {
namespace {

const std::string kSource = PANTO_SOURCE_DIR;
constexpr double kRelativeTolerance = 1e-12;  // the default suite's, see above

using testing::At;

class Bitwise : public ::testing::TestWithParam<std::string> {};

TEST_P(Bitwise, StatisticsEqualTheAnswers) {
  const std::string name = GetParam();
  std::ifstream in(kSource + "/tests/regression/bitwise/" + name + ".json");
  const nlohmann::json answers = nlohmann::json::parse(in);
  const RunResult r = RunCase(LoadCase(kSource + "/data/cases/" + name + ".yaml", {}), "");
  ASSERT_TRUE(r.summary.ok()) << r.summary.outcome.failure;
  const nlohmann::json summary = ToJson(r.summary);
  int identical = 0, total = 0;
  for (const auto& [key, want_json] : answers["values"].items()) {
    const double want = want_json.get<double>(), got = At(summary, key).get<double>();
    ++total;
    identical += got == want;
#if PANTO_EXACT
    EXPECT_EQ(got, want) << name << ": " << key;
#else
    EXPECT_NEAR(got, want, kRelativeTolerance * std::fabs(want)) << name << ": " << key;
#endif
  }
  std::printf("%s: %d of %d values bit for bit\n", name.c_str(), identical, total);
}

std::vector<std::string> CasesWithBitwiseAnswers() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSource + "/tests/regression/bitwise"))
    names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Cases, Bitwise, ::testing::ValuesIn(CasesWithBitwiseAnswers()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace panto
