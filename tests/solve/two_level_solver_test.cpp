// The two-level solver (conjugate gradients preconditioned by block Jacobi smoothing and the FEM mesh's trilinear
// field): the direct solver's answer on heterogeneous material, iterations that do not grow as the mesh is refined,
// one set-up for a repeated matrix, failures reported, and the scene's "two_level_cg" choice.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "fem/fem_cantilever.hpp"
#include "framesim/core/error.hpp"
#include "framesim/fem/hex_assembly.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/newton.hpp"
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
  EXPECT_TRUE(cg.last_solve_iterative());
  EXPECT_FALSE(direct.last_solve_iterative());
}

/// ½ xᵀKx − bᵀx whose gradient carries deterministic noise of `noise` · |b| that changes with x, as the round-off
/// of force sums over stiff material does; quadratic or not as told.
class NoisyQuadratic : public solve::Objective {
public:
  NoisyQuadratic(const Eigen::SparseMatrix<double>& K, Eigen::VectorXd b, double noise, bool quadratic)
      : m_K(K), m_b(std::move(b)), m_noise(noise * m_b.norm() / std::sqrt(static_cast<double>(m_b.size()))),
        m_quadratic(quadratic) {}
  Eigen::Index size() const override { return m_b.size(); }
  double value(const Eigen::VectorXd& x) const override { return 0.5 * x.dot(m_K * x) - m_b.dot(x); }
  Eigen::VectorXd gradient(const Eigen::VectorXd& x) const override {
    Eigen::VectorXd g = m_K * x - m_b;
    for (Eigen::Index i = 0; i < g.size(); ++i) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &x[i], sizeof bits);
      bits = (bits ^ (bits >> 29) ^ static_cast<std::uint64_t>(i + 1)) * 0x9E3779B97F4A7C15ULL;
      g[i] += m_noise * (2.0 * static_cast<double>(bits >> 11) / static_cast<double>(1ULL << 53) - 1.0);
    }
    return g;
  }
  Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*x*/) const override { return m_K; }
  bool quadratic() const override { return m_quadratic; }

private:
  Eigen::SparseMatrix<double> m_K;
  Eigen::VectorXd m_b;
  double m_noise;
  bool m_quadratic;
};

TEST(TwoLevelSolver, NewtonSolvesAQuadraticObjectiveWithOneIterativeSolve) {
  // Gradient noise of 1e-6 |b|: above Newton's goal (1e-8 |b|), far below √tol |b|. On a quadratic objective the
  // full CG step is the solution and the next iteration would only chase the noise.
  const Clamped beam = clamped_beam({10, 3, 3}, 11);
  const Eigen::VectorXd b = load(beam.K.rows());
  solve::LinearSolver direct(solve::LinearSolverKind::SUPERNODAL_LLT);
  ASSERT_TRUE(direct.factorize(beam.K));
  Eigen::VectorXd exact;
  ASSERT_TRUE(direct.solve(b, exact));
  for (const bool quadratic : {true, false}) {
    const NoisyQuadratic objective(beam.K, b, 1e-6, quadratic);
    solve::LinearSolver cg(solve::LinearSolverKind::TWO_LEVEL_CG);
    cg.set_coarse_space(beam.space);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
    const solve::SolveReport report = solve::newton(objective, x, {}, &cg);
    ASSERT_TRUE(report.converged()) << report.summary();
    EXPECT_GT(report.gradient_norm, 1e-8 * b.norm()) << report.summary(); // the noise floor, not the goal
    EXPECT_LT((x - exact).norm(), 1e-6 * exact.norm()) << "quadratic " << quadratic;
    if (quadratic) {
      EXPECT_EQ(report.iterations, 1) << report.summary();
      EXPECT_EQ(report.status, solve::SolveStatus::CONVERGED_STEP) << report.summary();
      EXPECT_EQ(cg.lagged_solves(), 1);
    } else {
      EXPECT_GT(report.iterations, 1) << report.summary(); // not known to be quadratic: it iterates on
    }
  }
  // A direct solve's next iteration is a cheap refinement: it is still taken on a quadratic objective.
  const NoisyQuadratic objective(beam.K, b, 1e-6, true);
  solve::LinearSolver cholmod(solve::LinearSolverKind::SUPERNODAL_LLT);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  solve::NewtonOptions options;
  options.lagged_factorization = false;
  const solve::SolveReport report = solve::newton(objective, x, options, &cholmod);
  EXPECT_TRUE(report.converged()) << report.summary();
  EXPECT_GT(report.iterations, 1) << report.summary();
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
