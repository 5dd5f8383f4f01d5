#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/pvd_writer.hpp"
#include "framesim/io/vtu_writer.hpp"
#include "python_vtk.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

using framesim::testing::fresh_temp_dir;

std::vector<Eigen::Vector3d> some_points() {
  return {{0.0, 0.0, 0.0}, {0.1, -0.2, 1.0 / 3.0}, {1e-9, 2.5, -7.0}};
}

TEST(VtuWriter, VtkReadsPointsVerticesAndArrays) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  const auto points = some_points();
  const std::vector<double> mass = {1.5, 2.5, 1.0 / 7.0};
  const std::vector<std::int32_t> id = {7, 8, 9};
  const std::vector<Eigen::Vector3d> u = {{1, 2, 3}, {4, 5, 6}, {0.1, 0.2, 0.3}};
  const std::vector<DataArray> arrays = {DataArray::vectors("displacement [m]", u),
                                         DataArray::scalars<double>("mass", mass),
                                         DataArray::scalars<std::int32_t>("id", id)};
  const auto dir = fresh_temp_dir();
  write_vtu(points, arrays, dir / "frames.vtu");
  const auto dump = framesim::testing::vtk_dump(dir, dir / "frames.vtu");

  std::vector<double> expected_points;
  for (const auto& p : points)
    expected_points.insert(expected_points.end(), p.data(), p.data() + 3);
  EXPECT_EQ(dump.points, expected_points);
  EXPECT_EQ(dump.cell_types, (std::vector<int>{1, 1, 1})); // VTK_VERTEX
  EXPECT_EQ(dump.cell_points, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(dump.active_scalars, "mass");
  EXPECT_EQ(dump.active_vectors, "displacement [m]");
  ASSERT_EQ(dump.arrays.size(), 3u);
  EXPECT_EQ(dump.arrays[0].name, "displacement [m]");
  EXPECT_EQ(dump.arrays[0].components, 3);
  std::vector<double> expected_u;
  for (const auto& v : u)
    expected_u.insert(expected_u.end(), v.data(), v.data() + 3);
  EXPECT_EQ(dump.arrays[0].values, expected_u);
  EXPECT_EQ(dump.arrays[1].values, mass);
  EXPECT_EQ(dump.arrays[2].type, "int");
  EXPECT_EQ(dump.arrays[2].values, (std::vector<double>{7, 8, 9}));
}

TEST(VtuWriter, EmptyPointSetIsValid) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  const auto dir = fresh_temp_dir();
  write_vtu({}, {}, dir / "none.vtu");
  const auto dump = framesim::testing::vtk_dump(dir, dir / "none.vtu");
  EXPECT_TRUE(dump.points.empty());
  EXPECT_TRUE(dump.cell_types.empty());
}

TEST(VtuWriter, WrongArraySizeIsAProgrammerError) {
  const auto points = some_points();
  const std::vector<double> two(2);
  const std::vector<DataArray> arrays = {DataArray::scalars<double>("x", two)};
  EXPECT_THROW(write_vtu(points, arrays, fresh_temp_dir() / "x.vtu"), InternalError);
}

TEST(VtuPvdWriter, CollectionListsRelativeFilesAndVtkReadsThem) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  const auto dir = fresh_temp_dir();
  std::filesystem::create_directories(dir / "steps");
  PvdWriter pvd(dir / "run.pvd");
  auto points = some_points();
  for (int step = 0; step < 3; ++step) {
    const auto file = dir / "steps" / ("frames_" + std::to_string(step) + ".vtu");
    write_vtu(points, {}, file);
    pvd.add(0.01 * step, file);
    for (auto& p : points)
      p.x() += 1.0;
  }
  const std::string script = R"(import sys, os
import xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
root = ET.parse(sys.argv[1]).getroot()
assert root.get('type') == 'Collection'
for ds in root.find('Collection'):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(os.path.dirname(sys.argv[1]), ds.get('file')))
    r.Update()
    print(ds.get('timestep'), ds.get('file'), repr(r.GetOutput().GetPoint(0)[0]))
)";
  const auto lines = framesim::testing::run_python(dir, "pvd", script, {(dir / "run.pvd").string()});
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "0 steps/frames_0.vtu 0.0");
  EXPECT_EQ(lines[1], "0.01 steps/frames_1.vtu 1.0");
  EXPECT_EQ(lines[2], "0.02 steps/frames_2.vtu 2.0");
}

TEST(VtuPvdWriter, UnwritableCollectionThrowsInputError) {
  PvdWriter pvd(fresh_temp_dir() / "missing" / "run.pvd");
  EXPECT_THROW(pvd.add(0.0, "a.vtu"), InputError);
}

} // namespace
} // namespace framesim::io

namespace framesim::io {
namespace {

TEST(VtuWriter, VtkReadsQuadsWithPointAndCellData) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  const std::vector<std::array<std::int32_t, 4>> quads = {{0, 1, 2, 3}, {1, 4, 5, 2}};
  const std::vector<Eigen::Vector3d> u(points.size(), Eigen::Vector3d(0.5, 0.25, 0.125));
  const std::vector<double> stress = {3.5, -1.25};
  const std::vector<DataArray> point_data = {DataArray::vectors("displacement [m]", u)};
  const std::vector<DataArray> cell_data = {DataArray::scalars<double>("von_mises [Pa]", stress)};
  const auto dir = fresh_temp_dir();
  write_vtu_quads(points, quads, point_data, cell_data, dir / "surface.vtu");
  const std::string script = R"(
import sys, vtk
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(sys.argv[1])
r.Update()
g = r.GetOutput()
print(g.GetNumberOfPoints(), g.GetNumberOfCells())
for c in range(g.GetNumberOfCells()):
    cell = g.GetCell(c)
    print(cell.GetCellType(), *[cell.GetPointId(i) for i in range(cell.GetNumberOfPoints())])
cd = g.GetCellData().GetArray("von_mises [Pa]")
print(repr(cd.GetValue(0)), repr(cd.GetValue(1)))
pd = g.GetPointData().GetArray("displacement [m]")
print(pd.GetNumberOfComponents(), repr(pd.GetComponent(5, 2)))
)";
  const auto lines = framesim::testing::run_python(dir, "quads", script, {(dir / "surface.vtu").string()});
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "6 2");
  EXPECT_EQ(lines[1], "9 0 1 2 3"); // VTK_QUAD
  EXPECT_EQ(lines[2], "9 1 4 5 2");
  EXPECT_EQ(lines[3], "3.5 -1.25");
  EXPECT_EQ(lines[4], "3 0.125");
}

TEST(VtuWriter, VtkReadsTrianglesWithActiveNormals) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::array<std::int32_t, 3>> triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::UnitZ());
  const std::vector<Eigen::Vector3d> u(points.size(), Eigen::Vector3d(0.5, 0.25, 0.125));
  const std::vector<DataArray> point_data = {DataArray::vectors("Normals", normals),
                                             DataArray::vectors("displacement [m]", u)};
  const auto dir = fresh_temp_dir();
  write_vtu_triangles(points, triangles, point_data, {}, dir / "mesh.vtu");
  const std::string script = R"(
import sys, vtk
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(sys.argv[1])
r.Update()
g = r.GetOutput()
print(g.GetNumberOfPoints(), g.GetNumberOfCells())
for c in range(g.GetNumberOfCells()):
    cell = g.GetCell(c)
    print(cell.GetCellType(), *[cell.GetPointId(i) for i in range(cell.GetNumberOfPoints())])
n = g.GetPointData().GetNormals()
print(n.GetName(), repr(n.GetComponent(3, 2)))
print(g.GetPointData().GetVectors().GetName())
)";
  const auto lines = framesim::testing::run_python(dir, "triangles", script, {(dir / "mesh.vtu").string()});
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "4 2");
  EXPECT_EQ(lines[1], "5 0 1 2"); // VTK_TRIANGLE
  EXPECT_EQ(lines[2], "5 0 2 3");
  EXPECT_EQ(lines[3], "Normals 1.0");
  EXPECT_EQ(lines[4], "displacement [m]");
}

TEST(VtuWriter, QuadWithAVertexOutOfRangeIsAnInternalError) {
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  const std::vector<std::array<std::int32_t, 4>> quads = {{0, 1, 2, 3}};
  EXPECT_THROW(write_vtu_quads(points, quads, {}, {}, fresh_temp_dir() / "bad.vtu"), InternalError);
}

} // namespace
} // namespace framesim::io
