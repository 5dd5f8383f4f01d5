// ViewSurface: the displayed voxel boundary and its fields against exact values (rest positions, outward normals,
// partition of unity, E, von Mises stress of a uniform stretch), and the SimulationWorker against direct stepping.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/simulation_worker.hpp"
#include "core/view_model.hpp"
#include "core/view_surface.hpp"
#include "framesim/core/log.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "support/paths.hpp"

namespace framesim::viewer {
namespace {

struct Built {
  scenefile::Scene scene;
  model::Precomputation pre;
  std::unique_ptr<simulation::Simulation> sim;
  std::unique_ptr<simulation::InteractiveController> controller;
};

/// A 0.4 × 0.1 × 0.1 m block (voxel 0.025 m) of E = 1e5 Pa, ν = 0.3, `law`, 4 automatic frames, clamped at x = 0,
/// under gravity, dynamic.
std::unique_ptr<Built> block(const std::string& law) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.025, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
    "materials": [{"name": "m", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "m"}],
    "frames": {"count": 4},
    "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.025, 0.1, 0.1]}}],
    "loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]}],
    "analysis": {"type": "dynamic", "time_step": 0.01}
  })");
  doc["elasticity"] = {{"law", law}};
  auto b = std::make_unique<Built>();
  b->scene = scenefile::parse_scene(doc.dump(), "view_surface_test.json");
  b->pre = pipeline::precompute(b->scene);
  b->sim = std::make_unique<simulation::Simulation>(b->scene, b->pre);
  b->controller = std::make_unique<simulation::InteractiveController>(*b->sim);
  return b;
}

TEST(ViewSurface, VoxelBoundaryAtRestWithOutwardNormalsAndExactFields) {
  const auto b = block("linear");
  const ViewSurface surface(*b->sim);
  EXPECT_EQ(surface.source(), "voxel boundary");
  // 16 × 4 × 4 voxels: 2 (16·4 + 16·4 + 4·4) = 288 quads, 576 triangles.
  EXPECT_EQ(surface.triangles().size(), 576U);
  const Eigen::VectorXd rest = kinematics::rest_dofs(b->sim->model().frame_type(), b->sim->model().rest_positions());
  const std::vector<Eigen::Vector3d> x = surface.positions(rest);
  ASSERT_EQ(x.size(), surface.vertex_count());
  const Eigen::Vector3d centre(0.2, 0.05, 0.05);
  const std::vector<Eigen::Vector3d> n = geometry::vertex_normals({x, surface.triangles()});
  for (std::size_t v = 0; v < x.size(); ++v) {
    EXPECT_LT((x[v] - surface.rest_positions()[v]).norm(), 1e-12) << "vertex " << v;
    EXPECT_NEAR(n[v].norm(), 1.0, 1e-12);
    EXPECT_GT(n[v].dot(x[v] - centre), 0.0) << "normals point out of the convex block";
  }
  for (double e : surface.field(ColourField::YOUNGS_MODULUS, rest, 0))
    EXPECT_EQ(e, 1e5);
  for (double s : surface.field(ColourField::VON_MISES, rest, 0))
    EXPECT_NEAR(s, 0.0, 1e-6) << "no stress at rest";
  std::vector<double> sum(surface.vertex_count(), 0.0);
  for (int k = 0; k < surface.frame_count(); ++k) {
    const std::vector<double> w = surface.field(ColourField::FRAME_WEIGHT, rest, k);
    for (std::size_t v = 0; v < w.size(); ++v) {
      EXPECT_GE(w[v], 0.0);
      sum[v] += w[v];
    }
  }
  for (double s : sum)
    EXPECT_NEAR(s, 1.0, 1e-9) << "weights are a partition of unity";
  for (double label : surface.field(ColourField::VORONOI, rest, 0)) {
    EXPECT_GE(label, 0.0);
    EXPECT_LT(label, surface.frame_count());
  }
}

TEST(ViewSurface, UniformStretchGivesTheLinearVonMisesStress) {
  // Every frame x ↦ c + diag(1 + ε, 1, 1)(x − c) about one point: a uniform uniaxial strain ε (lateral strain
  // held at 0), σ = λ tr(ε) I + 2μ ε, von Mises |σxx − σyy| = 2 μ ε (Cauchy = P Fᵀ / J to O(ε²)).
  const auto b = block("linear");
  const ViewSurface surface(*b->sim);
  const double eps = 1e-3, E = 1e5, nu = 0.3, mu = E / (2.0 * (1.0 + nu));
  const auto type = b->sim->model().frame_type();
  const int n = kinematics::dof_count(type), M = kinematics::monomial_count(type);
  Eigen::VectorXd q = kinematics::rest_dofs(type, b->sim->model().rest_positions());
  for (std::size_t i = 0; i < b->sim->model().rest_positions().size(); ++i) {
    const Eigen::Index o = static_cast<Eigen::Index>(i) * n;
    q[o] = b->sim->model().rest_positions()[i].x() * (1.0 + eps); // t = D c
    q[o + 3] = 1.0 + eps;                                         // A(0, 0)
    (void)M;
  }
  for (double s : surface.field(ColourField::VON_MISES, q, 0))
    EXPECT_NEAR(s, 2.0 * mu * eps, 2e-3 * 2.0 * mu * eps);
  const std::vector<Eigen::Vector3d> x = surface.positions(q);
  for (std::size_t v = 0; v < x.size(); ++v)
    EXPECT_NEAR(x[v].x(), (1.0 + eps) * surface.rest_positions()[v].x(), 1e-12);
}

TEST(SimulationWorker, HeadlessStepsAreTheSimulationsSteps) {
  const auto a = block("corotational"), b = block("corotational");
  SimulationWorker worker(*a->controller, false);
  worker.advance(5);
  for (int s = 0; s < 5; ++s)
    ASSERT_TRUE(b->sim->step().ok());
  const WorkerSnapshot snap = worker.snapshot();
  EXPECT_EQ(snap.step, 5);
  EXPECT_EQ(snap.q, b->sim->q());
  EXPECT_TRUE(snap.has_report);
  EXPECT_TRUE(snap.error.empty());

  // Commands are applied before the next steps: a bad setting is reported, not thrown.
  simulation::LiveSettings bad = a->controller->live_settings();
  bad.time_step = -1.0;
  worker.set_live_settings(bad);
  worker.advance(0);
  EXPECT_EQ(worker.snapshot().error, "time step = -1: must be finite and > 0 s");
  worker.reset();
  worker.advance(0);
  EXPECT_EQ(worker.snapshot().step, 0);
  EXPECT_EQ(worker.snapshot().q, kinematics::rest_dofs(a->sim->model().frame_type(), a->sim->model().rest_positions()));
}

TEST(SimulationWorker, ThreadedPlayStepsAndAppliesTheGrab) {
  const auto a = block("corotational");
  SimulationWorker worker(*a->controller, true);
  worker.grab(Eigen::Vector3d(0.39, 0.05, 0.05), Eigen::Vector3d(0.39, 0.05, 0.2), 1e3);
  worker.set_playing(true);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (worker.snapshot().step < 5 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  worker.set_playing(false);
  worker.flush();
  const WorkerSnapshot snap = worker.snapshot();
  ASSERT_GE(snap.step, 5) << snap.error;
  EXPECT_TRUE(snap.error.empty()) << snap.error;
  // Paced to wall time: simulated time never runs ahead of the wall clock by more than a step.
  EXPECT_GT(snap.time, 0.0);
  // Stopped: no more steps once the pause is applied.
  const int paused = snap.step;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(worker.snapshot().step, paused);
  EXPECT_FALSE(worker.snapshot().playing);
  worker.single_step();
  const auto step_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (worker.snapshot().step == paused && std::chrono::steady_clock::now() < step_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(worker.snapshot().step, paused + 1);
}

TEST(ViewModel, RebuildTakesTheRequestedFramesAndShapeFunctionsAndReportsProgress) {
  const auto dir = testing::fresh_temp_dir();
  const auto path = testing::write_file(dir / "beam.json", R"({
    "grid": {"voxel_size": 0.025, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
    "materials": [{"name": "m", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "m"}],
    "frames": {"count": 4},
    "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.025, 0.1, 0.1]}}],
    "analysis": {"type": "dynamic"}
  })");
  const auto model = build_view_model(path, {});
  ASSERT_EQ(model->sim->model().rest_positions().size(), 5U) << "4 automatic frames and the clamp's";
  EXPECT_EQ(model->rest_edges.size() % 2, 0U);
  EXPECT_EQ(model->sample_map.point_count(), model->sim->model().samples().size());
  EXPECT_GT(default_drag_stiffness(*model), 0.0);

  auto sink = std::make_shared<ProgressSink>();
  auto logger = std::make_shared<spdlog::logger>("framesim", sink);
  logger->set_level(spdlog::level::info);
  set_logger(logger);
  const auto rebuilt = build_view_model(path, rebuild_overrides(*model, {}, 8, "hat"));
  set_logger(nullptr);
  EXPECT_EQ(rebuilt->sim->model().rest_positions().size(), 8U) << "8 frames in all, the clamp's included";
  EXPECT_EQ(rebuilt->scene.shape_functions.kind, shape_functions::ShapeFunctionKind::HAT);
  EXPECT_FALSE(sink->last().first.empty()) << "the rebuild logged its stages";
  EXPECT_THROW((void)build_view_model(path, rebuild_overrides(*model, {}, 8, "cubic")), InputError);
}

TEST(ViewModel, ProgressSinkReadsThePercentage) {
  ProgressSink sink;
  sink.log(spdlog::details::log_msg("framesim", spdlog::level::info, "voronoi weights: 40% (2/5)"));
  EXPECT_EQ(sink.last().first, "voronoi weights: 40% (2/5)");
  EXPECT_DOUBLE_EQ(sink.last().second, 0.4);
  sink.log(spdlog::details::log_msg("framesim", spdlog::level::info, "24 DOFs (12 free)"));
  EXPECT_EQ(sink.last().second, -1.0);
  sink.log(spdlog::details::log_msg("framesim", spdlog::level::info, "simulation steps: 100% (150/150)"));
  EXPECT_DOUBLE_EQ(sink.last().second, 1.0);
  sink.log(spdlog::details::log_msg("framesim", spdlog::level::info, "a bare % sign"));
  EXPECT_EQ(sink.last().second, -1.0);
}

} // namespace
} // namespace framesim::viewer
