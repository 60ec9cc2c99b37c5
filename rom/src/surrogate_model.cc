// The surrogate as a load model with a state (run.aero_model: rom), its prediction along a
// recorded input history, and its registration.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "panto/core/error.h"
#include "panto/core/keys.h"
#include "panto/rom/surrogate.h"
#include "surrogate_names.h"

namespace fs = std::filesystem;

namespace panto::rom {

namespace {

using Complex = std::complex<double>;
using namespace detail;

// Both bodies' shedding of a point at `air_m` metres of air: each mode's cosine and sine taken
// once for the two (this runs in the integrator's right-hand side).
void ShedAt(const SpeedPoint& p, double air_m, double shed[kSurrogateBodies]) {
  for (int body = 0; body < kSurrogateBodies; ++body) shed[body] = 0.0;
  for (Eigen::Index k = 0; k < p.shedding_omega.size(); ++k) {
    const double c = std::cos(p.shedding_omega(k) * air_m),
                 s = std::sin(p.shedding_omega(k) * air_m);
    for (int body = 0; body < kSurrogateBodies; ++body) {
      const Complex amp = p.shedding_amplitude_m2(body, k);
      shed[body] += 2.0 * (amp.real() * c - amp.imag() * s);
    }
  }
}

}  // namespace

std::shared_ptr<const SurrogateLoadModel::Realisation> SurrogateLoadModel::Realise(
    const Surrogate& s) {
  // Each point's slow band its own realisation (independent phases: the interpolation's
  // square-root weights then interpolate its variance, as for the shedding).
  auto slow = std::make_shared<Realisation>();
  for (size_t i = 0; i < s.points.size(); ++i)
    slow->emplace_back(s.points[i].slow, s.slow_cut_per_m,
                       s.slow_seed + 7919u * static_cast<unsigned>(i + 1));
  return slow;
}

SurrogateLoadModel::SurrogateLoadModel(Surrogate surrogate)
    : SurrogateLoadModel(surrogate, Realise(surrogate)) {}

SurrogateLoadModel::SurrogateLoadModel(Surrogate surrogate, std::shared_ptr<const Realisation> slow)
    : surrogate_(std::move(surrogate)), slow_(std::move(slow)) {
  PANTO_ASSERT(!surrogate_.points.empty() && slow_ && slow_->size() == surrogate_.points.size());
}

void SurrogateLoadModel::Bracket(double u, int* lower, double* weight) const {
  const auto& p = surrogate_.points;
  const int n = static_cast<int>(p.size());
  if (u <= p.front().air_speed_mps) {
    below_mps_ = std::max(below_mps_, p.front().air_speed_mps - u);
    *lower = 0;
    *weight = 0.0;
    return;
  }
  if (u >= p.back().air_speed_mps) {
    above_mps_ = std::max(above_mps_, u - p.back().air_speed_mps);
    *lower = n - 1;
    *weight = 0.0;
    return;
  }
  int i = 0;
  while (i + 2 < n && p[static_cast<size_t>(i + 1)].air_speed_mps <= u) ++i;
  *lower = i;
  *weight = (u - p[static_cast<size_t>(i)].air_speed_mps) /
            (p[static_cast<size_t>(i + 1)].air_speed_mps - p[static_cast<size_t>(i)].air_speed_mps);
}

AeroForces SurrogateLoadModel::Forces(const AeroKinematics& k, const InflowState& inflow,
                                      const double* lag_states, double air_m) const {
  AeroForces f;
  const double u = inflow.u_rel_mps;
  if (u < kSlowestAirMps) return f;
  int i = 0;
  double w = 0;
  Bracket(u, &i, &w);
  const SpeedPoint& a = surrogate_.points[static_cast<size_t>(i)];
  const SpeedPoint& b = surrogate_.points[static_cast<size_t>(w > 0 ? i + 1 : i)];
  const double q = inflow.DynamicPressure();
  const int lags = surrogate_.lags();
  double angle[kSurrogateInputs];
  for (int in = 0; in < kSurrogateInputs; ++in)
    angle[in] = k.w_mps[static_cast<int>(kBodies[in])] / u;
  const double gap =
      apply_gap_ ? (k.z_m[static_cast<int>(kBodies[0])] - k.z_m[static_cast<int>(kBodies[1])]) /
                       surrogate_.reference_length_m
                 : 0.0;
  const double wa = std::sqrt(1.0 - w), wb = std::sqrt(w);
  double shed_a[kSurrogateBodies] = {}, shed_b[kSurrogateBodies] = {};
  if (lag_states) {
    ShedAt(a, air_m, shed_a);
    (*slow_)[static_cast<size_t>(i)].AddAt(air_m, shed_a);
    if (w > 0) {
      ShedAt(b, air_m, shed_b);
      (*slow_)[static_cast<size_t>(i + 1)].AddAt(air_m, shed_b);
    }
  }
  for (int body = 0; body < kSurrogateBodies; ++body) {
    auto linear = [&](const SpeedPoint& p) {
      double c = p.mean_m2(body) + p.gap_m2(body) * gap;
      for (int in = 0; in < kSurrogateInputs; ++in) {
        c += p.direct_m2(body, in) * angle[in];
        for (int j = 0; j < lags; ++j) {
          const double x = lag_states ? lag_states[in * lags + j] : angle[in];
          c += p.lag_m2(body, in * lags + j) * x;
        }
      }
      return c;
    };
    double c = (1.0 - w) * linear(a) + (w > 0 ? w * linear(b) : 0.0);
    if (lag_states) {
      c += wa * shed_a[body];
      if (w > 0) c += wb * shed_b[body];
    }
    f[kBodies[body]] = q * c;
  }
  return f;
}

AeroForces SurrogateLoadModel::Evaluate(double, double, const AeroKinematics& k,
                                        const InflowState& inflow) const {
  return Forces(k, inflow, nullptr, 0.0);
}

void SurrogateLoadModel::StartState(const InflowState&, double* state) const {
  std::fill(state, state + state_size(), 0.0);
}

AeroForces SurrogateLoadModel::EvaluateWithState(double, double, const AeroKinematics& k,
                                                 const InflowState& inflow, const double* state,
                                                 double* rate) const {
  const int lags = surrogate_.lags();
  const double u = inflow.u_rel_mps;
  const double per_s = u / surrogate_.reference_length_m;  // metres of air per second / L
  for (int in = 0; in < kSurrogateInputs; ++in) {
    const double angle = u >= kSlowestAirMps ? k.w_mps[static_cast<int>(kBodies[in])] / u : 0.0;
    for (int j = 0; j < lags; ++j)
      rate[in * lags + j] = per_s * surrogate_.lag_rates(j) * (angle - state[in * lags + j]);
  }
  rate[kSurrogateInputs * lags] = per_s;
  return Forces(k, inflow, state, state[kSurrogateInputs * lags]);
}

std::vector<std::string> SurrogateLoadModel::Warnings() const {
  std::vector<std::string> w;
  auto out = [&](double by, const char* side, double edge) {
    if (by > 0)
      w.push_back("rom: the air speed went " + FormatReal(by) + " m/s " + side +
                  " the surrogate's trained range (" + FormatReal(surrogate_.min_speed_mps()) +
                  "-" + FormatReal(surrogate_.max_speed_mps()) + " m/s); the coefficients of " +
                  FormatReal(edge) + " m/s were used there");
  };
  out(below_mps_, "below", surrogate_.min_speed_mps());
  out(above_mps_, "above", surrogate_.max_speed_mps());
  return w;
}

std::array<std::vector<double>, kSurrogateBodies> PredictLifts(const Surrogate& surrogate,
                                                               const SnapshotSet& in) {
  for (const char* need : kRequiredInputs)
    PANTO_CHECK(in.inputs.count(need), "rom: the record has no input '", need, "'");
  SurrogateLoadModel model(surrogate);
  model.ApplyGap(true);  // the record's own motion, the forced runs' kind (from their start)
  const int lags = surrogate.lags();
  std::vector<double> state(static_cast<size_t>(model.state_size()), 0.0);
  std::array<std::vector<double>, kSurrogateBodies> lifts;
  const auto& u = in.inputs.at("u_rel_mps");
  const auto& rho = in.inputs.at("rho_kgm3");
  const std::vector<double>* w[kSurrogateInputs] = {&in.inputs.at(kVelocityNames[0]),
                                                    &in.inputs.at(kVelocityNames[1])};
  const std::vector<double>* z[kSurrogateInputs] = {&in.inputs.at(kPositionNames[0]),
                                                    &in.inputs.at(kPositionNames[1])};
  auto kinematics = [&](size_t i) {
    AeroKinematics k;
    for (int b = 0; b < kSurrogateInputs; ++b) {
      k.w_mps[static_cast<int>(kBodies[b])] = (*w[b])[i];
      k.z_m[static_cast<int>(kBodies[b])] = (*z[b])[i];
    }
    return k;
  };
  auto angle = [&](size_t i, int b) { return u[i] >= kSlowestAirMps ? (*w[b])[i] / u[i] : 0.0; };
  std::vector<double> rate(state.size());
  for (size_t i = 0; i < in.size(); ++i) {
    if (i > 0) {
      const double ds = 0.5 * (u[i] + u[i - 1]) * (in.time_s[i] - in.time_s[i - 1]) /
                        surrogate.reference_length_m;
      for (int b = 0; b < kSurrogateInputs; ++b)
        for (int j = 0; j < lags; ++j) {
          // The lag's exact step for an angle linear between the samples (first-order hold).
          const double h = surrogate.lag_rates(j) * ds, a = std::exp(-h);
          const double a0 = angle(i - 1, b), a1 = angle(i, b);
          const double hold = h > 1e-8 ? (1.0 - a) / h : 1.0 - 0.5 * h;
          double& x = state[static_cast<size_t>(b * lags + j)];
          x = a * x + (1.0 - a) * a0 + (a1 - a0) * (1.0 - hold);
        }
      state.back() += ds;
    }
    InflowState air;
    air.u_rel_mps = u[i];
    air.rho_kgm3 = rho[i];
    const AeroForces f =
        model.EvaluateWithState(in.time_s[i], 0.0, kinematics(i), air, state.data(), rate.data());
    for (int b = 0; b < kSurrogateBodies; ++b)
      lifts[static_cast<size_t>(b)].push_back(f[kBodies[b]]);
  }
  return lifts;
}

std::string DefaultSurrogatePath() {
  if (const char* dir = std::getenv("PANTO_DATA_DIR"); dir != nullptr && *dir != '\0') {
    const fs::path path = fs::path(dir) / "surrogates" / "default.h5";
    if (fs::exists(path)) return path.string();
  }
  return (fs::path(PANTO_SOURCE_DATA_DIR) / "surrogates" / "default.h5").string();
}

namespace {

struct RomOptions final : LoadModelOptions {
  std::string file;  // "" = the default surrogate
  int seed = 0;      // the slow band's phases; 0 = the file's
  std::unique_ptr<LoadModelOptions> Clone() const override {
    return std::make_unique<RomOptions>(*this);
  }
  void BindKeys(KeySchema& schema) override {
    schema.Path("aero.rom_file", &file,
                "rom: the surrogate (HDF5, from panto rom fit; default: data/surrogates/"
                "default.h5)");
    schema.Integer("aero.rom_seed", &seed, Range::NonNegative(),
                   "rom: seed of the slow band's phases (0: the surrogate file's); other seeds "
                   "give other realisations of the same spectrum, for the surrogate's own "
                   "run-to-run spread");
  }
};

// The surrogate of a file with the slow-band seed `seed` (0: the file's), read and realised
// once per process and copied from memory after: a sweep builds hundreds of rom models from one
// file, on several threads, and HDF5 (Debian's serial build) must not be entered from two
// threads at once, and the realisation costs several milliseconds a model. The key holds the
// file's size and time, so a file rewritten by `panto rom fit` is read again.
std::unique_ptr<SurrogateLoadModel> CachedModel(const std::string& path, unsigned seed) {
  struct Entry {
    Surrogate surrogate;
    std::map<unsigned, std::shared_ptr<const SurrogateLoadModel::Realisation>> realised;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto time = fs::last_write_time(path, ec).time_since_epoch().count();
  const std::string key = fs::absolute(path).string() + "|" + std::to_string(size) + "|" +
                          std::to_string(static_cast<long long>(time));
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, Entry{ReadSurrogate(path), {}}).first;
  Surrogate surrogate = it->second.surrogate;
  if (seed > 0) surrogate.slow_seed = seed;
  auto& slow = it->second.realised[surrogate.slow_seed];
  if (!slow) slow = SurrogateLoadModel::Realise(surrogate);
  return std::make_unique<SurrogateLoadModel>(std::move(surrogate), slow);
}

}  // namespace

void RegisterRomLoadModels(LoadModelRegistry& registry) {
  LoadModelEntry rom;
  rom.name = "rom";
  rom.doc =
      "the aerodynamic surrogate fitted to full-order runs (aero.rom_file; panto rom fit), its "
      "state integrated with the pantograph";
  rom.new_options = [] { return std::make_unique<RomOptions>(); };
  rom.make = [](const LoadModelOptions& o, const LoadModelContext&) {
    const auto& options = static_cast<const RomOptions&>(o);
    const std::string& file = options.file;
    const std::string path = file.empty() ? DefaultSurrogatePath() : file;
    PANTO_CHECK(fs::exists(path), "aero.rom_file = ", file.empty() ? "(default)" : file, ": ", path,
                " does not exist",
                file.empty() ? " (bash scripts/train_default_rom.sh regenerates it)" : "");
    return CachedModel(path, static_cast<unsigned>(options.seed));
  };
  registry.Add(std::move(rom));
}

}  // namespace panto::rom
