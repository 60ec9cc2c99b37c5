// Open registration of aerodynamic load models: toy models registered from outside fullorder/
// (as rom/ will register its surrogate) run a passage, and a windowed 2 m coupled passage with
// checkpoint and resume, through the same interfaces as `quasi_steady` and `cfd`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panto/cases/load_models.h"
#include "panto/cases/run.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/snapshots.h"

namespace fs = std::filesystem;

namespace panto {
namespace {

const std::string kSource = PANTO_SOURCE_DIR;
constexpr int kStrip = static_cast<int>(AeroBody::kStripSupport);
constexpr int kBracket = static_cast<int>(AeroBody::kBracket);

// The toys' keys: a constant lift on strip+support, and the windowed toy's feedback gain.
struct ToyOptions final : LoadModelOptions {
  double lift_n = 25.0;
  double gain_n_per_m_s = 0.0;
  std::unique_ptr<LoadModelOptions> Clone() const override {
    return std::make_unique<ToyOptions>(*this);
  }
  void BindKeys(KeySchema& schema) override {
    schema.Real("aero.toy.lift_n", &lift_n, "N", Range::Any(), "toy: constant lift on the strips");
    schema.Real("aero.toy.gain_n_per_m_s", &gain_n_per_m_s, "N/(m s)", Range::NonNegative(),
                "toy_windowed: lift lost per metre-second of the strips' displacement integral");
  }
};

class ConstantLift final : public AeroLoadModel {
 public:
  explicit ConstantLift(double lift_n) : lift_n_(lift_n) {}
  std::string name() const override { return "toy_constant"; }
  AeroForces Evaluate(double, double, const AeroKinematics&, const InflowState&) const override {
    AeroForces f;
    f.lift_n[kStrip] = lift_n_;
    return f;
  }

 private:
  double lift_n_;
};

// A windowed model with a state of its own: the integral s of the strips' displacement, and a
// lift L - g s on strip+support (a slow integral feedback). A resumed run reproduces the
// uninterrupted one only if s, the window count and the failure switch come back from the
// checkpoint exactly.
class IntegralLift final : public WindowedAeroLoadModel {
 public:
  IntegralLift(double lift_n, double gain) : lift_n_(lift_n), gain_(gain) {}
  std::string name() const override { return "toy_windowed"; }
  ModelStatus Start(AeroForces* f) override {
    *f = Forces(0.0);
    return ModelStatus::Success();
  }
  ModelStatus Advance(const AeroWindow& w, AeroForces* f) override {
    if (fail_after_s > 0 && w.t_end_s > fail_after_s)
      return ModelStatus::Failure("the toy was told to fail after t = " + FormatReal(fail_after_s) +
                                  " s");
    // Trapezoidal rule on the displacement, linear over the window.
    trial_ =
        accepted_ + 0.5 * (w.t_end_s - w.t_begin_s) * (w.begin.z_m[kStrip] + w.end.z_m[kStrip]);
    *f = Forces(trial_);
    return ModelStatus::Success();
  }
  void Accept() override {
    accepted_ = trial_;
    ++windows_;
  }
  std::map<std::string, double> Outputs() const override {
    return {{"lift_strip_support_n", Forces(accepted_).lift_n[kStrip]},
            {"integral_m_s", accepted_}};
  }
  std::vector<ModelCounter> Counters() const override {
    return {{"toy_windows", static_cast<double>(windows_)}};
  }
  void Save(Hdf5Writer& h5, const std::string& g) const override {
    h5.WriteScalar(g + "/integral_m_s", accepted_);
    h5.WriteScalar(g + "/windows", static_cast<double>(windows_));
  }
  void Restore(const Hdf5Reader& h5, const std::string& g) override {
    accepted_ = trial_ = h5.Scalar(g + "/integral_m_s");
    windows_ = static_cast<long>(h5.Scalar(g + "/windows"));
  }

  static inline double fail_after_s = 0;  // > 0: Advance fails past this time

 private:
  AeroForces Forces(double integral) const {
    AeroForces f;
    f.lift_n[kStrip] = lift_n_ - gain_ * integral;
    f.lift_n[kBracket] = -0.2 * lift_n_;
    return f;
  }
  double lift_n_, gain_;
  double accepted_ = 0, trial_ = 0;
  long windows_ = 0;
};

// Registered once, from here: neither fullorder nor cases knows these models.
void RegisterToys() {
  static const bool done = [] {
    LoadModelEntry constant;
    constant.name = "toy_constant";
    constant.doc = "test: a constant lift";
    constant.new_options = [] { return std::make_unique<ToyOptions>(); };
    constant.make = [](const LoadModelOptions& o, const LoadModelContext&) {
      return std::make_unique<ConstantLift>(static_cast<const ToyOptions&>(o).lift_n);
    };
    LoadModels().Add(std::move(constant));
    LoadModelEntry windowed;
    windowed.name = "toy_windowed";
    windowed.doc = "test: a lift with an integral state, coupled window by window";
    windowed.new_options = [] { return std::make_unique<ToyOptions>(); };
    windowed.make_windowed = [](const LoadModelOptions& o, const LoadModelContext&) {
      const auto& t = static_cast<const ToyOptions&>(o);
      return std::make_unique<IntegralLift>(t.lift_n, t.gain_n_per_m_s);
    };
    LoadModels().Add(std::move(windowed));
    return true;
  }();
  (void)done;
}

Case NoWind(std::vector<std::string> overrides) {
  overrides.push_back("output.figures=false");
  return LoadCase(kSource + "/data/cases/open_air_360_no_wind.yaml", overrides);
}

TEST(LoadModelRegistry, AToyRegisteredOutsideTheModelsRunsAPassage) {
  RegisterToys();
  const RunResult none = RunCase(NoWind({}), "");
  const RunResult toy = RunCase(NoWind({"run.aero_model=toy_constant", "aero.toy.lift_n=25"}), "");
  ASSERT_TRUE(toy.summary.ok()) << toy.summary.outcome.failure;
  EXPECT_EQ(toy.summary.aero_model, "toy_constant");
  EXPECT_DOUBLE_EQ(toy.summary.Signal("lift_strip_support")->stats.mean, 25.0);
  // The chain is linear in contact: a steady lift adds itself to the mean contact force, less
  // the roof spring's share (~1e-4 N).
  const double rise = toy.summary.Signal("contact_force")->stats.mean -
                      none.summary.Signal("contact_force")->stats.mean;
  std::printf("toy constant lift 25 N: mean contact force rises by %.5f N\n", rise);
  EXPECT_NEAR(rise, 25.0, 0.01);
}

TEST(LoadModelRegistry, UnknownModelsAndTheirKeysAreRefused) {
  RegisterToys();
  try {
    NoWind({"run.aero_model=toy_nonexistent"});
    ADD_FAILURE() << "an unknown model was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("toy_constant"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NoWind({"aero.toy.gain_n_per_m_s=-1"}), Error);
  LoadModelEntry twice;
  twice.name = "toy_constant";
  twice.make = [](const LoadModelOptions&, const LoadModelContext&) {
    return std::make_unique<ConstantLift>(0.0);
  };
  EXPECT_THROW(LoadModels().Add(twice), Error);
}

std::vector<std::string> WindowedToy() {
  return {"run.aero_model=toy_windowed", "aero.toy.lift_n=40",
          "aero.toy.gain_n_per_m_s=2e4", "run.distance_m=2",
          "run.stats_skip_m=0",          "output.psd_segment_s=0.004",
          "coupling.window_s=1e-4",      "coupling.checkpoint_every=50"};
}

TEST(LoadModelRegistry, AWindowedToyRunsCoupledAndResumesBitForBit) {
  RegisterToys();
  const fs::path root = fs::temp_directory_path() / "panto_toy_windowed";
  fs::remove_all(root);
  const std::string whole = (root / "whole").string(), cut = (root / "cut").string();
  const Case c = NoWind(WindowedToy());
  const RunResult a = RunCase(c, whole);
  ASSERT_TRUE(a.summary.ok()) << a.summary.outcome.failure;
  ASSERT_TRUE(a.summary.windowed);
  const WindowedPassageSummary& wa = a.summary.windowed->run;
  EXPECT_EQ(wa.coupling.windows, 200);
  EXPECT_EQ(wa.coupling.windows_at_cap, 0);
  EXPECT_FALSE(fs::exists(whole + "/checkpoint.h5")) << "a finished run keeps no checkpoint";
  // The feedback acts: the lift falls from its start as the strips' displacement integrates.
  const SnapshotSet sa = ReadSnapshots(whole + "/snapshots.h5");
  ASSERT_EQ(sa.size(), 200u);
  EXPECT_NE(sa.outputs.at("integral_m_s").back(), 0.0);

  // The same run stopped by a failure of the model after 0.013 s (window 130): it ends there,
  // keeps its checkpoint of window 100 and says so; resumed, it gives the uninterrupted series.
  IntegralLift::fail_after_s = 0.013;
  const RunResult failed = RunCase(c, cut);
  IntegralLift::fail_after_s = 0;
  ASSERT_FALSE(failed.summary.ok());
  std::printf("failed toy run: %s\n", failed.summary.outcome.failure.c_str());
  EXPECT_NE(failed.summary.outcome.failure.find("told to fail"), std::string::npos);
  ASSERT_TRUE(fs::exists(cut + "/checkpoint.h5"));
  const RunResult resumed = RunCase(c, cut, false, /*resume=*/true);
  ASSERT_TRUE(resumed.summary.ok()) << resumed.summary.outcome.failure;
  const WindowedPassageSummary& wb = resumed.summary.windowed->run;
  EXPECT_TRUE(wb.resumed);
  EXPECT_NEAR(wb.resumed_from_s, 0.01, 1e-12);
  const Table ta = ReadCsv(whole + "/timeseries.csv"), tb = ReadCsv(cut + "/timeseries.csv");
  ASSERT_EQ(ta.names, tb.names);
  for (size_t k = 0; k < ta.columns.size(); ++k)
    EXPECT_EQ(ta.columns[k], tb.columns[k]) << ta.names[k];
  const SnapshotSet sb = ReadSnapshots(cut + "/snapshots.h5");
  EXPECT_EQ(sa.time_s, sb.time_s);
  for (const auto& [name, v] : sa.outputs) EXPECT_EQ(v, sb.outputs.at(name)) << name;
  for (const auto& [name, v] : sa.inputs) EXPECT_EQ(v, sb.inputs.at(name)) << name;
  // The counters are the whole run's, the resumed part and the part before it.
  EXPECT_EQ(wb.coupling.windows, wa.coupling.windows);
  EXPECT_EQ(wb.coupling.iterations, wa.coupling.iterations);
  EXPECT_EQ(wb.passage.integrator.steps, wa.passage.integrator.steps);
  ASSERT_EQ(wb.model.size(), 1u);
  EXPECT_EQ(wb.model[0].value, 200.0);  // the toy's own window count came back
  std::printf(
      "windowed toy: %ld windows, %.2f iterations per window; resumed from t = %.4f s: "
      "series and counters identical\n",
      wb.coupling.windows, wb.coupling.mean_iterations(), wb.resumed_from_s);
  fs::remove_all(root);
}

}  // namespace
}  // namespace panto
