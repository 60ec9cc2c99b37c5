#include "panto/flow/flow_output.h"

#include <cmath>
#include <cstdio>

#include "panto/core/io.h"

namespace panto::flow {

void WriteVtu(const std::string& path, const FlowSolver& solver) {
  const Mesh& mesh = solver.mesh();
  const GasOptions& gas = solver.options().gas;
  const Eigen::Matrix4Xd& w = solver.primitive();
  AtomicTextFile file(path);
  std::FILE* f = file.handle();
  std::fprintf(f,
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
               "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n"
               "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
               "format=\"ascii\">%.12g</DataArray></FieldData>\n"
               "<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n<Points>\n"
               "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
               solver.time(), mesh.num_nodes(), mesh.num_cells());
  for (const Vec2& p : mesh.nodes()) std::fprintf(f, "%.12g %.12g 0\n", p.x(), p.y());
  std::fprintf(f,
               "</DataArray>\n</Points>\n<Cells>\n"
               "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (int c = 0; c < mesh.num_cells(); ++c) {
    for (int k = 0; k < mesh.cell_node_count(c); ++k)
      std::fprintf(f, "%d ", mesh.cell_nodes_begin(c)[k]);
    std::fprintf(f, "\n");
  }
  std::fprintf(f, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  int offset = 0;
  for (int c = 0; c < mesh.num_cells(); ++c)
    std::fprintf(f, "%d\n", offset += mesh.cell_node_count(c));
  std::fprintf(f, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int c = 0; c < mesh.num_cells(); ++c)
    std::fprintf(f, "%d\n", mesh.cell_node_count(c) == 3 ? 5 : 9);  // VTK_TRIANGLE, VTK_QUAD
  std::fprintf(f, "</DataArray>\n</Cells>\n<CellData Scalars=\"pressure\" Vectors=\"velocity\">\n");
  auto scalar = [&](const char* name, auto value) {
    std::fprintf(f, "<DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n", name);
    for (int c = 0; c < mesh.num_cells(); ++c) std::fprintf(f, "%.8g\n", value(c));
    std::fprintf(f, "</DataArray>\n");
  };
  scalar("density", [&](int c) { return w(0, c); });
  std::fprintf(
      f,
      "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int c = 0; c < mesh.num_cells(); ++c) std::fprintf(f, "%.8g %.8g 0\n", w(1, c), w(2, c));
  std::fprintf(f, "</DataArray>\n");
  scalar("pressure", [&](int c) { return w(3, c); });
  scalar("temperature", [&](int c) { return w(3, c) / (w(0, c) * gas.gas_constant_j_per_kg_k); });
  scalar("mach", [&](int c) {
    return std::hypot(w(1, c), w(2, c)) / std::sqrt(gas.gamma * w(3, c) / w(0, c));
  });
  scalar("vorticity", [&](int c) { return solver.Vorticity(c); });
  if (solver.options().turbulence.active()) {
    scalar("nu_tilde", [&](int c) { return solver.nu_tilde()[c]; });
    scalar("eddy_viscosity", [&](int c) { return solver.eddy_viscosity()[c]; });
    if (!solver.wall_distance().empty())
      scalar("wall_distance", [&](int c) { return solver.wall_distance()[c]; });
  }
  std::fprintf(f, "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  file.Commit();
}

void WritePvd(const std::string& path, const std::vector<std::pair<double, std::string>>& files) {
  std::string text =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  char line[512];
  for (const auto& [t, name] : files) {
    std::snprintf(line, sizeof line, "<DataSet timestep=\"%.12g\" file=\"%s\"/>\n", t,
                  name.c_str());
    text += line;
  }
  text += "</Collection>\n</VTKFile>\n";
  WriteTextFileAtomic(path, text);
}

void WriteFieldsHdf5(const std::string& path, const FlowSolver& solver) {
  const Mesh& mesh = solver.mesh();
  Hdf5Writer h5(path);
  std::vector<double> nodes;
  nodes.reserve(2 * mesh.num_nodes());
  for (const Vec2& p : mesh.nodes()) nodes.insert(nodes.end(), {p.x(), p.y()});
  h5.WriteMatrix("/mesh/nodes", nodes, mesh.num_nodes(), 2);
  std::vector<int> cells(4 * static_cast<size_t>(mesh.num_cells()), -1);
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int k = 0; k < mesh.cell_node_count(c); ++k)
      cells[4 * c + k] = mesh.cell_nodes_begin(c)[k];
  h5.WriteIntMatrix("/mesh/cells", cells, mesh.num_cells(), 4);
  std::vector<double> u(4 * static_cast<size_t>(mesh.num_cells()));
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) u[4 * c + k] = solver.conservative()(k, c);
  h5.WriteMatrix("/fields/conservative", u, mesh.num_cells(), 4);
  if (solver.options().turbulence.active()) {
    const Eigen::VectorXd& nt = solver.nu_tilde();
    h5.WriteVector("/fields/nu_tilde", std::vector<double>(nt.data(), nt.data() + nt.size()));
    h5.WriteVector("/fields/eddy_viscosity", solver.eddy_viscosity());
  }
  h5.WriteAttribute("/fields", "time_s", solver.time());
  h5.WriteAttribute("/fields", "gamma", solver.options().gas.gamma);
  h5.WriteAttribute("/fields", "gas_constant_j_per_kg_k",
                    solver.options().gas.gas_constant_j_per_kg_k);
  h5.Commit();
}

namespace {

std::vector<double> Flat(const Eigen::Matrix4Xd& m) { return {m.data(), m.data() + m.size()}; }
std::vector<double> Flat(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
Eigen::Matrix4Xd Matrix4(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::Matrix4Xd>(v.data(), 4, static_cast<Eigen::Index>(v.size() / 4));
}

}  // namespace

void WriteFlowCheckpoint(Hdf5Writer& h5, const std::string& g, const FlowSolver::Checkpoint& f) {
  h5.WriteVector(g + "/u", Flat(f.u));
  h5.WriteVector(g + "/u_n", Flat(f.u_n));
  h5.WriteVector(g + "/u_nm1", Flat(f.u_nm1));
  h5.WriteScalar(g + "/time_s", f.time_s);
  h5.WriteScalar(g + "/dt_previous_s", f.dt_previous);
  h5.WriteScalar(g + "/steps_taken", f.steps_taken);
  h5.WriteScalar(g + "/moving", f.moving ? 1 : 0);
  std::vector<double> nodes;
  for (const auto& p : f.nodes) nodes.insert(nodes.end(), {p.x(), p.y()});
  h5.WriteVector(g + "/nodes", nodes);
  h5.WriteVector(g + "/swept_previous", f.swept_previous);
  h5.WriteVector(g + "/area_n", f.area_n);
  h5.WriteVector(g + "/area_nm1", f.area_nm1);
  h5.WriteVector(g + "/incoming", f.incoming);
  if (f.nu_tilde.size() > 0) {  // a turbulent flow's nu~
    h5.WriteVector(g + "/nu_tilde", Flat(f.nu_tilde));
    h5.WriteVector(g + "/nu_tilde_n", Flat(f.nu_tilde_n));
    h5.WriteVector(g + "/nu_tilde_nm1", Flat(f.nu_tilde_nm1));
  }
}

FlowSolver::Checkpoint ReadFlowCheckpoint(const Hdf5Reader& h5, const std::string& g) {
  FlowSolver::Checkpoint f;
  f.u = Matrix4(h5.Vector(g + "/u"));
  f.u_n = Matrix4(h5.Vector(g + "/u_n"));
  f.u_nm1 = Matrix4(h5.Vector(g + "/u_nm1"));
  f.time_s = h5.Scalar(g + "/time_s");
  f.dt_previous = h5.Scalar(g + "/dt_previous_s");
  f.steps_taken = static_cast<int>(h5.Scalar(g + "/steps_taken"));
  f.moving = h5.Scalar(g + "/moving") != 0.0;
  const std::vector<double> nodes = h5.Vector(g + "/nodes");
  for (size_t i = 0; i + 1 < nodes.size(); i += 2) f.nodes.emplace_back(nodes[i], nodes[i + 1]);
  f.swept_previous = h5.Vector(g + "/swept_previous");
  f.area_n = h5.Vector(g + "/area_n");
  f.area_nm1 = h5.Vector(g + "/area_nm1");
  f.incoming = h5.Vector(g + "/incoming");
  if (h5.Has(g + "/nu_tilde")) {
    for (auto [name, v] : {std::pair{"/nu_tilde", &f.nu_tilde},
                           {"/nu_tilde_n", &f.nu_tilde_n},
                           {"/nu_tilde_nm1", &f.nu_tilde_nm1}}) {
      const std::vector<double> x = h5.Vector(g + name);
      *v = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
    }
  }
  return f;
}

}  // namespace panto::flow
