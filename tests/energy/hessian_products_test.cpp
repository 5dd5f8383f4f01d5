// Matrix-free Hessian products (EnergyTerm::add_hessian_times, Objective::hessian_times): equal to the assembled
// Hessian times a vector for every law, tangent and integration rule, the same bits on any number of threads, and
// Newton steps solved by CG on products that reach the same solution as the assembled ones.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <tuple>

#include <tbb/global_control.h>

#include "energy/energy_test_scenes.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/inertia_energy.hpp"
#include "framesim/energy/linear_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim {
namespace {

using constitutive::LawKind;
using kinematics::FrameType;

Eigen::VectorXd random_vector(std::uint64_t seed, Eigen::Index n) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
}

/// law, moment integration, reduced shear
class ElasticProducts : public ::testing::TestWithParam<std::tuple<LawKind, bool, bool>> {};

TEST_P(ElasticProducts, EqualTheAssembledHessianTimesAVector) {
  const auto [law, cubature, reduced_shear] = GetParam();
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (std::uint64_t seed : {3u, 17u}) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " law " << constitutive::to_string(law));
      const testing::RandomSamples scene = testing::samples_with_second_moments(seed, 14, 5, 3);
      energy::ElasticEnergyOptions options;
      options.law = law;
      options.moment_integration = cubature;
      options.reduced_shear = reduced_shear;
      const energy::ElasticEnergy energy(type, scene.frames, scene.samples, options);
      EXPECT_EQ(energy.hessian_products(), law != LawKind::LINEAR);
      // Large enough that the corotational and Neo-Hookean tangents are indefinite somewhere (the projection then
      // changes them); Mooney–Rivlin, defined for det F > 0 only, nearer to rest.
      const double noise = law == LawKind::MOONEY_RIVLIN ? 0.05 : 0.15;
      const Eigen::VectorXd q = testing::random_state(seed, type, scene.frames, noise);
      ASSERT_TRUE(std::isfinite(energy.value(q)));
      for (const solve::Tangent tangent : {solve::Tangent::CONFIGURED, solve::Tangent::PROJECTED}) {
        const Eigen::SparseMatrix<double> H = [&] {
          Eigen::SparseMatrix<double> pattern = energy.hessian_pattern();
          std::vector<std::int32_t> slots(static_cast<std::size_t>(pattern.nonZeros()));
          for (std::size_t k = 0; k < slots.size(); ++k)
            slots[k] = static_cast<std::int32_t>(k);
          energy.add_hessian_values(
              q, tangent, 1.0, slots,
              std::span<double>(pattern.valuePtr(), static_cast<std::size_t>(pattern.nonZeros())));
          return pattern;
        }();
        for (std::uint64_t v_seed = 0; v_seed < 3; ++v_seed) {
          const Eigen::VectorXd v = random_vector(seed * 13 + v_seed, energy.dof_count());
          const Eigen::VectorXd expected = H * v;
          Eigen::VectorXd out = Eigen::VectorXd::Constant(energy.dof_count(), 1.5); // it adds
          energy.add_hessian_times(q, tangent, 2.0, v, out);
          const Eigen::VectorXd got = (out.array() - 1.5).matrix() / 2.0;
          EXPECT_LE((got - expected).norm(), 1e-11 * expected.norm()) << "v " << v_seed;
        }
      }
    }
}

INSTANTIATE_TEST_SUITE_P(Laws, ElasticProducts,
                         ::testing::Values(std::tuple{LawKind::COROTATIONAL, false, false},
                                           std::tuple{LawKind::COROTATIONAL, true, false},
                                           std::tuple{LawKind::COROTATIONAL, true, true},
                                           std::tuple{LawKind::STABLE_NEO_HOOKEAN, true, false},
                                           std::tuple{LawKind::ST_VENANT_KIRCHHOFF, false, false},
                                           std::tuple{LawKind::MOONEY_RIVLIN, true, true},
                                           std::tuple{LawKind::LINEAR, true, false}));

TEST(ElasticProducts, AreTheSameBitsOnOneAndTwoThreads) {
  const testing::RandomSamples scene =
      testing::samples_with_second_moments(5, 600, 8, 4); // several chunks of the partition
  energy::ElasticEnergyOptions options;
  options.moment_integration = true;
  const energy::ElasticEnergy energy(FrameType::AFFINE, scene.frames, scene.samples, options);
  const Eigen::VectorXd q = testing::random_state(5, FrameType::AFFINE, scene.frames, 0.05);
  const Eigen::VectorXd v = random_vector(9, energy.dof_count());
  const auto product = [&](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    Eigen::VectorXd out = Eigen::VectorXd::Zero(energy.dof_count());
    energy.add_hessian_times(q, solve::Tangent::CONFIGURED, 1.0, v, out);
    return out;
  };
  const Eigen::VectorXd one = product(1);
  const Eigen::VectorXd two = product(2);
  EXPECT_EQ(one, two);
}

TEST(ElasticProducts, FollowTheStateTheyAreAskedAt) {
  // The tangents are kept per q: a product at another q must not reuse them.
  const testing::RandomSamples scene = testing::samples_with_second_moments(8, 20, 5, 3);
  const energy::ElasticEnergy energy(FrameType::AFFINE, scene.frames, scene.samples, {});
  const Eigen::VectorXd q1 = testing::random_state(1, FrameType::AFFINE, scene.frames, 0.1);
  const Eigen::VectorXd q2 = testing::random_state(2, FrameType::AFFINE, scene.frames, 0.1);
  const Eigen::VectorXd v = random_vector(4, energy.dof_count());
  Eigen::VectorXd a = Eigen::VectorXd::Zero(energy.dof_count());
  Eigen::VectorXd b = a;
  energy.add_hessian_times(q1, solve::Tangent::CONFIGURED, 1.0, v, a);
  energy.add_hessian_times(q2, solve::Tangent::CONFIGURED, 1.0, v, b);
  EXPECT_LE((a - energy.hessian(q1) * v).norm(), 1e-11 * a.norm());
  EXPECT_LE((b - energy.hessian(q2) * v).norm(), 1e-11 * b.norm());
  EXPECT_GT((a - b).norm(), 1e-3 * a.norm());
}

/// An implicit Euler step's objective on random samples: inertia (a diagonal mass), the elastic energy and a
/// constant load, with the first frame's DOFs fixed.
struct StepObjective {
  testing::RandomSamples scene = testing::samples_with_second_moments(21, 40, 6, 3);
  std::shared_ptr<energy::ElasticEnergy> elastic;
  std::shared_ptr<energy::InertiaEnergy> inertia;
  energy::TotalEnergy total{0};
  std::unique_ptr<energy::ReducedObjective> reduced;
  Eigen::VectorXd rest;

  explicit StepObjective(double load_scale) {
    energy::ElasticEnergyOptions options;
    options.moment_integration = true;
    elastic = std::make_shared<energy::ElasticEnergy>(FrameType::AFFINE, scene.frames, scene.samples, options);
    const Eigen::Index n = elastic->dof_count();
    Eigen::SparseMatrix<double> mass(n, n);
    mass.setIdentity();
    inertia = std::make_shared<energy::InertiaEnergy>(2.0 * mass, 0.01);
    rest = kinematics::rest_dofs(FrameType::AFFINE, scene.frames);
    inertia->set_x_tilde(rest);
    total = energy::TotalEnergy(n);
    total.add(elastic);
    total.add(inertia);
    total.add(std::make_shared<energy::LinearEnergy>(load_scale * random_vector(77, n)));
    const std::vector<std::int32_t> fixed{0};
    reduced = std::make_unique<energy::ReducedObjective>(
        total, energy::fixed_frame_mask(FrameType::AFFINE, static_cast<std::int32_t>(scene.frames.size()), fixed),
        rest);
  }
};

TEST(ReducedProducts, EqualTheReducedHessianTimesAVector) {
  StepObjective step(50.0);
  ASSERT_TRUE(step.total.hessian_products());
  ASSERT_TRUE(step.reduced->hessian_products());
  const Eigen::VectorXd q =
      step.reduced->to_reduced(testing::random_state(6, FrameType::AFFINE, step.scene.frames, 0.1));
  const Eigen::VectorXd v = random_vector(10, step.reduced->size());
  Eigen::VectorXd out;
  step.reduced->hessian_times(q, solve::Tangent::CONFIGURED, v, out);
  const Eigen::VectorXd expected = step.reduced->hessian(q) * v;
  EXPECT_LE((out - expected).norm(), 1e-11 * expected.norm());
  // A term without products (the default, through the assembled Hessian) turns them off for the sum.
  struct Assembled final : energy::EnergyTerm {
    Eigen::Index n;
    explicit Assembled(Eigen::Index size) : n(size) {}
    [[nodiscard]] Eigen::Index dof_count() const override { return n; }
    [[nodiscard]] double value(const Eigen::VectorXd& q) const override { return 0.5 * q.squaredNorm(); }
    [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override { return q; }
    [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
      Eigen::SparseMatrix<double> I(n, n);
      I.setIdentity();
      return I;
    }
  };
  step.total.add(std::make_shared<Assembled>(step.total.size()));
  EXPECT_FALSE(step.total.hessian_products());
  step.total.hessian_times(step.reduced->to_full(q), solve::Tangent::CONFIGURED,
                           step.reduced->to_full(Eigen::VectorXd::Zero(step.reduced->size())), out);
  EXPECT_EQ(out.size(), step.total.size());
}

TEST(NewtonProducts, ReachTheSameSolutionWithFewerFactorisations) {
  // A sequence of load steps (each starting at the last solution, like implicit steps): with products, the
  // factorisation of the first Hessian preconditions CG in the later iterations.
  const auto run = [](bool products, solve::LinearSolver& solver) {
    StepObjective step(0.0);
    solve::NewtonOptions options;
    options.gradient_tolerance = 1e-10;
    options.hessian_products = products;
    solve::NewtonWorkspace workspace;
    Eigen::VectorXd q = step.reduced->to_reduced(step.rest);
    std::vector<Eigen::VectorXd> solutions;
    for (int load = 1; load <= 6; ++load) {
      step.total.replace(2, std::make_shared<energy::LinearEnergy>(20.0 * load * random_vector(77, step.total.size())));
      const solve::SolveReport report = solve::newton(*step.reduced, q, options, &solver, &workspace);
      EXPECT_TRUE(report.converged()) << report.summary();
      solutions.push_back(q);
    }
    return solutions;
  };
  solve::LinearSolver assembled;
  solve::LinearSolver matrix_free;
  const std::vector<Eigen::VectorXd> a = run(false, assembled);
  const std::vector<Eigen::VectorXd> b = run(true, matrix_free);
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_LE((a[k] - b[k]).norm(), 1e-8 * a[k].norm()) << "load step " << k;
  EXPECT_EQ(assembled.lagged_solves(), 0); // 60 unknowns: no lagged CG on the assembled matrix
  EXPECT_GT(matrix_free.lagged_solves(), 0);
  EXPECT_LT(matrix_free.numeric_factorizations(), assembled.numeric_factorizations());
}

/// A dense SPD matrix as an operator, with a counter.
struct DenseOperator final : solve::LinearSolver::Operator {
  Eigen::MatrixXd A;
  mutable int products = 0;
  void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const override {
    ++products;
    out = A * v;
  }
};

TEST(SolvePreconditioned, ConvergesOnANearbyMatrixAndAsksForAFreshFactorisationOtherwise) {
  const Eigen::Index n = 60;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd B(n, n);
  for (Eigen::Index i = 0; i < B.size(); ++i)
    B.data()[i] = normal(rng);
  const Eigen::MatrixXd A0 = B * B.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  solve::LinearSolver solver;
  EXPECT_FALSE(solver.can_precondition(n)); // nothing factorised yet
  ASSERT_TRUE(solver.factorize(A0.sparseView()));
  EXPECT_TRUE(solver.can_precondition(n));
  EXPECT_FALSE(solver.can_precondition(n + 1));
  const Eigen::VectorXd b = random_vector(2, n);
  DenseOperator nearby;
  nearby.A = A0 + 0.01 * Eigen::MatrixXd::Identity(n, n) * A0.diagonal().mean();
  Eigen::VectorXd x;
  ASSERT_TRUE(solver.solve_preconditioned(nearby, b, x));
  EXPECT_TRUE(solver.last_solve_iterative());
  constexpr double TOLERANCE = 1.01 * solve::LinearSolver::PRODUCTS_TOLERANCE; // CG's recursive residual: ~exact
  EXPECT_LE((nearby.A * x - b).norm(), TOLERANCE * b.norm());
  EXPECT_EQ(solver.lagged_solves(), 1);
  EXPECT_TRUE(solver.can_precondition(n)); // a few iterations: the factorisation is still good
  // Indefinite: negative curvature, and a fresh factorisation is due.
  DenseOperator indefinite;
  indefinite.A = -A0;
  EXPECT_FALSE(solver.solve_preconditioned(indefinite, b, x));
  EXPECT_FALSE(solver.last_solve_iterative());
  EXPECT_FALSE(solver.can_precondition(n));
  const int factorisations = solver.numeric_factorizations();
  ASSERT_TRUE(solver.factorize(nearby.A.sparseView()));
  EXPECT_EQ(solver.numeric_factorizations(), factorisations + 1);
  EXPECT_TRUE(solver.can_precondition(n));
  // Far from the factorised matrix: too many iterations (or none converging) also asks for a fresh one.
  DenseOperator far; // D A D with D spread over e^0 … e^3: a wide preconditioned spectrum
  const Eigen::VectorXd D = Eigen::VectorXd::LinSpaced(n, 0.0, 3.0).array().exp();
  far.A = D.asDiagonal() * nearby.A * D.asDiagonal();
  const bool converged = solver.solve_preconditioned(far, b, x);
  if (converged) {
    EXPECT_LE((far.A * x - b).norm(), TOLERANCE * b.norm());
  }
  EXPECT_GT(far.products, solve::LinearSolver::PRODUCTS_REFRESH_ITERATIONS);
  EXPECT_FALSE(solver.can_precondition(n));
}

} // namespace
} // namespace framesim
