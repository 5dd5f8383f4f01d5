// Embedded output meshes (scene/embedded_mesh.hpp): a surface mesh carried by the frames.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_primitives.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/output/embedded_mesh.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "support/paths.hpp"

namespace framesim::output {
namespace {

scenefile::Scene cantilever(const std::vector<std::string>& overrides) {
  return scenefile::load_scene(testing::source_dir() / "examples" / "cantilever.json", overrides);
}

using geometry::box_surface;

/// DOFs moving every frame by x ↦ F x + b.
Eigen::VectorXd affine_motion(const simulation::Simulation& simulation, const Eigen::Matrix3d& F,
                              const Eigen::Vector3d& b) {
  const auto positions = simulation.model().rest_positions();
  const int dofs = kinematics::dof_count(simulation.model().frame_type());
  const int columns = dofs / 3 - 1; // 3 (affine) or 9 (quadratic) columns of Q
  Eigen::VectorXd q = kinematics::rest_dofs(simulation.model().frame_type(), positions);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const auto o = static_cast<Eigen::Index>(dofs * i);
    q.segment<3>(o) = F * positions[i] + b;
    for (int r = 0; r < 3; ++r) {
      q.segment(o + 3 + r * columns, columns).setZero();
      q.segment<3>(o + 3 + r * columns) = F.row(r).transpose();
    }
  }
  return q;
}

TEST(EmbeddedMesh, AffineMotionOfAllFramesMovesEveryVertexByIt) {
  for (const std::string type : {"affine", "quadratic"}) {
    // The frames' own skinned field (the samples' energy): exact for any affine motion.
    const scenefile::Scene scene =
        cantilever({"frames.count=8", "model.frame_type=" + type, "elasticity.relaxation=false"});
    const model::Precomputation pre = pipeline::precompute(scene);
    const simulation::Simulation simulation(scene, pre);
    // The beam's own surface, finer than the voxels, a little outside the voxel centres everywhere.
    const EmbeddedMesh mesh(simulation, box_surface({-0.05, 0.0, 0.0}, {2.0, 0.4, 0.4}, 12), "skin", "test mesh");
    // Vertices on the upper faces (x = 2, y = 0.4, z = 0.4) fall in the next, outside voxel: they take the
    // extrapolated influences of the nearest inside voxel, which must reproduce the affine motion too.
    EXPECT_GT(mesh.outside_vertices(), 0);
    EXPECT_LT(mesh.outside_vertices(), static_cast<std::int64_t>(mesh.rest().vertex_count()));
    Eigen::Matrix3d F;
    F << 1.1, 0.2, -0.05, 0.03, 0.9, 0.1, -0.2, 0.05, 1.3;
    const Eigen::Vector3d b(0.3, -0.1, 0.7);
    const std::vector<Eigen::Vector3d> x = mesh.positions(affine_motion(simulation, F, b));
    ASSERT_EQ(x.size(), mesh.rest().vertex_count());
    for (std::size_t v = 0; v < x.size(); ++v) {
      const Eigen::Vector3d expected = F * mesh.rest().vertices[v] + b;
      ASSERT_LT((x[v] - expected).norm(), 1e-12) << type << " vertex " << v;
    }
  }
}

TEST(EmbeddedMesh, TheRelaxedFineFieldMovesRigidlyWithTheFrames) {
  // With the relaxed stiffness the mesh follows the fine field X Δq, whose fluctuation costs energy: it vanishes
  // for the motions that cost none, the infinitesimal rigid ones F = I + [ω]× (the linear law's null space), so
  // every vertex, the extrapolated ones too, moves by F p + b.
  const scenefile::Scene scene = cantilever({"frames.count=8"});
  const model::Precomputation pre = pipeline::precompute(scene);
  const simulation::Simulation simulation(scene, pre);
  ASSERT_TRUE(simulation.has_fine_field());
  const EmbeddedMesh mesh(simulation, box_surface({-0.05, 0.0, 0.0}, {2.0, 0.4, 0.4}, 12), "skin", "test mesh");
  Eigen::Matrix3d F;
  F << 1.0, -0.003, 0.002, 0.003, 1.0, -0.001, -0.002, 0.001, 1.0;
  const Eigen::Vector3d b(0.01, -0.02, 0.005);
  const std::vector<Eigen::Vector3d> x = mesh.positions(affine_motion(simulation, F, b));
  for (std::size_t v = 0; v < x.size(); ++v)
    ASSERT_LT((x[v] - (F * mesh.rest().vertices[v] + b)).norm(), 1e-12) << "vertex " << v;
}

TEST(EmbeddedMesh, VerticesFollowTheSimulatedMaterial) {
  // A heavy tip load (linear law): the tip moves about 0.37 m, more than four voxel diagonals.
  const scenefile::Scene scene = cantilever({"frames.count=10", "loads.0.force=[0, 0, -300]"});
  const model::Precomputation pre = pipeline::precompute(scene);
  simulation::Simulation simulation(scene, pre);
  ASSERT_TRUE(simulation.step().ok());
  const EmbeddedMesh mesh(simulation, box_surface({0.0, 0.0, 0.0}, {2.0, 0.4, 0.4}, 10), "skin", "test mesh");
  const std::vector<Eigen::Vector3d> x = mesh.positions(simulation.q());
  const geometry::VoxelGrid& grid = pre.material.grid;
  std::vector<kinematics::PointInfluences> centres;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (pre.material.inside[static_cast<std::size_t>(v)])
      centres.push_back(simulation.model().voxel_influences(v));
  const kinematics::LinearMap map(simulation.model().frame_type(), simulation.model().rest_positions(), centres,
                                  kinematics::MapOrder::POINT);
  const std::vector<Eigen::Vector3d> y = map.points(simulation.q());
  double max_tip = 0.0;
  for (std::size_t v = 0; v < x.size(); ++v) {
    // The deformed vertex lies within one voxel diagonal of the deformed voxel centre nearest it at rest.
    std::size_t nearest = 0;
    for (std::size_t c = 1; c < centres.size(); ++c)
      if ((centres[c].rest_position - mesh.rest().vertices[v]).squaredNorm() <
          (centres[nearest].rest_position - mesh.rest().vertices[v]).squaredNorm())
        nearest = c;
    ASSERT_LT((x[v] - y[nearest]).norm(), grid.spacing.norm()) << "vertex " << v;
    max_tip = std::max(max_tip, (x[v] - mesh.rest().vertices[v]).norm());
  }
  EXPECT_GT(max_tip, 2.0 * grid.spacing.norm()); // the check above is not trivial
}

TEST(EmbeddedMesh, FarVertexOrEmptyMeshIsAnInputError) {
  const scenefile::Scene scene = cantilever({"frames.count=4"});
  const model::Precomputation pre = pipeline::precompute(scene);
  const simulation::Simulation simulation(scene, pre);
  geometry::TriangleMesh far = box_surface({0.0, 0.0, 0.0}, {2.0, 0.4, 0.4}, 2);
  far.vertices[5].z() += 0.3;
  try {
    const EmbeddedMesh mesh(simulation, far, "skin", "scene.json: /output/meshes/0");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.json: /output/meshes/0: vertex 5"), std::string::npos) << what;
    EXPECT_NE(what.find("outside the object"), std::string::npos) << what;
  }
  EXPECT_THROW(EmbeddedMesh(simulation, geometry::TriangleMesh{}, "empty", "here"), InputError);
}

} // namespace
} // namespace framesim::output
