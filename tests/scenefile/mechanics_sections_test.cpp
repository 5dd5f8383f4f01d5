// The mechanics sections of a scene (model, samples, elasticity, analysis, solver, output): every key parsed with
// its unit, the defaults, and every kind of bad input. Loads and boundary conditions: mechanics_loads_test.cpp.
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "simulation/mechanics_test_util.hpp"
#include "support/paths.hpp"

namespace fs = framesim::scenefile;
using framesim::testing::minimal_scene;
using framesim::testing::scene_error;
using framesim::testing::with;
using nlohmann::json;

namespace {
fs::Scene parse(const json& j) {
  return framesim::testing::parse_scene_json(j);
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// Defaults

TEST(MechanicsDefaults, FoundationOnlySceneGetsTheHeaderDefaults) {
  const auto s = parse(minimal_scene()).simulation;
  // The best-measured configuration (docs/design/004-locking-study.md, 2026-12-16): quadratic frames, voxel samples
  // with smoothed gradients and one point each; region and elaston samples get the moment cubature.
  EXPECT_EQ(s.model.frame_type, framesim::kinematics::FrameType::QUADRATIC);
  EXPECT_EQ(s.samples.mode, framesim::quadrature::SampleMode::VOXEL);
  EXPECT_EQ(s.samples.gradients, framesim::quadrature::GradientMode::SMOOTHED);
  EXPECT_EQ(s.samples.target_count, 0);
  EXPECT_EQ(s.samples.fit_order, 2);
  EXPECT_EQ(s.samples.lloyd_iterations, 10);
  EXPECT_EQ(s.samples.where, "scene.json: /samples");
  EXPECT_EQ(s.samples_per_frame, 0.0);
  EXPECT_EQ(s.elasticity.law, framesim::constitutive::LawKind::COROTATIONAL);
  EXPECT_EQ(s.elasticity.project_psd, framesim::scenefile::ElasticitySpec::Projection::AUTO);
  EXPECT_FALSE(s.elasticity.moment_integration.has_value());
  EXPECT_FALSE(s.elasticity.moment_integration_for(framesim::quadrature::SampleMode::VOXEL));
  EXPECT_TRUE(s.elasticity.moment_integration_for(framesim::quadrature::SampleMode::REGION));
  EXPECT_TRUE(s.elasticity.moment_integration_for(framesim::quadrature::SampleMode::ELASTON));
  EXPECT_TRUE(s.loads.empty());
  EXPECT_TRUE(s.boundary_conditions.empty());
  EXPECT_EQ(s.analysis.kind, fs::AnalysisSpec::Kind::STATIC);
  EXPECT_EQ(s.analysis.steps, 1);
  EXPECT_EQ(s.analysis.time_step, 1.0);
  EXPECT_EQ(s.analysis.mass, framesim::energy::MassLumping::CONSISTENT);
  EXPECT_EQ(s.analysis.damping_mass, 0.0);
  EXPECT_EQ(s.analysis.damping_stiffness, 0.0);
  const framesim::solve::NewtonOptions newton;
  EXPECT_EQ(s.solver.max_iterations, newton.max_iterations);
  EXPECT_EQ(s.solver.gradient_tolerance, newton.gradient_tolerance);
  EXPECT_EQ(s.solver.step_tolerance, newton.step_tolerance);
  EXPECT_EQ(s.solver.max_line_search_steps, newton.max_line_search_steps);
  EXPECT_EQ(s.solver.linear_solver, framesim::solve::LinearSolverKind::AUTO);
  EXPECT_EQ(s.output.every, 1);
  EXPECT_TRUE(s.output.probes.empty());
  EXPECT_TRUE(s.output.surface && s.output.frames && s.output.samples);
}

TEST(MechanicsDefaults, EmptySectionsGiveDefaultsToo) {
  json j = minimal_scene();
  for (const char* section : {"model", "samples", "elasticity", "analysis", "solver", "output"})
    j[section] = json::object();
  j["loads"] = json::array();
  j["boundary_conditions"] = json::array();
  const auto s = parse(j).simulation;
  EXPECT_EQ(s.samples.mode, framesim::quadrature::SampleMode::VOXEL);
  EXPECT_EQ(s.analysis.time_step, 1.0);
  EXPECT_EQ(s.output.every, 1);
}

// ---------------------------------------------------------------------------------------------------------------
// model, samples, elasticity

TEST(MechanicsModel, FrameType) {
  EXPECT_EQ(parse(with("model", {{"frame_type", "quadratic"}})).simulation.model.frame_type,
            framesim::kinematics::FrameType::QUADRATIC);
  EXPECT_EQ(parse(with("model", {{"frame_type", "affine"}})).simulation.model.frame_type,
            framesim::kinematics::FrameType::AFFINE);
  EXPECT_HAS(scene_error(with("model", {{"frame_type", "quadratc"}})),
             "scene.json: /model/frame_type = \"quadratc\": unknown value; allowed: \"affine\", \"quadratic\"; did "
             "you mean 'quadratic'?");
  EXPECT_HAS(scene_error(with("model", {{"type", "affine"}})), "unknown key /model/type");
}

TEST(MechanicsSamples, EveryKey) {
  const auto s =
      parse(with("samples", {{"mode", "elaston"}, {"target", 500}, {"fit_order", 1}, {"lloyd_iterations", 3}}))
          .simulation;
  EXPECT_EQ(s.samples.mode, framesim::quadrature::SampleMode::ELASTON);
  EXPECT_EQ(s.samples.target_count, 500);
  EXPECT_EQ(s.samples.fit_order, 1);
  EXPECT_EQ(s.samples.lloyd_iterations, 3);
  EXPECT_EQ(s.samples_per_frame, 0.0);

  const auto per_frame = parse(with("samples", {{"mode", "elaston"}, {"target_per_frame", 12.5}})).simulation;
  EXPECT_EQ(per_frame.samples_per_frame, 12.5);
  EXPECT_EQ(per_frame.samples.target_count, 0);

  const auto region_mode = parse(with("samples", {{"mode", "region"}, {"fit_order", 1}})).simulation;
  EXPECT_EQ(region_mode.samples.mode, framesim::quadrature::SampleMode::REGION);
  EXPECT_EQ(region_mode.samples.fit_order, 1);

  const auto fitted = parse(with("samples", {{"gradients", "fitted"}})).simulation;
  EXPECT_EQ(fitted.samples.gradients, framesim::quadrature::GradientMode::FITTED);
  EXPECT_FALSE(fitted.samples.truncation.active());

  const auto truncated =
      parse(with("samples", {{"mode", "elaston"}, {"influence_threshold", 0.02}, {"max_influences", 6}})).simulation;
  EXPECT_EQ(truncated.samples.truncation.threshold, 0.02);
  EXPECT_EQ(truncated.samples.truncation.max_influences, 6);
}

TEST(MechanicsSamples, Errors) {
  EXPECT_HAS(scene_error(with("samples", {{"mode", "elastons"}})),
             "/samples/mode = \"elastons\": unknown value; allowed: \"voxel\", \"region\", \"elaston\"; did you mean "
             "'elaston'?");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "elaston"}, {"target", 10}, {"target_per_frame", 2}})),
             "scene.json: /samples/target_per_frame: give either \"target\" (total sample count) or "
             "\"target_per_frame\", not both");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "elaston"}, {"target", -1}})),
             "/samples/target = -1: must be an integer in [0, 2147483647]");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "elaston"}, {"target", 2.5}})),
             "/samples/target = 2.5: expected an integer");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "elaston"}, {"target_per_frame", 0}})),
             "/samples/target_per_frame = 0: target_per_frame must be > 0");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "region"}, {"fit_order", 3}})),
             "/samples/fit_order = 3: must be an integer in [1, 2]");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "elaston"}, {"lloyd_iterations", -2}})),
             "/samples/lloyd_iterations = -2: must be an integer in [0, 100000]");
  // Keys of another mode.
  EXPECT_HAS(scene_error(with("samples", {{"target", 100}})),
             "scene.json: /samples/target: applies only with \"mode\": \"elaston\" (this section has \"mode\": "
             "\"voxel\")");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "region"}, {"lloyd_iterations", 2}})),
             "/samples/lloyd_iterations: applies only with \"mode\": \"elaston\"");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "voxel"}, {"fit_order", 1}})),
             "/samples/fit_order: applies only with \"mode\": ");
  EXPECT_HAS(scene_error(with("samples", {{"gradients", "exact"}})), "/samples/gradients");
  EXPECT_HAS(scene_error(with("samples", {{"influence_threshold", 1.0}})),
             "/samples/influence_threshold = 1.0: influence_threshold must be in [0, 1)");
  EXPECT_HAS(scene_error(with("samples", {{"influence_threshold", -0.1}})), "/samples/influence_threshold = -0.1");
  EXPECT_HAS(scene_error(with("samples", {{"max_influences", -1}})),
             "/samples/max_influences = -1: must be an integer in [0, 1024]");
  EXPECT_HAS(scene_error(with("samples", {{"mode", "elaston"}, {"targett", 5}})),
             "unknown key /samples/targett; did you mean 'target'?");
}

TEST(MechanicsElasticity, EveryLawAndFlag) {
  for (const auto law : framesim::constitutive::all_law_kinds()) {
    const auto e = parse(with("elasticity", {{"law", std::string(framesim::constitutive::to_string(law))}}));
    EXPECT_EQ(e.simulation.elasticity.law, law);
  }
  const auto e = parse(with("elasticity", {{"law", "linear"}, {"project_psd", false}, {"moment_integration", false}}))
                     .simulation.elasticity;
  EXPECT_EQ(e.law, framesim::constitutive::LawKind::LINEAR);
  EXPECT_EQ(e.project_psd, framesim::scenefile::ElasticitySpec::Projection::NEVER);
  EXPECT_EQ(parse(with("elasticity", {{"project_psd", true}})).simulation.elasticity.project_psd,
            framesim::scenefile::ElasticitySpec::Projection::ALWAYS);
  EXPECT_EQ(parse(with("elasticity", {{"project_psd", "auto"}})).simulation.elasticity.project_psd,
            framesim::scenefile::ElasticitySpec::Projection::AUTO);
  EXPECT_EQ(e.moment_integration, std::optional<bool>(false));
  EXPECT_FALSE(e.moment_integration_for(framesim::quadrature::SampleMode::REGION));
  EXPECT_TRUE(parse(with("elasticity", {{"moment_integration", true}}))
                  .simulation.elasticity.moment_integration_for(framesim::quadrature::SampleMode::VOXEL));

  EXPECT_HAS(scene_error(with("elasticity", {{"law", "stable_neo_hooken"}})),
             "/elasticity/law = \"stable_neo_hooken\": unknown value; allowed: \"linear\", \"corotational\", "
             "\"st_venant_kirchhoff\", \"stable_neo_hookean\", \"mooney_rivlin\"; did you mean 'stable_neo_hookean'?");
  EXPECT_HAS(scene_error(with("elasticity", {{"law", 3}})), "/elasticity/law = 3: expected a string, got a number");
  EXPECT_HAS(scene_error(with("elasticity", {{"project_psd", 1}})),
             "/elasticity/project_psd = 1: expected true, false or \"auto\"");
  EXPECT_HAS(scene_error(with("elasticity", {{"project_psd", "always"}})),
             "/elasticity/project_psd = \"always\": expected true, false or \"auto\"");
  EXPECT_HAS(scene_error(with("elasticity", {{"projectpsd", true}})),
             "unknown key /elasticity/projectpsd; did you mean 'project_psd'?");
}

// ---------------------------------------------------------------------------------------------------------------
// analysis, solver, output

TEST(MechanicsAnalysis, StaticAndDynamic) {
  const auto st = parse(with("analysis", {{"type", "static"}, {"steps", 10}})).simulation.analysis;
  EXPECT_EQ(st.kind, fs::AnalysisSpec::Kind::STATIC);
  EXPECT_EQ(st.steps, 10);
  EXPECT_EQ(st.time_step, 1.0);

  const auto dy = parse(with("analysis", {{"type", "dynamic"}})).simulation.analysis;
  EXPECT_EQ(dy.kind, fs::AnalysisSpec::Kind::DYNAMIC);
  EXPECT_EQ(dy.time_step, 0.01) << "dynamic default";

  const auto full = parse(with("analysis", {{"type", "dynamic"},
                                            {"steps", 200},
                                            {"time_step", 0.005},
                                            {"mass", "lumped"},
                                            {"damping", {{"mass", 0.1}, {"stiffness", 1e-3}}}}))
                        .simulation.analysis;
  EXPECT_EQ(full.steps, 200);
  EXPECT_EQ(full.time_step, 0.005);
  EXPECT_EQ(full.mass, framesim::energy::MassLumping::BLOCK);
  EXPECT_EQ(full.damping_mass, 0.1);
  EXPECT_EQ(full.damping_stiffness, 1e-3);
  EXPECT_EQ(parse(with("analysis", {{"type", "dynamic"}, {"mass", "consistent"}})).simulation.analysis.mass,
            framesim::energy::MassLumping::CONSISTENT);
  EXPECT_EQ(dy.start, fs::AnalysisSpec::Start::INERTIAL) << "default start";
  EXPECT_FALSE(dy.accept_iteration_cap) << "default: a capped solve is rejected";
  const auto real_time =
      parse(with("analysis", {{"type", "dynamic"}, {"start", "previous"}, {"accept_iteration_cap", true}}))
          .simulation.analysis;
  EXPECT_EQ(real_time.start, fs::AnalysisSpec::Start::PREVIOUS);
  EXPECT_TRUE(real_time.accept_iteration_cap);
  EXPECT_TRUE(parse(with("analysis", {{"accept_iteration_cap", true}})).simulation.analysis.accept_iteration_cap)
      << "static load steps may take a fixed budget too";
}

TEST(MechanicsAnalysis, Errors) {
  EXPECT_HAS(scene_error(with("analysis", {{"type", "dynamc"}})),
             "/analysis/type = \"dynamc\": unknown value; allowed: \"static\", \"dynamic\"; did you mean 'dynamic'?");
  EXPECT_HAS(scene_error(with("analysis", {{"steps", 0}})), "/analysis/steps = 0: must be an integer in [1, 10000000]");
  EXPECT_HAS(scene_error(with("analysis", {{"steps", 10000001}})), "must be an integer in [1, 10000000]");
  EXPECT_HAS(scene_error(with("analysis", {{"time_step", 0}})), "/analysis/time_step = 0: time_step must be > 0 s");
  EXPECT_HAS(scene_error(with("analysis", {{"time_step", "1"}})), "/analysis/time_step = \"1\": expected a number");
  EXPECT_HAS(scene_error(with("analysis", {{"mass", "lumped"}})),
             "scene.json: /analysis/mass: applies only with \"type\": \"dynamic\"");
  EXPECT_HAS(scene_error(with("analysis", {{"type", "dynamic"}, {"mass", "diagonal"}})),
             "/analysis/mass = \"diagonal\": unknown value; allowed: \"consistent\", \"lumped\"");
  EXPECT_HAS(scene_error(with("analysis", {{"type", "dynamic"}, {"damping", {{"mass", -1}}}})),
             "/analysis/damping/mass = -1: Rayleigh mass damping must be >= 0");
  EXPECT_HAS(scene_error(with("analysis", {{"type", "dynamic"}, {"damping", {{"stiffness", -1}}}})),
             "/analysis/damping/stiffness = -1: Rayleigh stiffness damping must be >= 0");
  EXPECT_HAS(scene_error(with("analysis", {{"type", "dynamic"}, {"damping", {{"alpha", 1}}}})),
             "unknown key /analysis/damping/alpha");
  EXPECT_HAS(scene_error(with("analysis", {{"step", 3}})), "unknown key /analysis/step; did you mean 'steps'?");
  EXPECT_HAS(scene_error(with("analysis", {{"start", "previous"}})),
             "scene.json: /analysis/start: applies only with \"type\": \"dynamic\"");
  EXPECT_HAS(scene_error(with("analysis", {{"type", "dynamic"}, {"start", "inertia"}})),
             "/analysis/start = \"inertia\": unknown value; allowed: \"inertial\", \"previous\"");
  EXPECT_HAS(scene_error(with("analysis", {{"accept_iteration_cap", 1}})), "/analysis/accept_iteration_cap = 1");
}

TEST(MechanicsSolver, EveryKeyAndErrors) {
  const auto s = parse(with("solver", {{"max_iterations", 7},
                                       {"gradient_tolerance", 1e-6},
                                       {"step_tolerance", 1e-10},
                                       {"linear_solver", "simplicial_ldlt"},
                                       {"max_line_search_steps", 5},
                                       {"lagged_factorization", false},
                                       {"hessian_products", false}}))
                     .simulation.solver;
  EXPECT_FALSE(s.lagged_factorization);
  EXPECT_FALSE(s.hessian_products);
  EXPECT_TRUE(parse(with("solver", {{"max_iterations", 3}})).simulation.solver.hessian_products); // the default
  EXPECT_HAS(scene_error(with("solver", {{"hessian_products", "yes"}})), "/solver/hessian_products = \"yes\"");
  EXPECT_EQ(s.max_iterations, 7);
  EXPECT_EQ(s.gradient_tolerance, 1e-6);
  EXPECT_EQ(s.step_tolerance, 1e-10);
  EXPECT_EQ(s.linear_solver, framesim::solve::LinearSolverKind::SIMPLICIAL_LDLT);
  EXPECT_EQ(s.max_line_search_steps, 5);
  using framesim::solve::LinearSolverKind;
  for (const LinearSolverKind kind : {LinearSolverKind::AUTO, LinearSolverKind::SIMPLICIAL_LDLT,
                                      LinearSolverKind::SUPERNODAL_LLT, LinearSolverKind::DENSE_LDLT}) {
    const std::string name(framesim::solve::to_string(kind));
    EXPECT_EQ(parse(with("solver", {{"linear_solver", name}})).simulation.solver.linear_solver, kind) << name;
  }

  EXPECT_HAS(scene_error(with("solver", {{"max_iterations", 0}})),
             "/solver/max_iterations = 0: must be an integer in [1, 10000]");
  EXPECT_HAS(scene_error(with("solver", {{"gradient_tolerance", 0}})),
             "/solver/gradient_tolerance = 0: gradient_tolerance must be > 0");
  EXPECT_HAS(scene_error(with("solver", {{"step_tolerance", -1e-9}})),
             "/solver/step_tolerance = -1e-09: step_tolerance must be > 0");
  EXPECT_HAS(scene_error(with("solver", {{"linear_solver", "supernodal"}})),
             "/solver/linear_solver = \"supernodal\": unknown value; allowed: \"auto\", \"simplicial_ldlt\", "
             "\"cholmod\", \"dense_ldlt\"");
  EXPECT_HAS(scene_error(with("solver", {{"linear_solver", "dense_ldl"}})), "did you mean 'dense_ldlt'?");
  EXPECT_HAS(scene_error(with("solver", {{"max_line_search_steps", 0}})),
             "/solver/max_line_search_steps = 0: must be an integer in [1, 1000]");
  EXPECT_HAS(scene_error(with("solver", {{"max_iteration", 3}})),
             "unknown key /solver/max_iteration; did you mean 'max_iterations'?");
}

TEST(MechanicsOutput, CompressionKeyAndErrors) {
  EXPECT_EQ(parse(with("output", {{"every", 1}})).simulation.output.compression, framesim::io::VtkCompression::NONE);
  EXPECT_EQ(parse(with("output", {{"compression", "zlib"}})).simulation.output.compression,
            framesim::io::VtkCompression::ZLIB);
  EXPECT_EQ(parse(with("output", {{"compression", "none"}})).simulation.output.compression,
            framesim::io::VtkCompression::NONE);
  EXPECT_HAS(scene_error(with("output", {{"compression", "gzip"}})),
             "/output/compression = \"gzip\": expected \"none\" or \"zlib\"");
}

TEST(MechanicsOutput, EveryKeyAndErrors) {
  const auto o =
      parse(with("output", {{"every", 5},
                            {"probes", {{{"name", "tip"}, {"point", {1, 0.25, 0.25}}}, {{"point", {0.5, 0, 0}}}}},
                            {"surface", false},
                            {"frames", false},
                            {"samples", false}}))
          .simulation.output;
  EXPECT_EQ(o.every, 5);
  ASSERT_EQ(o.probes.size(), 2u);
  EXPECT_EQ(o.probes[0].name, "tip");
  EXPECT_EQ(o.probes[0].point, Eigen::Vector3d(1, 0.25, 0.25));
  EXPECT_EQ(o.probes[1].name, "probe_1");
  EXPECT_FALSE(o.surface || o.frames || o.samples);

  EXPECT_HAS(scene_error(with("output", {{"every", 0}})), "/output/every = 0: must be an integer in [1, 10000000]");
  EXPECT_HAS(
      scene_error(
          with("output", {{"probes", {{{"name", "a"}, {"point", {0, 0, 0}}}, {{"name", "a"}, {"point", {1, 0, 0}}}}}})),
      "/output/probes/1/name = \"a\": duplicate probe name \"a\" (also /output/probes/0)");
  EXPECT_HAS(scene_error(with("output", {{"probes", {{{"name", "a"}}}}})),
             "/output/probes/0: missing required key 'point'");
  EXPECT_HAS(scene_error(with("output", {{"probes", {{{"point", {0, 0, 0}}, {"position", {0, 0, 0}}}}}})),
             "unknown key /output/probes/0/position");
  EXPECT_HAS(scene_error(with("output", {{"surface", "yes"}})), "/output/surface = \"yes\": expected a boolean");
  EXPECT_HAS(scene_error(with("output", {{"sample", true}})), "unknown key /output/sample; did you mean 'samples'?");
}

TEST(MechanicsTopLevel, UnknownSectionSuggestsTheClosest) {
  EXPECT_HAS(scene_error(with("boundary_condition", json::array())),
             "unknown key /boundary_condition; did you mean 'boundary_conditions'?");
  EXPECT_HAS(scene_error(with("load", json::array())), "unknown key /load; did you mean 'loads'?");
}

// ---------------------------------------------------------------------------------------------------------------
// The complete example of docs/scene-format.md

TEST(MechanicsRoundTrip, DocumentedExample) {
  std::ifstream in(framesim::testing::source_dir() / "docs" / "scene-format.md");
  ASSERT_TRUE(in) << "docs/scene-format.md";
  std::ostringstream text;
  text << in.rdbuf();
  const std::string page = text.str();
  // The ```json block that holds "model".
  const auto model = page.find("\"model\": {");
  ASSERT_NE(model, std::string::npos);
  const auto begin = page.rfind("```json", model);
  const auto end = page.find("```", model);
  ASSERT_TRUE(begin != std::string::npos && end != std::string::npos);
  const json sections = json::parse(page.substr(begin + 7, end - begin - 7));

  json j = minimal_scene();
  j.update(sections);
  const auto scene = parse(j);
  const auto& s = scene.simulation;
  EXPECT_EQ(s.model.frame_type, framesim::kinematics::FrameType::QUADRATIC);
  EXPECT_EQ(s.samples.mode, framesim::quadrature::SampleMode::ELASTON);
  EXPECT_EQ(s.samples_per_frame, 20.0);
  EXPECT_EQ(s.samples.lloyd_iterations, 5);
  EXPECT_EQ(s.elasticity.law, framesim::constitutive::LawKind::STABLE_NEO_HOOKEAN);
  ASSERT_EQ(s.loads.size(), 5u);
  EXPECT_EQ(s.loads[0].name, "weight");
  EXPECT_EQ(s.loads[1].name, "load_1");
  EXPECT_EQ(s.loads[2].face_axis, 2);
  ASSERT_EQ(s.boundary_conditions.size(), 3u);
  EXPECT_EQ(s.boundary_conditions[0].frame, "root_frame");
  EXPECT_EQ(s.boundary_conditions[1].method, fs::ConstraintMethod::PENALTY);
  EXPECT_DOUBLE_EQ(s.boundary_conditions[1].angle, std::numbers::pi / 6);
  EXPECT_EQ(s.boundary_conditions[2].frames, std::vector<std::string>{"auto_0"});
  ASSERT_EQ(scene.user_frames.size(), 1u);
  EXPECT_EQ(scene.user_frames[0].name, "root_frame");
  EXPECT_EQ(s.analysis.kind, fs::AnalysisSpec::Kind::DYNAMIC);
  EXPECT_EQ(s.analysis.steps, 100);
  EXPECT_EQ(s.analysis.mass, framesim::energy::MassLumping::BLOCK);
  EXPECT_EQ(s.analysis.damping_stiffness, 0.001);
  EXPECT_EQ(s.solver.linear_solver, framesim::solve::LinearSolverKind::SUPERNODAL_LLT);
  EXPECT_EQ(s.solver.max_line_search_steps, 20);
  EXPECT_EQ(s.output.every, 10);
  ASSERT_EQ(s.output.probes.size(), 1u);
  EXPECT_FALSE(s.output.samples);
}
