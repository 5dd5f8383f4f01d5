/// Benchmarks of embedded output meshes (the Geometry issue): evaluating the frames' influences at the vertices of
/// a ~100k-vertex surface mesh (target < 1 s) and skinning it per step (target < 5 ms), on a 0.4 × 0.2 × 0.2 m
/// block of 1 cm voxels with 20 quadratic frames (the default frame type) and a clamped end.
#include <benchmark/benchmark.h>

#include "framesim/scene/embedded_mesh.hpp"
#include "framesim/scene/precompute.hpp"
#include "framesim/scene/scene.hpp"

namespace {

using namespace framesim;

/// The surface of the box [lo, hi], each face split n × n into 2n² triangles: 6 (n + 1)² vertices.
image::TriangleMesh box_surface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n) {
  image::TriangleMesh mesh;
  for (int axis = 0; axis < 3; ++axis)
    for (const int side : {0, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const auto base = static_cast<std::int32_t>(mesh.vertices.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Eigen::Vector3d p;
          p[axis] = side ? hi[axis] : lo[axis];
          p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          p[w] = lo[w] + (hi[w] - lo[w]) * j / n;
          mesh.vertices.push_back(p);
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::int32_t a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
          mesh.triangles.push_back(side ? std::array<std::int32_t, 3>{a, b, d} : std::array<std::int32_t, 3>{a, d, b});
          mesh.triangles.push_back(side ? std::array<std::int32_t, 3>{a, d, c} : std::array<std::int32_t, 3>{a, c, d});
        }
    }
  return mesh;
}

struct Block {
  scene::Scene scene = scene::parse_scene(R"({
      "grid": {"voxel_size": 0.01, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.2, 0.2]}},
      "materials": [{"name": "gel", "E": 1e5, "nu": 0.3}],
      "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.2, 0.2], "material": "gel"}],
      "frames": {"count": 20},
      "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.01, 0.2, 0.2]}}]})",
                                          "embedded_mesh_bench.json");
  scene::Precomputation pre = scene::precompute(scene);
  scene::Simulation simulation{scene, pre};
  image::TriangleMesh mesh = box_surface({0.0, 0.0, 0.0}, {0.4, 0.2, 0.2}, 128); // 99,846 vertices
};

Block& block() {
  static Block b;
  return b;
}

void BM_EmbeddedMeshWeights(benchmark::State& state) {
  Block& b = block();
  for (auto _ : state) {
    scene::EmbeddedMesh mesh(b.simulation, b.mesh, "skin", "bench");
    benchmark::DoNotOptimize(mesh.outside_vertices());
  }
  state.counters["vertices"] = static_cast<double>(b.mesh.vertex_count());
}
BENCHMARK(BM_EmbeddedMeshWeights)->Unit(benchmark::kMillisecond);

void BM_EmbeddedMeshSkinning(benchmark::State& state) {
  Block& b = block();
  const scene::EmbeddedMesh mesh(b.simulation, b.mesh, "skin", "bench");
  Eigen::VectorXd q = b.simulation.q();
  q += 1e-3 * Eigen::VectorXd::Random(q.size());
  for (auto _ : state) {
    const std::vector<Eigen::Vector3d> x = mesh.positions(q);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["vertices"] = static_cast<double>(b.mesh.vertex_count());
}
BENCHMARK(BM_EmbeddedMeshSkinning)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
