// /model, /samples, /elasticity, /analysis, /solver and /output of a scene file (loads and boundary conditions:
// mechanics_sections_loads.cpp).
#include <array>
#include <climits>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/parse_name.hpp"
#include "framesim/quadrature/gradient_mode.hpp"
#include "framesim/scenefile/edit_distance.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

/// The enum value whose to_string() is the string at `node`; otherwise an error listing every name, with a
/// suggestion (the same message as JsonNode::choice, for enums whose names live with the enum).
template <class Enum>
Enum read_named(const JsonNode& node, std::span<const Enum> values) {
  const std::string name = node.string();
  Enum out = values.front();
  if (parse_name<Enum>(name, values, out))
    return out;
  std::vector<std::string> names;
  std::string list;
  for (const Enum value : values) {
    names.emplace_back(to_string(value));
    list += (list.empty() ? "\"" : ", \"") + names.back() + "\"";
  }
  node.fail_value(fmt::format("unknown value; allowed: {}{}", list, did_you_mean(name, names)));
}

/// Reports the first of `keys` present in `node` as not applying here (`rule` says when it does).
void reject_keys(const JsonNode& node, std::initializer_list<std::string_view> keys, std::string_view rule) {
  for (const auto key : keys)
    if (const auto member = node.find(key))
      member->fail(rule);
}

double positive(const JsonNode& node, std::string_view rule) {
  const double v = node.number();
  node.require(v > 0.0, rule);
  return v;
}

double non_negative(const JsonNode& node, std::string_view rule) {
  const double v = node.number();
  node.require(v >= 0.0, rule);
  return v;
}

constexpr std::array<quadrature::SampleMode, 3> SAMPLE_MODES{
    quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION, quadrature::SampleMode::ELASTON};
constexpr std::array<solve::LinearSolverKind, 5> LINEAR_SOLVERS{
    solve::LinearSolverKind::AUTO, solve::LinearSolverKind::SIMPLICIAL_LDLT, solve::LinearSolverKind::SUPERNODAL_LLT,
    solve::LinearSolverKind::DENSE_LDLT, solve::LinearSolverKind::TWO_LEVEL_CG};

} // namespace

ModelSpec read_model(const JsonNode* node) {
  ModelSpec model;
  if (node == nullptr)
    return model;
  node->allow_keys(
      {"kind", "frame_type", "blending", "subdivision", "gauss_points", "coarsening", "coarse_offset", "condensation"});
  if (const auto kind = node->find("kind")) {
    const std::string name = kind->choice({"frames", "fem", "composite_fem"});
    model.kind = name == "fem"             ? ModelSpec::Kind::FEM
                 : name == "composite_fem" ? ModelSpec::Kind::COMPOSITE_FEM
                                           : ModelSpec::Kind::FRAMES;
  }
  if (const auto type = node->find("frame_type"))
    model.frame_type = kinematics::frame_type_from_name(type->choice({"affine", "quadratic"}), type->where());
  if (const auto blending = node->find("blending"))
    model.blending = blending->choice({"linear", "dual_quaternion"}) == "dual_quaternion"
                         ? ModelSpec::Blending::DUAL_QUATERNION
                         : ModelSpec::Blending::LINEAR;
  if (model.kind == ModelSpec::Kind::FRAMES)
    reject_keys(*node, {"subdivision", "gauss_points"}, "applies only with \"kind\": \"fem\" or \"composite_fem\"");
  if (model.kind != ModelSpec::Kind::COMPOSITE_FEM)
    reject_keys(*node, {"coarsening", "coarse_offset", "condensation"},
                "applies only with \"kind\": \"composite_fem\"");
  if (model.kind == ModelSpec::Kind::COMPOSITE_FEM)
    reject_keys(*node, {"subdivision"}, "applies only with \"kind\": \"fem\" (a composite brick holds whole voxels)");
  if (const auto subdivision = node->find("subdivision"))
    model.subdivision = static_cast<int>(subdivision->integer_in(1, 4));
  if (model.kind == ModelSpec::Kind::COMPOSITE_FEM) {
    model.gauss_points = 2;
    if (const auto gauss = node->find("gauss_points"))
      model.gauss_points = static_cast<int>(gauss->integer_in(1, 4));
    if (const auto c = node->find("coarsening"))
      model.coarsening = static_cast<int>(c->integer_in(1, 64));
    if (const auto offset = node->find("coarse_offset")) {
      const std::vector<JsonNode> entries = offset->elements();
      if (entries.size() != 3)
        offset->fail_value("expected an array of three whole numbers [i, j, k]");
      for (int a = 0; a < 3; ++a)
        model.coarse_offset[a] =
            static_cast<int>(entries[static_cast<std::size_t>(a)].integer_in(0, model.coarsening - 1));
    }
    if (const auto condensation = node->find("condensation"))
      model.condensation = condensation->boolean();
  } else if (const auto gauss = node->find("gauss_points")) {
    model.gauss_points = static_cast<int>(gauss->integer_in(2, 4));
  }
  return model;
}

std::string_view model_kind_name(ModelSpec::Kind kind) {
  switch (kind) {
  case ModelSpec::Kind::FEM:
    return "fem";
  case ModelSpec::Kind::COMPOSITE_FEM:
    return "composite_fem";
  case ModelSpec::Kind::FRAMES:
    break;
  }
  return "frames";
}

void read_samples(const JsonNode* node, const std::string& where, quadrature::SampleOptions& samples,
                  double& samples_per_frame) {
  samples = default_sample_options();
  samples.where = where;
  samples_per_frame = 0.0;
  if (node == nullptr) {
    quadrature::validate(samples);
    return;
  }
  node->allow_keys({"mode", "target", "target_per_frame", "fit_order", "lloyd_iterations", "gradients",
                    "influence_threshold", "max_influences"});
  if (const auto mode = node->find("mode"))
    samples.mode = read_named<quadrature::SampleMode>(*mode, SAMPLE_MODES);
  const std::string mode_name(quadrature::to_string(samples.mode));
  if (samples.mode != quadrature::SampleMode::ELASTON)
    reject_keys(*node, {"target", "target_per_frame", "lloyd_iterations"},
                fmt::format("applies only with \"mode\": \"elaston\" (this section has \"mode\": \"{}\")", mode_name));
  if (samples.mode == quadrature::SampleMode::VOXEL)
    reject_keys(*node, {"fit_order"},
                "applies only with \"mode\": \"region\" or \"elaston\" (voxel samples take the voxel's weights)");

  const auto target = node->find("target");
  const auto per_frame = node->find("target_per_frame");
  if (target && per_frame)
    per_frame->fail("give either \"target\" (total sample count) or \"target_per_frame\", not both");
  if (target)
    samples.target_count = static_cast<int>(target->integer_in(0, INT_MAX));
  if (per_frame)
    samples_per_frame = positive(*per_frame, "target_per_frame must be > 0 (samples per frame)");
  if (const auto order = node->find("fit_order"))
    samples.fit_order = static_cast<int>(order->integer_in(1, 2));
  if (const auto iterations = node->find("lloyd_iterations"))
    samples.lloyd_iterations = static_cast<int>(iterations->integer_in(0, 100'000));
  if (const auto gradients = node->find("gradients")) {
    const std::string name = gradients->choice({"smoothed", "fitted"});
    quadrature::parse_gradient_mode(name, samples.gradients);
  }
  if (const auto threshold = node->find("influence_threshold")) {
    const double t = threshold->number();
    threshold->require(t >= 0.0 && t < 1.0,
                       "influence_threshold must be in [0, 1) (an influence's reach over its sample; 0 keeps all)");
    samples.truncation.threshold = t;
  }
  if (const auto cap = node->find("max_influences"))
    samples.truncation.max_influences = static_cast<int>(cap->integer_in(0, 1024));
  quadrature::validate(samples);
}

ElasticitySpec read_elasticity(const JsonNode* node) {
  ElasticitySpec elasticity;
  if (node == nullptr)
    return elasticity;
  node->allow_keys(
      {"law", "project_psd", "moment_integration", "relaxation", "fine_element", "parts_per_frame", "rotation"});
  if (const auto law = node->find("law"))
    elasticity.law = read_named<constitutive::LawKind>(*law, constitutive::all_law_kinds());
  if (const auto projection = node->find("project_psd")) {
    if (projection->is_boolean())
      elasticity.project_psd =
          projection->boolean() ? ElasticitySpec::Projection::ALWAYS : ElasticitySpec::Projection::NEVER;
    else if (projection->value_text() == "\"auto\"")
      elasticity.project_psd = ElasticitySpec::Projection::AUTO;
    else
      projection->fail_value("expected true, false or \"auto\"");
  }
  if (const auto moments = node->find("moment_integration"))
    elasticity.moment_integration = moments->boolean();
  if (const auto relaxation = node->find("relaxation")) {
    elasticity.relaxation.where = relaxation->where();
    using Mode = ElasticitySpec::Relaxation::Mode;
    if (relaxation->is_boolean())
      elasticity.relaxation.mode = relaxation->boolean() ? Mode::ON : Mode::OFF;
    else if (relaxation->value_text() == "\"auto\"")
      elasticity.relaxation.mode = Mode::AUTO;
    else
      relaxation->fail_value("expected true, false or \"auto\"");
  }
  if (const auto element = node->find("fine_element")) {
    elasticity.relaxation.element_where = element->where();
    using Element = ElasticitySpec::Relaxation::Element;
    const std::string text = element->value_text();
    if (text == "\"auto\"")
      elasticity.relaxation.element = Element::AUTO;
    else if (text == "\"hex8\"")
      elasticity.relaxation.element = Element::HEX8;
    else if (text == "\"hex20\"")
      elasticity.relaxation.element = Element::HEX20;
    else
      element->fail_value("expected \"auto\", \"hex8\" or \"hex20\"");
  }
  if (const auto parts = node->find("parts_per_frame"))
    elasticity.relaxation.parts_per_frame = static_cast<int>(parts->integer_in(1, 64));
  if (const auto rotation = node->find("rotation")) {
    using Rotation = ElasticitySpec::Rotation;
    const std::string text = rotation->value_text();
    if (text == "\"sample\"")
      elasticity.rotation = Rotation::SAMPLE;
    else if (text == "\"point\"")
      elasticity.rotation = Rotation::POINT;
    else
      rotation->fail_value("expected \"point\" or \"sample\"");
    if (elasticity.rotation == Rotation::SAMPLE && elasticity.law != constitutive::LawKind::COROTATIONAL)
      rotation->fail_value("\"sample\" needs /elasticity/law \"corotational\" (the other laws have no rotation to "
                           "share)");
  }
  return elasticity;
}

AnalysisSpec read_analysis(const JsonNode* node) {
  AnalysisSpec analysis;
  if (node == nullptr)
    return analysis;
  node->allow_keys({"type", "steps", "time_step", "mass", "damping", "start", "accept_iteration_cap"});
  if (const auto type = node->find("type"))
    analysis.kind =
        type->choice({"static", "dynamic"}) == "dynamic" ? AnalysisSpec::Kind::DYNAMIC : AnalysisSpec::Kind::STATIC;
  const bool dynamic = analysis.kind == AnalysisSpec::Kind::DYNAMIC;
  if (!dynamic)
    reject_keys(*node, {"mass", "damping", "start"},
                "applies only with \"type\": \"dynamic\" (a static analysis has no inertia)");

  if (const auto steps = node->find("steps"))
    analysis.steps = static_cast<int>(steps->integer_in(1, 10'000'000));
  analysis.time_step = dynamic ? 0.01 : 1.0;
  if (const auto dt = node->find("time_step"))
    analysis.time_step = positive(*dt, "time_step must be > 0 s");
  if (const auto mass = node->find("mass"))
    analysis.mass = mass->choice({"consistent", "lumped"}) == "lumped" ? energy::MassLumping::BLOCK
                                                                       : energy::MassLumping::CONSISTENT;
  if (const auto damping = node->find("damping")) {
    damping->allow_keys({"mass", "stiffness"});
    if (const auto alpha = damping->find("mass"))
      analysis.damping_mass = non_negative(*alpha, "Rayleigh mass damping must be >= 0 (1/s)");
    if (const auto beta = damping->find("stiffness"))
      analysis.damping_stiffness = non_negative(*beta, "Rayleigh stiffness damping must be >= 0 (s)");
  }
  if (const auto start = node->find("start"))
    analysis.start = start->choice({"inertial", "previous"}) == "previous" ? AnalysisSpec::Start::PREVIOUS
                                                                           : AnalysisSpec::Start::INERTIAL;
  analysis.accept_iteration_cap = node->boolean_or("accept_iteration_cap", analysis.accept_iteration_cap);
  return analysis;
}

solve::NewtonOptions read_solver(const JsonNode* node) {
  solve::NewtonOptions solver;
  if (node == nullptr)
    return solver;
  node->allow_keys({"max_iterations", "gradient_tolerance", "step_tolerance", "linear_solver", "max_line_search_steps",
                    "lagged_factorization", "hessian_products"});
  solver.lagged_factorization = node->boolean_or("lagged_factorization", solver.lagged_factorization);
  solver.hessian_products = node->boolean_or("hessian_products", solver.hessian_products);
  if (const auto iterations = node->find("max_iterations"))
    solver.max_iterations = static_cast<int>(iterations->integer_in(1, 10'000));
  if (const auto tolerance = node->find("gradient_tolerance"))
    solver.gradient_tolerance = positive(*tolerance, "gradient_tolerance must be > 0 (relative)");
  if (const auto tolerance = node->find("step_tolerance"))
    solver.step_tolerance = positive(*tolerance, "step_tolerance must be > 0 (relative)");
  if (const auto kind = node->find("linear_solver"))
    solver.linear_solver = read_named<solve::LinearSolverKind>(*kind, LINEAR_SOLVERS);
  if (const auto steps = node->find("max_line_search_steps"))
    solver.max_line_search_steps = static_cast<int>(steps->integer_in(1, 1000));
  return solver;
}

OutputSpec read_output(const JsonNode* node, std::span<const material::MaterialShape> shapes,
                       const std::filesystem::path& directory) {
  OutputSpec output;
  const auto default_meshes = [&] {
    for (std::size_t i = 0; i < shapes.size(); ++i)
      if (const auto* solid = std::get_if<material::MeshSolid>(&shapes[i].shape.variant()))
        output.meshes.push_back(
            {shapes[i].name.empty() ? fmt::format("mesh_{}", i) : shapes[i].name, solid->mesh, false, shapes[i].where});
  };
  if (node == nullptr) {
    default_meshes();
    return output;
  }
  node->allow_keys({"every", "probes", "surface", "frames", "samples", "meshes", "compression"});
  if (const auto compression = node->find("compression")) {
    const std::string text = compression->value_text();
    if (text == "\"none\"")
      output.compression = io::VtkCompression::NONE;
    else if (text == "\"zlib\"")
      output.compression = io::VtkCompression::ZLIB;
    else
      compression->fail_value("expected \"none\" or \"zlib\"");
  }
  if (const auto meshes = node->find("meshes")) {
    const auto items = meshes->elements();
    for (std::size_t i = 0; i < items.size(); ++i) {
      const JsonNode& item = items[i];
      OutputMeshSpec mesh;
      mesh.where = item.where();
      if (const auto shape = item.find("shape")) {
        item.allow_keys({"shape", "name", "obj"});
        const std::string wanted = shape->string();
        for (const auto& s : shapes)
          if (s.name == wanted)
            if (const auto* solid = std::get_if<material::MeshSolid>(&s.shape.variant()))
              mesh.mesh = solid->mesh;
        if (!mesh.mesh)
          shape->fail_value("no mesh shape has this name");
        mesh.name = item.string_or("name", wanted);
      } else {
        item.allow_keys({"file", "scale", "rotation", "translation", "name", "obj"});
        mesh.mesh = read_placed_mesh(item, directory);
        mesh.name = item.string_or("name", std::filesystem::path(item.at("file").string()).stem().string());
      }
      // The name is a folder of the results (NAME/, NAME.pvd): one plain name, not one of the built-in series.
      const bool valid_name = !mesh.name.empty() && mesh.name.find_first_of("/\\") == std::string::npos &&
                              mesh.name != "." && mesh.name != "..";
      if (!valid_name)
        (item.has("name") ? item.at("name") : item)
            .fail_value(
                fmt::format("mesh name \"{}\" must be non-empty, without slashes, not \".\" or \"..\"", mesh.name));
      for (const char* series : {"surface", "frames", "samples", "contact", "obstacles"})
        if (mesh.name == series)
          (item.has("name") ? item.at("name") : item)
              .fail_value(
                  fmt::format("mesh name \"{}\" is the name of a built-in result series; choose another", mesh.name));
      for (const auto& other : output.meshes)
        if (other.name == mesh.name)
          item.fail_value(fmt::format("duplicate output mesh name \"{}\" (also {})", mesh.name, other.where));
      mesh.obj = item.boolean_or("obj", false);
      output.meshes.push_back(std::move(mesh));
    }
  } else {
    default_meshes();
  }
  if (const auto every = node->find("every"))
    output.every = static_cast<int>(every->integer_in(1, 10'000'000));
  if (const auto probes = node->find("probes")) {
    const auto items = probes->elements();
    for (std::size_t i = 0; i < items.size(); ++i) {
      items[i].allow_keys({"name", "point"});
      ProbeSpec probe;
      probe.name = items[i].string_or("name", fmt::format("probe_{}", i));
      if (const auto name = items[i].find("name"))
        name->require(!probe.name.empty(), "probe name must not be empty");
      probe.point = items[i].at("point").vector3();
      for (std::size_t j = 0; j < i; ++j)
        if (output.probes[j].name == probe.name) {
          const auto name = items[i].find("name");
          (name ? *name : items[i])
              .fail_value(fmt::format("duplicate probe name \"{}\" (also {}/{})", probe.name, probes->pointer(), j));
        }
      output.probes.push_back(std::move(probe));
    }
  }
  output.surface = node->boolean_or("surface", output.surface);
  output.frames = node->boolean_or("frames", output.frames);
  output.samples = node->boolean_or("samples", output.samples);
  return output;
}

} // namespace framesim::scenefile
