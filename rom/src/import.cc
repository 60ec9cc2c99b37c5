#include "panto/rom/import.h"

#include <set>

#include "panto/core/error.h"
#include "panto/core/io.h"

namespace panto::rom {

SnapshotSet ImportSnapshotCsv(const std::string& path, const std::string& case_name) {
  const Table t = ReadCsv(path);
  const std::set<std::string> required = {"time_s",        "u_rel_mps",
                                          "rho_kgm3",      "w_strip_support_mps",
                                          "w_bracket_mps", "lift_strip_support_n",
                                          "lift_bracket_n"};
  const std::set<std::string> optional = {
      "p_pa",       "z_strip_support_m",    "z_bracket_m",   "z_roof_m",
      "w_roof_mps", "drag_strip_support_n", "drag_bracket_n"};
  for (const std::string& name : t.names)
    PANTO_CHECK(required.count(name) || optional.count(name), path, ": column '", name,
                "' is not a snapshot input or output (docs/file_formats.md, \"Imported "
                "snapshots\")");
  for (const std::string& name : required) t.Column(name, path);  // names the missing one
  const size_t n = t.rows();
  PANTO_CHECK(n >= 3, path, ": ", n, " rows; a force history needs at least 3");
  const std::vector<double>& time = t.Column("time_s", path);
  for (size_t i = 1; i < n; ++i)
    PANTO_CHECK(time[i] > time[i - 1], path, ": time_s not increasing at data row ", i + 1);
  auto column_or = [&](const std::string& name, double value) {
    return t.Find(name) >= 0 ? t.Column(name, path) : std::vector<double>(n, value);
  };
  // A displacement not given is its velocity integrated (trapezoid) from zero.
  auto position = [&](const std::string& z, const std::string& w) {
    if (t.Find(z) >= 0) return t.Column(z, path);
    const std::vector<double>& v = t.Column(w, path);
    std::vector<double> x(n, 0.0);
    for (size_t i = 1; i < n; ++i)
      x[i] = x[i - 1] + 0.5 * (v[i] + v[i - 1]) * (time[i] - time[i - 1]);
    return x;
  };
  SnapshotSet s;
  s.case_name = case_name;
  s.case_yaml = "# imported from " + path + "\n";
  s.code_version = PANTO_VERSION;
  s.time_s = time;
  s.inputs = {{"u_rel_mps", t.Column("u_rel_mps", path)},
              {"p_pa", column_or("p_pa", 101325.0)},
              {"rho_kgm3", t.Column("rho_kgm3", path)},
              {"z_strip_support_m", position("z_strip_support_m", "w_strip_support_mps")},
              {"w_strip_support_mps", t.Column("w_strip_support_mps", path)},
              {"z_bracket_m", position("z_bracket_m", "w_bracket_mps")},
              {"w_bracket_mps", t.Column("w_bracket_mps", path)},
              {"z_roof_m", column_or("z_roof_m", 0.0)},
              {"w_roof_mps", column_or("w_roof_mps", 0.0)}};
  auto sum = [&](const std::string& a, const std::string& b) {
    std::vector<double> out(t.Column(a, path));
    const std::vector<double>& other = t.Column(b, path);
    for (size_t i = 0; i < n; ++i) out[i] += other[i];
    return out;
  };
  s.outputs = {{"lift_strip_support_n", t.Column("lift_strip_support_n", path)},
               {"lift_bracket_n", t.Column("lift_bracket_n", path)},
               {"lift_panhead_n", sum("lift_strip_support_n", "lift_bracket_n")}};
  if (t.Find("drag_strip_support_n") >= 0 && t.Find("drag_bracket_n") >= 0) {
    s.outputs["drag_strip_support_n"] = t.Column("drag_strip_support_n", path);
    s.outputs["drag_bracket_n"] = t.Column("drag_bracket_n", path);
    s.outputs["drag_panhead_n"] = sum("drag_strip_support_n", "drag_bracket_n");
  }
  s.parameters = {{"speed_mps", s.inputs["u_rel_mps"].front()}, {"imported", 1.0}};
  return s;
}

}  // namespace panto::rom
