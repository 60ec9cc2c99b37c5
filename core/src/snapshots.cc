#include "panto/core/snapshots.h"

#include "panto/core/error.h"
#include "panto/core/io.h"

namespace panto {

void SnapshotSet::Append(double t_s, const std::map<std::string, double>& in,
                         const std::map<std::string, double>& out) {
  [[maybe_unused]] const bool first = time_s.empty();
  auto add = [&](std::map<std::string, std::vector<double>>* to,
                 const std::map<std::string, double>& values) {
    PANTO_ASSERT(first || values.size() == to->size(), "snapshot sample with other names");
    for (const auto& [name, v] : values) {
      PANTO_ASSERT(first || to->count(name), "snapshot sample with a new name");
      (*to)[name].push_back(v);
    }
  };
  time_s.push_back(t_s);
  add(&inputs, in);
  add(&outputs, out);
}

std::map<std::string, double> WindowInputs(const AeroWindow& w) {
  constexpr int kStrip = static_cast<int>(AeroBody::kStripSupport);
  constexpr int kBracket = static_cast<int>(AeroBody::kBracket);
  return {{"u_rel_mps", w.inflow_end.u_rel_mps},
          {"p_pa", w.inflow_end.p_pa},
          {"rho_kgm3", w.inflow_end.rho_kgm3},
          {"z_strip_support_m", w.end.z_m[kStrip]},
          {"w_strip_support_mps", w.end.w_mps[kStrip]},
          {"z_bracket_m", w.end.z_m[kBracket]},
          {"w_bracket_mps", w.end.w_mps[kBracket]},
          {"z_roof_m", w.roof_z_end_m},
          {"w_roof_mps", w.roof_w_end_mps}};
}

void AppendWindowSample(const AeroWindow& w, const WindowedAeroLoadModel& model, long windows,
                        SnapshotSet* set) {
  set->Append(w.t_end_s, WindowInputs(w), model.Outputs());
  std::vector<float> field = model.Field(windows);
  if (field.empty()) return;
  set->field_time_s.push_back(w.t_end_s);
  set->fields.push_back(std::move(field));
  if (set->mesh_nodes.empty()) model.FieldMesh(&set->mesh_nodes, &set->mesh_cells);
}

void SnapshotSet::Truncate(size_t n) {
  if (n >= time_s.size()) return;
  const double t_last = n ? time_s[n - 1] : -1e300;
  time_s.resize(n);
  for (auto* m : {&inputs, &outputs})
    for (auto& [name, v] : *m) v.resize(n);
  size_t k = 0;
  while (k < field_time_s.size() && field_time_s[k] <= t_last) ++k;
  field_time_s.resize(k);
  fields.resize(k);
}

namespace {
std::string NamesOf(const std::map<std::string, std::vector<double>>& m) {
  std::vector<std::string> names;
  for (const auto& [name, v] : m) names.push_back(name);
  return JoinLines(names);
}
}  // namespace

void WriteSnapshots(const std::string& path, const SnapshotSet& set) {
  Hdf5Writer h5(path);
  WriteSnapshots(h5, "", set);
  h5.Commit();
}

SnapshotSet ReadSnapshots(const std::string& path) { return ReadSnapshots(Hdf5Reader(path), ""); }

void WriteSnapshots(Hdf5Writer& h5, const std::string& group, const SnapshotSet& set) {
  const std::string& g = group;
  h5.WriteString(g + "/meta/case_yaml", set.case_yaml);
  h5.WriteString(g + "/meta/case_name", set.case_name);
  h5.WriteString(g + "/meta/code_version", set.code_version);
  std::string names;
  for (const auto& [name, value] : set.parameters) {
    h5.WriteVector(g + "/meta/parameters/" + name, {value});
    names += name + "\n";
  }
  h5.WriteString(g + "/meta/parameter_names", names);
  h5.WriteString(g + "/meta/input_names", NamesOf(set.inputs));
  h5.WriteString(g + "/meta/output_names", NamesOf(set.outputs));
  h5.WriteVector(g + "/time", set.time_s);
  for (const auto& [name, v] : set.inputs) {
    PANTO_ASSERT(v.size() == set.time_s.size(), "snapshot input ", name, " of another length");
    h5.WriteVector(g + "/inputs/" + name, v);
  }
  for (const auto& [name, v] : set.outputs) {
    PANTO_ASSERT(v.size() == set.time_s.size(), "snapshot output ", name, " of another length");
    h5.WriteVector(g + "/outputs/" + name, v);
  }
  if (!set.fields.empty()) {
    const size_t width = set.fields.front().size();
    std::vector<float> all;
    all.reserve(width * set.fields.size());
    for (const auto& f : set.fields) {
      PANTO_ASSERT(f.size() == width, "snapshot fields of different sizes");
      all.insert(all.end(), f.begin(), f.end());
    }
    h5.WriteVector(g + "/fields/time", set.field_time_s);
    h5.WriteFloatMatrix(g + "/fields/conservative", all, set.fields.size(), width);
  }
  if (!set.mesh_nodes.empty()) {
    h5.WriteMatrix(g + "/mesh/nodes", set.mesh_nodes, set.mesh_nodes.size() / 2, 2);
    h5.WriteIntMatrix(g + "/mesh/cells", set.mesh_cells, set.mesh_cells.size() / 4, 4);
  }
}

SnapshotSet ReadSnapshots(const Hdf5Reader& h5, const std::string& group) {
  const std::string& g = group;
  const std::string& path = h5.path();
  SnapshotSet set;
  set.case_yaml = h5.String(g + "/meta/case_yaml");
  set.case_name = h5.String(g + "/meta/case_name");
  set.code_version = h5.String(g + "/meta/code_version");
  for (const std::string& name : SplitLines(h5.String(g + "/meta/parameter_names")))
    set.parameters[name] = h5.Scalar(g + "/meta/parameters/" + name);
  set.time_s = h5.Vector(g + "/time");
  auto read_group = [&](const std::string& sub, const std::string& list,
                        std::map<std::string, std::vector<double>>* to) {
    for (const std::string& name : SplitLines(h5.String(g + list))) {
      auto v = h5.Vector(g + sub + name);
      PANTO_CHECK(v.size() == set.time_s.size(), path, ": ", g, sub, name, " has ", v.size(),
                  " samples, ", g, "/time has ", set.time_s.size());
      (*to)[name] = std::move(v);
    }
  };
  read_group("/inputs/", "/meta/input_names", &set.inputs);
  read_group("/outputs/", "/meta/output_names", &set.outputs);
  if (h5.Has(g + "/fields/time")) {
    set.field_time_s = h5.Vector(g + "/fields/time");
    const std::vector<double> all = h5.Vector(g + "/fields/conservative");
    const size_t rows = set.field_time_s.size();
    PANTO_CHECK(rows > 0 && all.size() % rows == 0, path, ": ", g,
                "/fields/conservative does not match ", g, "/fields/time");
    const size_t width = all.size() / rows;
    for (size_t r = 0; r < rows; ++r)
      set.fields.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(r * width),
                              all.begin() + static_cast<std::ptrdiff_t>((r + 1) * width));
  }
  if (h5.Has(g + "/mesh/nodes")) {
    set.mesh_nodes = h5.Vector(g + "/mesh/nodes");
    for (double c : h5.Vector(g + "/mesh/cells")) set.mesh_cells.push_back(static_cast<int>(c));
  }
  return set;
}

}  // namespace panto
