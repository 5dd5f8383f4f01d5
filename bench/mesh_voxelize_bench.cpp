/// Benchmarks of mesh voxelisation: a ~100k-triangle closed torus and UV sphere into n³
/// voxels by signed ray crossings (target: < 2 s at 128³ on 2 cores), and an open mesh (the sphere with a cap
/// removed) by the generalised winding number tree.
#include <cmath>
#include <numbers>

#include <benchmark/benchmark.h>

#include "framesim/geometry/mesh_voxelizer.hpp"

namespace {

using namespace framesim;

/// Torus around z (major 0.3, minor 0.12) with nu × nv quads split in two: 2·nu·nv triangles, outward.
geometry::TriangleMesh torus(int nu, int nv) {
  geometry::TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2.0 * std::numbers::pi * i / nu;
      const double v = 2.0 * std::numbers::pi * j / nv;
      m.vertices.emplace_back((0.3 + 0.12 * std::cos(v)) * std::cos(u), (0.3 + 0.12 * std::cos(v)) * std::sin(u),
                              0.12 * std::sin(v));
    }
  const auto id = [&](int i, int j) { return static_cast<std::int32_t>((i % nu) * nv + j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// UV sphere of radius 0.4 with `rings` latitude bands and `sectors` longitudes (2·sectors·(rings − 1)
/// triangles), outward; `skip_cap` drops the triangles of the top band (an open mesh).
geometry::TriangleMesh uv_sphere(int rings, int sectors, bool skip_cap = false) {
  geometry::TriangleMesh m;
  m.vertices.emplace_back(0.0, 0.0, 0.4);
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const double theta = std::numbers::pi * r / rings;
      const double phi = 2.0 * std::numbers::pi * s / sectors;
      m.vertices.emplace_back(0.4 * std::sin(theta) * std::cos(phi), 0.4 * std::sin(theta) * std::sin(phi),
                              0.4 * std::cos(theta));
    }
  m.vertices.emplace_back(0.0, 0.0, -0.4);
  const auto bottom = static_cast<std::int32_t>(m.vertices.size() - 1);
  const auto id = [&](int r, int s) { return static_cast<std::int32_t>(1 + (r - 1) * sectors + s % sectors); };
  for (int s = 0; s < sectors; ++s) {
    if (!skip_cap)
      m.triangles.push_back({0, id(1, s), id(1, s + 1)});
    m.triangles.push_back({bottom, id(rings - 1, s + 1), id(rings - 1, s)});
  }
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      m.triangles.push_back({id(r, s), id(r + 1, s), id(r + 1, s + 1)});
      m.triangles.push_back({id(r, s), id(r + 1, s + 1), id(r, s + 1)});
    }
  return m;
}

geometry::VoxelGrid grid_of(int n) {
  geometry::VoxelGrid grid;
  grid.dims = Eigen::Vector3i::Constant(n);
  grid.spacing = Eigen::Vector3d::Constant(1.0 / n);
  grid.origin = Eigen::Vector3d::Constant(-0.5);
  return grid;
}

void voxelize(benchmark::State& state, const geometry::TriangleMesh& mesh, geometry::MeshVoxelizeMethod method) {
  const geometry::VoxelGrid grid = grid_of(static_cast<int>(state.range(0)));
  geometry::MeshVoxelizeOptions options;
  options.method = method;
  for (auto _ : state) {
    auto mask = geometry::voxelize_mesh(mesh, grid, options);
    benchmark::DoNotOptimize(mask.data());
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangle_count());
  state.counters["voxels/s"] =
      benchmark::Counter(static_cast<double>(grid.voxel_count()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_voxelize_torus_parity(benchmark::State& state) {
  static const geometry::TriangleMesh mesh = torus(320, 160); // 102 400 triangles
  voxelize(state, mesh, geometry::MeshVoxelizeMethod::AUTO);
}
void BM_voxelize_sphere_parity(benchmark::State& state) {
  static const geometry::TriangleMesh mesh = uv_sphere(160, 320); // 101 760 triangles
  voxelize(state, mesh, geometry::MeshVoxelizeMethod::AUTO);
}
void BM_voxelize_open_sphere_winding(benchmark::State& state) {
  static const geometry::TriangleMesh mesh = uv_sphere(160, 320, true); // open at the north pole
  voxelize(state, mesh, geometry::MeshVoxelizeMethod::AUTO);
}

} // namespace

BENCHMARK(BM_voxelize_torus_parity)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_voxelize_sphere_parity)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_voxelize_open_sphere_winding)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
