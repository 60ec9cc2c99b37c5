// The train-tunnel flow as the inflow of a run, and `panto tunnel`.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/plot.h"
#include "panto/coupling/run.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

// The TSI limit for trains running in tunnels: the largest pressure variation on the train.
constexpr double kTsiPressureChangeLimit_pa = 10000.0;

TunnelRunOptions TunnelRunOptionsOf(const Case& c) {
  TunnelRunOptions r;
  r.speed_mps = c.options.run.speed_mps;
  r.start_position_m = c.options.run.start_position_m;
  r.duration_s = c.options.run.duration_s();
  r.sample_dt_s = std::min(1e-3, c.options.run.output_dt_s);
  return r;
}

double SpeedOfSound(const AirOptions& air) {
  return std::sqrt(1.4 * air.pressure_pa / air.Density());
}

nlohmann::json TunnelSummaryJson(const Case& c, const TunnelSeries& s, const TunnelSummary& ts) {
  const CaseOptions& o = c.options;
  const double p0 = o.air.pressure_pa, c0 = SpeedOfSound(o.air), V = o.run.speed_mps;
  // When the nose reaches the entrance portal (negative: it started inside).
  const double t_nose =
      (o.tunnel.entrance_position_m - o.run.start_position_m - o.train.pantograph_from_nose_m) / V;
  nlohmann::json j;
  nlohmann::json probes = nlohmann::json::array();
  for (size_t k = 0; k < o.tunnel.probes_m.size(); ++k) {
    const double x = o.tunnel.probes_m[k];
    // The nose-entry wave: the rise across its steep front, read when the front (generated
    // while the nose enters, over L_nose / V) has passed the probe, before friction along the
    // entering train builds the pressure further.
    const double t_front = t_nose + x / c0 + 2.0 * o.train.nose_length_m / V;
    double wave = std::nan(""), hi = -1e300, lo = 1e300;
    for (size_t i = 0; i < s.size(); ++i) {
      const double g = s.probe_p_pa[k][i] - p0;
      hi = std::max(hi, g);
      lo = std::min(lo, g);
      if (std::isnan(wave) && s.time_s[i] >= t_front) wave = g;
    }
    if (std::isnan(wave)) wave = 0.0;  // the run ended before the wave arrived
    probes.push_back({{"position_m", x},
                      {"nose_entry_wave_pa", wave},
                      {"max_gauge_pa", hi},
                      {"min_gauge_pa", lo}});
  }
  j["probes"] = probes;
  const auto [p_lo, p_hi] = std::minmax_element(s.p_pa.begin(), s.p_pa.end());
  const auto [u_lo, u_hi] = std::minmax_element(s.u_rel_mps.begin(), s.u_rel_mps.end());
  j["pantograph"] = {{"max_gauge_pa", *p_hi - p0},
                     {"min_gauge_pa", *p_lo - p0},
                     {"u_rel_max_mps", *u_hi},
                     {"u_rel_min_mps", *u_lo}};
  // The largest pressure change felt at a point of the train while it is in the tunnel.
  double change = 0.0, where = 0.0;
  for (size_t k = 0; k < s.train_point_from_nose_m.size(); ++k) {
    double hi2 = -1e300, lo2 = 1e300;
    for (double p : s.train_point_p_pa[k])
      if (!std::isnan(p)) hi2 = std::max(hi2, p), lo2 = std::min(lo2, p);
    if (hi2 > lo2 && hi2 - lo2 > change) change = hi2 - lo2, where = s.train_point_from_nose_m[k];
  }
  j["train"] = {{"largest_pressure_change_pa", change},
                {"at_from_nose_m", where},
                {"tsi_limit_pa", kTsiPressureChangeLimit_pa},
                {"pass", change <= kTsiPressureChangeLimit_pa}};
  const double beta = o.train.area_m2 / o.tunnel.area_m2;
  const auto theory = SolveNoseEntry(beta, V, p0, o.air.Density(), 1.4, o.tunnel.exit_loss);
  j["theory"] = {{"blockage", beta},
                 {"nose_entry_wave_pa", theory.p1_pa - p0},
                 {"annulus_u_rel_mps", V - theory.u2_mps},
                 {"note", "classical 1D theory: lossless nose, no friction"}};
  j["grid"] = {{"cells", ts.cells}, {"steps", ts.steps}, {"wall_time_s", ts.wall_time_s}};
  return j;
}

}  // namespace

InflowSource MakeInflowSource(const Case& c) {
  const CaseOptions& o = c.options;
  InflowSource source;
  source.info["model"] = NameOf(InflowNames(), o.run.inflow);
  if (o.run.inflow == InflowKind::kOpenAir) {
    source.flow = std::make_unique<OpenAirFlow>(o.air, o.run.speed_mps);
    return source;
  }
  TunnelSeries series;
  const TunnelSummary ts = SimulateTunnel(o.tunnel, o.train, o.air, TunnelRunOptionsOf(c), &series);
  source.info.update(TunnelSummaryJson(c, series, ts));
  // The pantograph meets the annulus flow at the entrance and leaves it at the exit.
  const double V = o.run.speed_mps;
  std::vector<double> portals;
  for (double x :
       {o.tunnel.entrance_position_m, o.tunnel.entrance_position_m + o.tunnel.length_m}) {
    const double t = (x - o.run.start_position_m) / V;
    if (t > 0.0 && t < o.run.duration_s()) portals.push_back(t);
  }
  source.flow = std::make_unique<TrainTunnelFlow>(std::move(series), std::move(portals));
  return source;
}

InflowSource MakeFlowCaseInflow(const flow::FlowCase& c) {
  if (c.options.inflow.source != flow::InflowSource::kTunnel) return {};
  const std::string& path = c.options.inflow.tunnel_case;
  const Case tunnel_case = LoadCase(path, {});
  PANTO_CHECK(tunnel_case.options.run.inflow == InflowKind::kTunnel, c.source,
              ": flow.inflow.tunnel_case ", path,
              " has run.inflow = ", NameOf(InflowNames(), tunnel_case.options.run.inflow),
              ", not tunnel");
  PANTO_CHECK(c.options.inflow.time_offset_s + c.options.run.end_time_s <=
                  tunnel_case.options.run.duration_s(),
              c.source, ": flow.inflow.time_offset_s + flow.time.end_time_s = ",
              FormatReal(c.options.inflow.time_offset_s + c.options.run.end_time_s),
              " s runs past the end of the passage of ", path, " (",
              FormatReal(tunnel_case.options.run.duration_s()), " s)");
  InflowSource source = MakeInflowSource(tunnel_case);
  source.info["case"] = path;
  return source;
}

TunnelResult RunTunnel(const Case& c, const std::string& out_dir) {
  const CaseOptions& o = c.options;
  PANTO_CHECK(o.run.inflow == InflowKind::kTunnel, c.source,
              ": panto tunnel needs run.inflow = tunnel (it is ",
              NameOf(InflowNames(), o.run.inflow), ")");
  TunnelResult result;
  const TunnelSummary ts =
      SimulateTunnel(o.tunnel, o.train, o.air, TunnelRunOptionsOf(c), &result.series);
  nlohmann::json& j = result.summary;
  j["case"] = c.name;
  j["source"] = c.source;
  j["status"] = "success";
  j["speed_mps"] = o.run.speed_mps;
  j["tunnel_length_m"] = o.tunnel.length_m;
  j["tunnel_area_m2"] = o.tunnel.area_m2;
  j["train_area_m2"] = o.train.area_m2;
  j.update(TunnelSummaryJson(c, result.series, ts));
  if (out_dir.empty()) return result;
  OpenRunDirectory(out_dir);  // only now: a failed flow leaves no directory behind

  const TunnelSeries& s = result.series;
  const double p0 = o.air.pressure_pa;
  Table t;
  t.Add("time_s", s.time_s);
  t.Add("nose_position_m", s.nose_position_m);
  t.Add("pantograph_position_m", s.pantograph_position_m);
  t.Add("u_rel_mps", s.u_rel_mps);
  t.Add("p_pa", s.p_pa);
  t.Add("rho_kgm3", s.rho_kgm3);
  std::vector<double> gauge(s.size());
  for (size_t i = 0; i < s.size(); ++i) gauge[i] = s.p_pa[i] - p0;
  t.Add("pantograph_gauge_pa", gauge);
  std::vector<PlotSeries> curves = {
      {"tunnel.csv", "time_s", "pantograph_gauge_pa", "at the pantograph"}};
  for (size_t k = 0; k < o.tunnel.probes_m.size(); ++k) {
    const std::string name = "probe_" + FormatReal(o.tunnel.probes_m[k]) + "m_gauge_pa";
    for (size_t i = 0; i < s.size(); ++i) gauge[i] = s.probe_p_pa[k][i] - p0;
    t.Add(name, gauge);
    curves.push_back({"tunnel.csv", "time_s", name,
                      "wall, " + FormatReal(o.tunnel.probes_m[k]) + " m from the entrance"});
  }
  const fs::path dir(out_dir);
  WriteCsvAtomic((dir / "tunnel.csv").string(), t);
  if (o.output.figures) {
    const std::string problem =
        PlotPng((dir / "pressure.png").string(),
                {PlotPanel{"pressure histories (" + c.name + ", " +
                               FormatReal(o.run.speed_mps * 3.6) + " km/h)",
                           "time (s)", "pressure - ambient (Pa)", false, false, curves},
                 PlotPanel{"air speed relative to the train at the pantograph",
                           "time (s)",
                           "u_rel (m/s)",
                           false,
                           false,
                           {{"tunnel.csv", "time_s", "u_rel_mps", "u_rel"}}}});
    if (!problem.empty()) result.warnings.push_back("figure pressure.png not written: " + problem);
  }
  CloseRunDirectory(out_dir, c, &j, result.warnings);
  return result;
}

}  // namespace panto
