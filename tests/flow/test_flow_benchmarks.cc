// The flow solver against a published benchmark: Schäfer and Turek's cylinder 2D-2 (laminar
// vortex shedding at Re = 100), run as data/cases/flow_cylinder_2d2.yaml over 80 convective
// times. Several minutes: CTest label `long`, outside the default suite
// (`ctest --test-dir build -L long`).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "panto/flow/flow_case.h"

namespace panto::flow {
namespace {

// The benchmark's accepted intervals (Schäfer, Turek et al. 1996, table 4), widened by 2 % for
// the compressibility of a run at M = 0.1 (the allowance).
struct Interval {
  double lo, hi;
  double wide_lo() const { return lo * 0.98; }
  double wide_hi() const { return hi * 1.02; }
};
constexpr Interval kCdMax{3.22, 3.24}, kClMax{0.99, 1.01}, kStrouhal{0.295, 0.305};

TEST(FlowBenchmark, SchaeferTurekCylinder2D2) {
  const FlowCase c = LoadFlowCase(PANTO_SOURCE_DIR "/data/cases/flow_cylinder_2d2.yaml",
                                  {"flow.output.fields_every_s=0"});
  const auto dir = std::filesystem::temp_directory_path() / "panto_cylinder_2d2";
  const FlowRunResult r = RunFlowCase(c, dir.string(), false);
  ASSERT_TRUE(r.ok) << r.summary.dump();
  const auto& f = r.summary["forces"]["cylinder"];
  const double cd = f["cd"]["max"], cl = f["cl"]["max"], st = f["strouhal"];
  auto check = [](const char* name, double value, const Interval& i) {
    std::printf("%-8s %.4f  benchmark [%.3f, %.3f], widened [%.4f, %.4f]: %s\n", name, value, i.lo,
                i.hi, i.wide_lo(), i.wide_hi(),
                value >= i.wide_lo() && value <= i.wide_hi() ? "pass" : "FAIL");
    EXPECT_GE(value, i.wide_lo()) << name;
    EXPECT_LE(value, i.wide_hi()) << name;
  };
  std::printf("cylinder 2D-2: %d cells, %d steps, %.1f s wall\n",
              r.summary["mesh"]["cells"].get<int>(), r.summary["steps"].get<int>(),
              r.summary["wall_time_s"].get<double>());
  check("cd_max", cd, kCdMax);
  check("cl_max", cl, kClMax);
  check("St", st, kStrouhal);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace panto::flow
