/// Benchmarks of embedded output meshes: evaluating the frames' influences at the vertices of
/// a ~100k-vertex surface mesh (target < 1 s) and skinning it per step (target < 5 ms), on a 0.4 × 0.2 × 0.2 m
/// block of 1 cm voxels with 20 quadratic frames (the default frame type) and a clamped end. The frames' own skinned
/// field, so the samples' energy (elasticity.relaxation false: the relaxed stiffness's fine factorisation is not what
/// is measured here).
#include <benchmark/benchmark.h>

#include "framesim/geometry/mesh_primitives.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/output/embedded_mesh.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"

namespace {

using namespace framesim;

using geometry::box_surface;

struct Block {
  scenefile::Scene scene = scenefile::parse_scene(R"({
      "grid": {"voxel_size": 0.01, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.2, 0.2]}},
      "materials": [{"name": "gel", "E": 1e5, "nu": 0.3}],
      "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.2, 0.2], "material": "gel"}],
      "frames": {"count": 20},
      "elasticity": {"relaxation": false},
      "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.01, 0.2, 0.2]}}]})",
                                                  "embedded_mesh_bench.json");
  model::Precomputation pre = pipeline::precompute(scene);
  simulation::Simulation simulation{scene, pre};
  geometry::TriangleMesh mesh = box_surface({0.0, 0.0, 0.0}, {0.4, 0.2, 0.2}, 128); // 99,846 vertices
};

Block& block() {
  static Block b;
  return b;
}

void BM_EmbeddedMeshWeights(benchmark::State& state) {
  Block& b = block();
  for (auto _ : state) {
    output::EmbeddedMesh mesh(b.simulation, b.mesh, "skin", "bench");
    benchmark::DoNotOptimize(mesh.outside_vertices());
  }
  state.counters["vertices"] = static_cast<double>(b.mesh.vertex_count());
}
BENCHMARK(BM_EmbeddedMeshWeights)->Unit(benchmark::kMillisecond);

void BM_EmbeddedMeshSkinning(benchmark::State& state) {
  Block& b = block();
  const output::EmbeddedMesh mesh(b.simulation, b.mesh, "skin", "bench");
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
