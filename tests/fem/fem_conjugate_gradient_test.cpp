// The reference FEM solved by preconditioned conjugate gradients ("solver": {"linear_solver": "cg"}): the same
// converged displacements as the direct solve, in one Newton iteration for the linear law; the solver's CG keys and
// their errors.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "fem/fem_cantilever.hpp"
#include "framesim/core/error.hpp"
#include "framesim/kinematics/rest_dofs.hpp"
#include "framesim/scenefile/scene.hpp"

namespace {

using framesim::testing::cantilever_scene;

struct FemSolve {
  Eigen::VectorXd q;
  Eigen::VectorXd rest;
  framesim::simulation::StepReport report;
};

FemSolve solve_cantilever(const nlohmann::json& solver) {
  nlohmann::json doc = cantilever_scene(0.2, 0.3);
  doc["model"] = {{"kind", "fem"}};
  doc["solver"] = solver;
  const framesim::scenefile::Scene scene = framesim::scenefile::parse_scene(doc.dump(), "fem_cg.json");
  const framesim::model::Precomputation pre = framesim::pipeline::precompute(scene, /*frames=*/false);
  framesim::simulation::Simulation sim(scene, pre);
  FemSolve out;
  out.report = sim.step();
  out.q = sim.q();
  out.rest = framesim::kinematics::rest_dofs(framesim::kinematics::FrameType::NODE, sim.mesh().nodes);
  return out;
}

std::string scene_error(const nlohmann::json& solver) {
  nlohmann::json doc = cantilever_scene(0.2, 0.3);
  doc["model"] = {{"kind", "fem"}};
  doc["solver"] = solver;
  try {
    (void)framesim::scenefile::parse_scene(doc.dump(), "fem_cg.json");
  } catch (const framesim::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << solver.dump();
  return {};
}

} // namespace

TEST(FemConjugateGradient, BothPreconditionersGiveTheDirectSolution) {
  const FemSolve direct = solve_cantilever({{"linear_solver", "cholmod"}});
  ASSERT_TRUE(direct.report.ok());
  const Eigen::VectorXd u_direct = direct.q - direct.rest;
  for (const char* preconditioner : {"incomplete_cholesky", "block_jacobi"}) {
    SCOPED_TRACE(preconditioner);
    const FemSolve cg =
        solve_cantilever({{"linear_solver", "cg"}, {"cg_tolerance", 1e-12}, {"cg_preconditioner", preconditioner}});
    ASSERT_TRUE(cg.report.ok());
    // A linear law: the first Newton step solves K u = f to the CG tolerance, which is far below the gradient
    // tolerance, so Newton converges after it like the direct solve does.
    EXPECT_LE(cg.report.solve.iterations, direct.report.solve.iterations);
    const Eigen::VectorXd u = cg.q - cg.rest;
    EXPECT_LE((u - u_direct).norm(), 1e-7 * u_direct.norm());
  }
}

TEST(FemConjugateGradient, SolverKeysAreParsed) {
  const nlohmann::json solver = {{"linear_solver", "cg"},
                                 {"cg_tolerance", 1e-9},
                                 {"cg_max_iterations", 500},
                                 {"cg_preconditioner", "block_jacobi"}};
  nlohmann::json doc = cantilever_scene(0.2, 0.3);
  doc["solver"] = solver;
  const framesim::scenefile::Scene scene = framesim::scenefile::parse_scene(doc.dump(), "fem_cg.json");
  const framesim::solve::NewtonOptions& s = scene.simulation.solver;
  EXPECT_EQ(s.linear_solver, framesim::solve::LinearSolverKind::CONJUGATE_GRADIENT);
  EXPECT_EQ(s.conjugate_gradient.tolerance, 1e-9);
  EXPECT_EQ(s.conjugate_gradient.max_iterations, 500);
  EXPECT_EQ(s.conjugate_gradient.preconditioner, framesim::solve::Preconditioner::BLOCK_JACOBI);
  const framesim::solve::ConjugateGradientOptions defaults;
  const framesim::scenefile::Scene plain =
      framesim::scenefile::parse_scene(cantilever_scene(0.2, 0.3).dump(), "x.json");
  EXPECT_EQ(plain.simulation.solver.conjugate_gradient.tolerance, defaults.tolerance);
  EXPECT_EQ(plain.simulation.solver.conjugate_gradient.preconditioner, defaults.preconditioner);
}

TEST(FemConjugateGradient, BadSolverKeysNameTheKey) {
  EXPECT_NE(scene_error({{"cg_tolerance", 0}}).find("/solver/cg_tolerance = 0: cg_tolerance must be in (0, 1)"),
            std::string::npos);
  EXPECT_NE(scene_error({{"cg_tolerance", 1.5}}).find("/solver/cg_tolerance = 1.5"), std::string::npos);
  EXPECT_NE(scene_error({{"cg_max_iterations", 0}}).find("/solver/cg_max_iterations = 0: must be an integer in"),
            std::string::npos);
  const std::string bad = scene_error({{"cg_preconditioner", "ilu"}});
  EXPECT_NE(bad.find("/solver/cg_preconditioner = \"ilu\": unknown value; allowed: \"incomplete_cholesky\", "
                     "\"block_jacobi\""),
            std::string::npos)
      << bad;
  EXPECT_NE(
      scene_error({{"cg_tolerence", 1e-9}}).find("unknown key /solver/cg_tolerence; did you mean 'cg_tolerance'?"),
      std::string::npos);
}
