// The two-level solver (conjugate gradients preconditioned by block Jacobi smoothing and the FEM mesh's trilinear
// field): the direct solver's answer on heterogeneous material, iterations that do not grow as the mesh is refined,
// one set-up for a repeated matrix, failures reported, and the scene's "two_level_cg" choice.
#include <gtest/gtest.h>

#include <vector>

#include <nlohmann/json.hpp>

#include "fem/fem_cantilever.hpp"
#include "framesim/core/error.hpp"
#include "framesim/fem/hex_assembly.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "support/random_material.hpp"

namespace framesim {
namespace {

/// The stiffness of a beam of random material clamped at x = min, on its free DOFs, and the coarse space there.
struct Clamped {
  Eigen::SparseMatrix<double> K;
  solve::CoarseSpace space;
};

Clamped clamped_beam(const Eigen::Vector3i& dims, unsigned seed) {
  const material::MaterialImage m = testing::box_material(dims, 0.4 / dims.y(), seed);
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 1);
  const Eigen::SparseMatrix<double> K = fem::linear_stiffness(mesh, m, 3, fem::Triangles::BOTH);
  const Eigen::SparseMatrix<double> P = fem::corner_prolongation(mesh);
  std::vector<Eigen::Index> free;
  const double x0 = m.grid.origin.x();
  for (std::int32_t n = 0; n < mesh.node_count(); ++n)
    if (mesh.nodes[static_cast<std::size_t>(n)].x() > x0 + 1e-12)
      for (int i = 0; i < 3; ++i)
        free.push_back(3 * n + i);
  Eigen::SparseMatrix<double> S(K.rows(), static_cast<Eigen::Index>(free.size())); // selects the free DOFs
  for (std::size_t k = 0; k < free.size(); ++k)
    S.insert(free[k], static_cast<Eigen::Index>(k)) = 1.0;
  Clamped out;
  out.K = S.transpose() * K * S;
  out.K.makeCompressed();
  Eigen::SparseMatrix<double> Pf = S.transpose() * P;
  // Drop the coarse DOFs with no free entry (the clamped corners).
  std::vector<Eigen::Index> keep;
  for (Eigen::Index c = 0; c < Pf.cols(); ++c)
    if (Pf.col(c).nonZeros() > 0 && Pf.col(c).norm() > 0.0)
      keep.push_back(c);
  Eigen::SparseMatrix<double> C(Pf.cols(), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k)
    C.insert(keep[k], static_cast<Eigen::Index>(k)) = 1.0;
  out.space.prolongation = Pf * C;
  out.space.blocks.assign(free.size() / 3, 3);
  return out;
}

Eigen::VectorXd load(Eigen::Index n) {
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i)
    b[i] = std::cos(0.37 * static_cast<double>(i)) + (i % 3 == 2 ? -1.0 : 0.0);
  return b;
}

TEST(TwoLevelSolver, GivesTheDirectSolversAnswerOnRandomMaterial) {
  const Clamped beam = clamped_beam({10, 3, 3}, 11); // E over three decades, ν up to 0.45
  const Eigen::VectorXd b = load(beam.K.rows());
  solve::LinearSolver direct(solve::LinearSolverKind::SUPERNODAL_LLT);
  ASSERT_TRUE(direct.factorize(beam.K));
  Eigen::VectorXd x_direct;
  ASSERT_TRUE(direct.solve(b, x_direct));
  solve::LinearSolver cg(solve::LinearSolverKind::TWO_LEVEL_CG);
  cg.set_coarse_space(beam.space);
  ASSERT_TRUE(cg.factorize(beam.K));
  Eigen::VectorXd x;
  ASSERT_TRUE(cg.solve(b, x));
  EXPECT_EQ(cg.kind(), solve::LinearSolverKind::TWO_LEVEL_CG);
  EXPECT_LT((x - x_direct).norm(), 1e-8 * x_direct.norm());
  EXPECT_LT((beam.K * x - b).norm(), solve::LinearSolver::TWO_LEVEL_TOLERANCE * b.norm() * 10.0);
  EXPECT_EQ(cg.lagged_solves(), 1);
}

TEST(TwoLevelSolver, IterationsDoNotGrowWithTheMesh) {
  // The coarse level is solved exactly and the smoother is local, so the two-grid rate does not depend on h.
  std::vector<int> iterations;
  for (const Eigen::Vector3i& dims : {Eigen::Vector3i(6, 2, 2), Eigen::Vector3i(12, 4, 4), Eigen::Vector3i(24, 8, 8)}) {
    const Clamped beam = clamped_beam(dims, 0); // homogeneous: the same problem at three resolutions
    solve::LinearSolver cg(solve::LinearSolverKind::TWO_LEVEL_CG);
    cg.set_coarse_space(beam.space);
    ASSERT_TRUE(cg.factorize(beam.K));
    Eigen::VectorXd x;
    ASSERT_TRUE(cg.solve(load(beam.K.rows()), x));
    iterations.push_back(cg.lagged_iterations());
  }
  EXPECT_LE(iterations[2], iterations[0] + 10) << iterations[0] << ", " << iterations[1] << ", " << iterations[2];
  EXPECT_LE(iterations[2], iterations[1] + 5) << iterations[0] << ", " << iterations[1] << ", " << iterations[2];
}

TEST(TwoLevelSolver, ARepeatedMatrixIsSetUpOnceAndAnIndefiniteOneFails) {
  Clamped beam = clamped_beam({6, 2, 2}, 3);
  solve::LinearSolver cg(solve::LinearSolverKind::TWO_LEVEL_CG);
  cg.set_coarse_space(beam.space);
  ASSERT_TRUE(cg.factorize(beam.K));
  const Eigen::SparseMatrix<double> copy = beam.K;
  ASSERT_TRUE(cg.factorize(copy));
  EXPECT_EQ(cg.numeric_factorizations(), 1);
  EXPECT_EQ(cg.reused_factorizations(), 1);
  Eigen::VectorXd x;
  ASSERT_TRUE(cg.solve(load(copy.rows()), x));
  // A − σI with σ above the smallest eigenvalue: indefinite, reported as a failed set-up or solve.
  Eigen::SparseMatrix<double> shifted = beam.K;
  for (Eigen::Index i = 0; i < shifted.rows(); ++i)
    shifted.coeffRef(i, i) -= 0.2 * beam.K.coeff(i, i);
  shifted.makeCompressed();
  const bool set_up = cg.factorize(shifted);
  EXPECT_FALSE(set_up && cg.solve(load(shifted.rows()), x));
}

TEST(TwoLevelSolver, AutoTakesItOnlyForLargeSystemsWithACoarseSpace) {
  const Clamped beam = clamped_beam({6, 2, 2}, 3);
  solve::LinearSolver solver; // AUTO: this system is far below TWO_LEVEL_MIN_UNKNOWNS
  solver.set_coarse_space(beam.space);
  ASSERT_TRUE(solver.factorize(beam.K));
  EXPECT_EQ(solver.kind(), solve::LinearSolverKind::SUPERNODAL_LLT);
  EXPECT_TRUE(solver.has_coarse_space());
}

TEST(TwoLevelSolver, TheSceneChoiceSolvesTheFemAndIsRejectedForFrames) {
  nlohmann::json doc = testing::cantilever_scene(0.1, 0.3);
  doc["model"] = {{"kind", "fem"}};
  doc["solver"] = {{"linear_solver", "cholmod"}};
  const scenefile::Scene direct_scene = scenefile::parse_scene(doc.dump(), "direct.json");
  doc["solver"] = {{"linear_solver", "two_level_cg"}};
  const scenefile::Scene cg_scene = scenefile::parse_scene(doc.dump(), "two_level.json");
  const model::Precomputation pre = pipeline::precompute(direct_scene, /*frames=*/false);
  simulation::Simulation direct(direct_scene, pre);
  simulation::Simulation cg(cg_scene, pre);
  ASSERT_TRUE(direct.step().ok());
  ASSERT_TRUE(cg.step().ok());
  EXPECT_LT((cg.q() - direct.q()).norm(), 1e-7 * (direct.q() - cg.model().rest_dofs()).norm());

  doc["model"] = {{"kind", "frames"}};
  doc["frames"] = {{"count", 4}};
  const scenefile::Scene frames_scene = scenefile::parse_scene(doc.dump(), "frames.json");
  const model::Precomputation frames_pre = pipeline::precompute(frames_scene);
  try {
    simulation::Simulation frames(frames_scene, frames_pre);
    FAIL() << "two_level_cg accepted for a frame model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/solver/linear_solver"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("two_level_cg"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace framesim
