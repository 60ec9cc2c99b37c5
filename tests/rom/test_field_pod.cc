// POD of stored flow fields and its ParaView file (panto/rom/field_pod.h).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "panto/core/error.h"
#include "panto/rom/field_pod.h"

namespace fs = std::filesystem;

namespace {

// Three unit squares in a row and a triangle on top of the last (area 0.5), and `count`
// fields made of `rank` random patterns about a mean (rho near 1, rho E near 2.5e5).
panto::SnapshotSet SmallSet(int count, int rank) {
  panto::SnapshotSet s;
  s.mesh_nodes = {0, 0, 1, 0, 2, 0, 3, 0, 0, 1, 1, 1, 2, 1, 3, 1, 3, 2};
  s.mesh_cells = {0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 6, 7, 8, -1};
  std::mt19937 draw(3);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::vector<double>> patterns(rank, std::vector<double>(16));
  for (auto& p : patterns)
    for (double& v : p) v = g(draw);
  const double base[4] = {1.2, 100, 0, 2.5e5}, size[4] = {0.01, 1, 1, 1e3};
  for (int j = 0; j < count; ++j) {
    std::vector<float> f(16);
    std::vector<double> a(rank);
    for (double& ak : a) ak = g(draw);
    for (int i = 0; i < 16; ++i) {
      double v = base[i % 4];
      for (int k = 0; k < rank; ++k) v += size[i % 4] * a[k] * patterns[k][i];
      f[i] = static_cast<float>(v);
    }
    s.field_time_s.push_back(1e-3 * j);
    s.fields.push_back(f);
  }
  return s;
}

}  // namespace

TEST(FieldPod, CellAreasAreTheShoelacesOfQuadrilateralsAndTriangles) {
  const Eigen::VectorXd a = panto::rom::CellAreas(SmallSet(2, 1));
  ASSERT_EQ(a.size(), 4);
  EXPECT_DOUBLE_EQ(a(0), 1.0);
  EXPECT_DOUBLE_EQ(a(2), 1.0);
  EXPECT_DOUBLE_EQ(a(3), 0.5);
}

TEST(FieldPod, FindsTheFieldsRankAndReconstructsThem) {
  const panto::SnapshotSet s = SmallSet(10, 3);
  panto::rom::PodOptions o;
  o.energy = 1.0;
  const panto::rom::FieldPod p = panto::rom::ComputeFieldPod(s, o, "small");
  // Three patterns about a mean: three modes (float32 fields: the fourth singular value is the
  // fields' rounding, below 1e-5 of the first).
  ASSERT_GE(p.pod.singular_values.size(), 3);
  EXPECT_GT(p.pod.singular_values(2), 1e-3 * p.pod.singular_values(0));
  if (p.pod.singular_values.size() > 3) {
    EXPECT_LT(p.pod.singular_values(3), 1e-5 * p.pod.singular_values(0));
  }
  EXPECT_NEAR(p.pod.energy_fractions.sum(), 1.0, 1e-12);
  const Eigen::MatrixXd back = p.pod.Reconstruct(p.pod.coefficients);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 16; ++i)
      EXPECT_NEAR(back(i, j) * p.scale(i % 4), s.fields[j][i],
                  1e-4 * std::abs(s.fields[j][i]) + 1e-3);
}

TEST(FieldPod, WritesAParaViewFileWithTheMeanAndTheModes) {
  const panto::SnapshotSet s = SmallSet(6, 2);
  const panto::rom::FieldPod p = panto::rom::ComputeFieldPod(s, {}, "small");
  const std::string path = (fs::temp_directory_path() / "panto_field_pod.vtk").string();
  panto::rom::WriteFieldPodVtk(path, s, p, 2);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string t = text.str();
  EXPECT_NE(t.find("POINTS 9 double"), std::string::npos);
  EXPECT_NE(t.find("CELLS 4 19"), std::string::npos);  // three quads (5) and a triangle (4)
  EXPECT_NE(t.find("CELL_TYPES 4\n9\n9\n9\n5\n"), std::string::npos);
  EXPECT_NE(t.find("FIELD FieldData 3"), std::string::npos);
  EXPECT_NE(t.find("mode_2 4 4 double"), std::string::npos);
  fs::remove(path);
}

TEST(FieldPod, RefusesASetWithoutFields) {
  panto::SnapshotSet s = SmallSet(6, 2);
  s.fields.resize(1);
  try {
    panto::rom::ComputeFieldPod(s, {}, "run/snapshots.h5");
    FAIL() << "one field was accepted";
  } catch (const panto::Error& e) {
    EXPECT_NE(std::string(e.what()).find("run/snapshots.h5: 1 stored fields"), std::string::npos)
        << e.what();
  }
}
