// Simulation: building the samples, energy terms and constraints of a scene.
#include "framesim/simulation/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <tbb/task_group.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/energy/gravity_energy.hpp"
#include "framesim/energy/mass_matrix.hpp"
#include "framesim/energy/point_force_energy.hpp"
#include "framesim/energy/region_force_energy.hpp"
#include "framesim/fem/fem_discretization.hpp"
#include "framesim/geometry/boundary_surface.hpp"
#include "framesim/kinematics/rest_dofs.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/cubature_selection.hpp"
#include "framesim/simulation/contact_model.hpp"

namespace framesim::simulation {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Penalty stiffness per unit mass (1/s²) when the scene gives none: the springs of a voxel are PENALTY_RATIO
/// times as stiff as the voxel's own axial stiffness E·h (k ρ h³ = ratio · E h), so the held points drift by
/// about 1/ratio of the strain the neighbouring material sees. docs/design/005-boundary-conditions.md measures it.
constexpr double PENALTY_RATIO = 1e4;

} // namespace

Simulation::Simulation(const scenefile::Scene& scene, const model::Precomputation& pre)
    : m_scene(&scene), m_pre(&pre), m_type(scene.simulation.model.frame_type),
      m_solver(scene.simulation.solver.linear_solver) {
  const scenefile::SimulationSpec& spec = scene.simulation;
  const auto start = std::chrono::steady_clock::now();
  energy::ElasticEnergyOptions elastic;
  elastic.law = spec.elasticity.law;
  elastic.project_psd = spec.elasticity.project_psd == scenefile::ElasticitySpec::Projection::ALWAYS;
  elastic.moment_integration = spec.elasticity.moment_integration_for(spec.samples.mode);
  if (is_fem()) {
    // The reference FEM: nodes are NODE "frames", Gauss points are samples (fem/fem_discretization.hpp).
    if (spec.analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC && spec.analysis.mass != energy::MassLumping::CONSISTENT)
      throw InputError(fmt::format("{}: /analysis/mass: the FEM needs \"consistent\" mass (row sums of the 20-node "
                                   "hexahedron's mass matrix are negative at its corners, so it has no lumped form)",
                                   scene.file.string()));
    m_mesh = std::make_unique<fem::HexMesh>(fem::build_hex_mesh(pre.material, spec.model.subdivision));
    m_type = kinematics::FrameType::NODE;
    m_frame_positions = m_mesh->nodes;
    m_samples = fem::gauss_samples(*m_mesh, pre.material, spec.model.gauss_points);
    m_mass_points = fem::fem_mass_points(*m_mesh, pre.material, spec.model.gauss_points);
    build_mass();
    elastic.moment_integration = false; // every Gauss point is a point
    m_timings.push_back({"mesh", seconds_since(start)});
    logger().info("FEM: {} 20-node hexahedra ({} per voxel), {} nodes, {} Gauss points", m_mesh->elements.size(),
                  spec.model.subdivision * spec.model.subdivision * spec.model.subdivision, m_mesh->nodes.size(),
                  m_samples.size());
  } else {
    FRAMESIM_CHECK(!pre.shape_functions.frame_positions.empty(), "{}: the precomputation has no frames",
                   scene.file.string());
    m_evaluator = std::make_unique<shape_functions::ShapeFunctionEvaluator>(pre.shape_functions, pre.material);
    m_frame_positions = pre.shape_functions.frame_positions;
    quadrature::SampleOptions sample_options = spec.samples;
    if (spec.samples_per_frame > 0.0)
      sample_options.target_count =
          static_cast<int>(std::lround(spec.samples_per_frame * static_cast<double>(m_frame_positions.size())));
    // The samples (elastons: Dijkstra propagations, mostly serial) and the mass (parallel over runs of voxels) do
    // not depend on each other: the samples are built in a task while this thread computes the mass, which
    // keeps both cores busy (the Performance issue's 2-thread precomputation). Same results in any order.
    tbb::task_group concurrent;
    concurrent.run([&] { m_samples = quadrature::build_samples(pre.material, pre.shape_functions, sample_options); });
    try {
      m_mass_points = energy::mass_points(pre.material, pre.shape_functions);
      build_mass();
    } catch (...) {
      concurrent.wait();
      throw;
    }
    concurrent.wait(); // rethrows what build_samples threw
    if (!spec.elasticity.moment_integration.has_value() && m_samples.mode == quadrature::SampleMode::VOXEL) {
      elastic.sample_cubature = quadrature::cubature_samples(m_samples.samples, pre.shape_functions);
      const auto n = std::count(elastic.sample_cubature.begin(), elastic.sample_cubature.end(), std::uint8_t{1});
      logger().info("voxel samples: {} of {} take the moment cubature (their frame's cell has fewer than {} voxels)", n,
                    m_samples.size(), quadrature::ONE_POINT_MIN_CELL_VOXELS);
    }
    m_timings.push_back({"samples", seconds_since(start)});
    logger().info("{} samples ({} mode, {} regions, {} splits) for {} frames", m_samples.size(),
                  quadrature::to_string(m_samples.mode), m_samples.region_count, m_samples.splits,
                  m_frame_positions.size());
  }

  const auto assembly = std::chrono::steady_clock::now();
  m_elastic = std::make_shared<energy::ElasticEnergy>(m_type, m_frame_positions, m_samples.samples, elastic);
  m_total = std::make_shared<energy::TotalEnergy>(m_elastic->dof_count());
  m_elastic_term = m_total->add(m_elastic);
  m_live.time_step = spec.analysis.time_step;
  m_live.mass_damping = spec.analysis.damping_mass;
  m_rest = kinematics::rest_dofs(m_type, m_frame_positions);
  m_fixed.assign(static_cast<std::size_t>(m_rest.size()), 0);
  build_loads();
  build_boundary_conditions();
  build_dynamics();
  m_q = m_rest;
  m_v = Eigen::VectorXd::Zero(m_rest.size());
  apply_time(0.0, m_q);
  if (spec.contact.enabled())
    build_contact();
  m_reduced = std::make_unique<energy::ReducedObjective>(*m_total, m_fixed, m_q);
  m_timings.push_back({"assembly", seconds_since(assembly)});
  logger().info("{} DOFs ({} free), {} energy terms", m_rest.size(), m_reduced->size(), m_total->term_count());
}

kinematics::PointInfluences Simulation::point_influences(const Eigen::Vector3d& point, const std::string& where) const {
  if (m_mesh) {
    if (const std::optional<fem::ElementPoint> located = fem::locate(*m_mesh, point))
      return {point, fem::fem_point_influences(*m_mesh, *located)};
  } else if (const shape_functions::PointShapeFunctions sf = m_evaluator->evaluate(point);
             sf.location != shape_functions::PointLocation::FAR_OUTSIDE) {
    return {point, sf.influences};
  }
  throw InputError(fmt::format("{}: point [{:g}, {:g}, {:g}] lies outside the object (more than one voxel from "
                               "any inside voxel centre)",
                               where, point.x(), point.y(), point.z()));
}

kinematics::PointInfluences Simulation::voxel_influences(std::int64_t voxel) const {
  const Eigen::Vector3d centre = m_pre->material.grid.centre(voxel);
  if (m_mesh)
    return point_influences(centre, "voxel centre");
  return {centre, m_pre->shape_functions.at(voxel)};
}

void Simulation::build_loads() {
  const scenefile::SimulationSpec& spec = m_scene->simulation;
  std::unique_ptr<geometry::BoundarySurface> surface;
  for (const scenefile::LoadSpec& load : spec.loads) {
    std::shared_ptr<const energy::EnergyTerm> term;
    switch (load.kind) {
    case scenefile::LoadSpec::Kind::GRAVITY:
      term =
          std::make_shared<energy::LinearEnergy>(energy::gravity_energy(m_mass_map, m_mass_points.masses, load.vector));
      break;
    case scenefile::LoadSpec::Kind::REGION_FORCE: {
      // The material whose voxel centres lie in the box (the FEM's mass points are Gauss points of those voxels).
      std::vector<std::uint8_t> selected(m_mass_points.size(), 0);
      for (std::size_t p = 0; p < selected.size(); ++p)
        selected[p] = load.box.contains(m_pre->material.grid.centre(m_mass_points.voxels[p])) ? 1 : 0;
      term = std::make_shared<energy::LinearEnergy>(energy::region_force_energy(
          m_mass_map, load.distribution == scenefile::LoadSpec::Distribution::MASS ? m_mass_points.masses : m_mass_points.volumes,
          selected, load.box, load.vector, load.where));
      break;
    }
    case scenefile::LoadSpec::Kind::TRACTION: {
      if (!surface)
        surface = std::make_unique<geometry::BoundarySurface>(
            geometry::boundary_surface(m_pre->material.grid, m_pre->material.inside));
      const int normal = 2 * load.face_axis + (load.face_sign > 0 ? 1 : 0);
      const geometry::VoxelGrid& grid = m_pre->material.grid;
      // Faces lie on voxel boundaries, often exactly on a flat region (min = max along the axis): a round-off
      // margin keeps a face at origin + n·h (which is not exactly representable) inside it.
      const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1e-9 * grid.spacing.maxCoeff());
      const Eigen::AlignedBox3d box(load.box.min() - margin, load.box.max() + margin);
      const double face_area = grid.voxel_volume() / grid.spacing[load.face_axis];
      std::vector<kinematics::PointInfluences> points;
      std::vector<Eigen::Vector3d> forces;
      if (m_mesh) {
        // Consistent nodal loads: every element face integrated with the element's Gauss rule.
        fem::FacePoints face_points = fem::boundary_face_points(
            *m_mesh, m_pre->material, load.face_axis, load.face_sign, box, m_scene->simulation.model.gauss_points);
        points = std::move(face_points.points);
        for (double area : face_points.areas)
          forces.push_back(area * load.vector);
      } else {
        for (std::size_t f = 0; f < surface->size(); ++f) {
          if (surface->quad_normal[f] != normal || !box.contains(surface->centre(f)))
            continue;
          const Eigen::Vector3d c = surface->centre(f);
          points.push_back({c, m_evaluator->evaluate(c).influences});
          forces.push_back(face_area * load.vector);
        }
      }
      if (points.empty())
        throw InputError(fmt::format("{}: no boundary face with outward normal {}{} has its centre in the region",
                                     load.where, load.face_sign > 0 ? '+' : '-', "xyz"[load.face_axis]));
      const kinematics::LinearMap map(m_type, m_frame_positions, points, kinematics::MapOrder::POINT);
      term = std::make_shared<energy::LinearEnergy>(map.points_transpose_times(forces));
      Eigen::Vector3d total = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& f : forces)
        total += f;
      logger().debug("{}: traction on {} points, total force [{:g}, {:g}, {:g}] N", load.where, points.size(),
                     total.x(), total.y(), total.z());
      break;
    }
    case scenefile::LoadSpec::Kind::POINT_FORCE:
      term = std::make_shared<energy::LinearEnergy>(
          energy::point_force_energy(m_type, m_frame_positions, point_influences(load.point, load.where), load.vector));
      break;
    case scenefile::LoadSpec::Kind::SPRING: {
      auto spring = std::make_shared<energy::DragSpringEnergy>(
          m_type, m_frame_positions, point_influences(load.point, load.where), load.stiffness);
      spring->set_target(load.target);
      m_springs.push_back(spring);
      term = spring;
      break;
    }
    }
    const std::size_t index = m_total->add(term, load.ramp.factor(0.0));
    m_ramped.push_back({index, load.ramp, load.kind == scenefile::LoadSpec::Kind::GRAVITY});
  }
}

void Simulation::build_boundary_conditions() {
  const scenefile::SimulationSpec& spec = m_scene->simulation;
  const auto& frames = m_pre->placement.frames;
  const int n = kinematics::dof_count(m_type);
  const auto fix_node = [&](std::int32_t node) {
    for (int d = 0; d < n; ++d)
      m_fixed[static_cast<std::size_t>(node * n + d)] = 1;
  };
  // FEM: the nodes of the voxels a user frame is sourced on (its region, or the voxel holding its point).
  const auto frame_nodes = [&](const std::string& name, const std::string& where) {
    for (const placement::FrameSource& source : m_scene->user_frames) {
      if (source.name != name)
        continue;
      if (source.kind == placement::FrameSource::Kind::REGION)
        return fem::nodes_of_voxels_in(*m_mesh, source.box);
      const std::optional<fem::ElementPoint> located = fem::locate(*m_mesh, source.point);
      if (!located)
        throw InputError(fmt::format("{}: frame '{}' lies outside the object", where, name));
      const Eigen::Vector3d c =
          m_pre->material.grid.centre(m_mesh->element_voxel[static_cast<std::size_t>(located->element)]);
      return fem::nodes_of_voxels_in(*m_mesh, Eigen::AlignedBox3d(c, c));
    }
    throw InputError(fmt::format("{}: no user frame named '{}' (a FEM model has only the scene's user frames; "
                                 "automatic frames do not exist in it)",
                                 where, name));
  };
  const auto frame_index = [&](const std::string& name, const std::string& where) {
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (frames[i].name == name)
        return static_cast<std::int32_t>(i);
    std::string names;
    for (const auto& f : frames)
      names += (names.empty() ? "" : ", ") + f.name;
    throw InputError(fmt::format("{}: no frame named '{}' (frames: {})", where, name, names));
  };
  const auto fix_frame = [&](std::int32_t frame) {
    for (int d = 0; d < n; ++d)
      m_fixed[static_cast<std::size_t>(frame * n + d)] = 1;
  };
  for (std::size_t b = 0; b < spec.boundary_conditions.size(); ++b) {
    const scenefile::BoundaryConditionSpec& bc = spec.boundary_conditions[b];
    if (bc.kind == scenefile::BoundaryConditionSpec::Kind::FIXED_FRAMES) {
      for (const std::string& name : bc.frames) {
        if (!m_mesh) {
          fix_frame(frame_index(name, bc.where));
          continue;
        }
        const std::vector<std::int32_t> nodes = frame_nodes(name, bc.where);
        if (nodes.empty())
          throw InputError(fmt::format("{}: frame '{}' holds no element of the FEM mesh", bc.where, name));
        for (std::int32_t node : nodes)
          fix_node(node);
      }
      continue;
    }
    Prescribed prescribed;
    prescribed.bc = b;
    if (bc.method == scenefile::ConstraintMethod::FRAME && m_mesh) {
      // The FEM analogue of a region frame: every node of the region's voxels follows the rigid motion.
      prescribed.nodes = fem::nodes_of_voxels_in(*m_mesh, bc.box);
      if (prescribed.nodes.empty())
        throw InputError(fmt::format("{}: the region holds no voxel centre of the object", bc.where));
      for (std::int32_t node : prescribed.nodes)
        fix_node(node);
    } else if (bc.method == scenefile::ConstraintMethod::FRAME) {
      prescribed.frame = frame_index(bc.frame, bc.where);
      fix_frame(prescribed.frame);
    } else {
      const geometry::VoxelGrid& grid = m_pre->material.grid;
      std::vector<kinematics::PointInfluences> points;
      std::vector<double> masses;
      double max_ratio = 0.0; // E / (ρ h²) over the held voxels
      const double h = grid.spacing.minCoeff();
      for (std::size_t p = 0; p < m_mass_points.size(); ++p) {
        // Selected by voxel centre, as the frame model's mass points are (the FEM's are Gauss points).
        if (!bc.box.contains(grid.centre(m_mass_points.voxels[p])))
          continue;
        points.push_back(m_mass_points.points[p]);
        masses.push_back(m_mass_points.masses[p]);
        const auto v = static_cast<std::size_t>(m_mass_points.voxels[p]);
        max_ratio = std::max(max_ratio, m_pre->material.youngs_modulus[v] / (m_pre->material.density[v] * h * h));
      }
      if (points.empty())
        throw InputError(fmt::format("{}: the region holds no voxel centre of the object", bc.where));
      const double k = bc.penalty > 0.0 ? bc.penalty : PENALTY_RATIO * max_ratio;
      kinematics::LinearMap map(m_type, m_frame_positions, points, kinematics::MapOrder::POINT);
      prescribed.penalty = std::make_shared<energy::PointTargetsEnergy>(std::move(map), masses, k);
      m_total->add(prescribed.penalty);
      logger().debug("{}: penalty on {} points, stiffness {:g} /s²", bc.where, points.size(), k);
    }
    m_prescribed.push_back(std::move(prescribed));
  }
}

void Simulation::build_mass() {
  m_mass_map = kinematics::LinearMap(m_type, m_frame_positions, m_mass_points.points, kinematics::MapOrder::POINT);
  if (m_scene->simulation.analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC)
    m_mass = energy::mass_matrix(m_mass_map, m_mass_points.masses, m_scene->simulation.analysis.mass);
}

void Simulation::build_dynamics() {
  const scenefile::AnalysisSpec& analysis = m_scene->simulation.analysis;
  if (analysis.kind != scenefile::AnalysisSpec::Kind::DYNAMIC) {
    if (analysis.damping_mass > 0.0 || analysis.damping_stiffness > 0.0)
      logger().warn("{}: damping is ignored by a static analysis", m_scene->file.string());
    return;
  }
  m_inertia = std::make_shared<energy::InertiaEnergy>(m_mass, analysis.time_step);
  m_total->add(m_inertia);
  // Rayleigh damping D = α M + β K as two quadratic terms, α M with weight 1/h and β K with weight s/h (s the
  // live stiffness scale), so that the viewer's sliders change weights, not matrices.
  if (analysis.damping_mass > 0.0)
    add_mass_damping();
  if (analysis.damping_stiffness > 0.0) {
    m_damping = std::make_shared<energy::QuadraticEnergy>(analysis.damping_stiffness * m_elastic->hessian(m_rest));
    m_damping_term = m_total->add(m_damping, 1.0 / analysis.time_step);
  }
}

void Simulation::add_mass_damping() {
  m_mass_damping = std::make_shared<energy::QuadraticEnergy>(m_mass);
  m_mass_damping_term = m_total->add(m_mass_damping, m_live.mass_damping / m_live.time_step);
}

std::vector<std::uint8_t> Simulation::fixed_frames() const {
  const int n = kinematics::dof_count(m_type);
  std::vector<std::uint8_t> out(m_frame_positions.size(), 0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    bool all = true;
    for (int d = 0; d < n; ++d)
      all = all && m_fixed[i * static_cast<std::size_t>(n) + static_cast<std::size_t>(d)] != 0;
    out[i] = all ? 1 : 0;
  }
  return out;
}

double Simulation::kinetic_energy() const {
  if (m_mass.rows() == 0)
    return 0.0;
  Eigen::VectorXd& Mv = m_work.mass_v; // a workspace: no allocation per step
  Mv.noalias() = m_mass * m_v;
  return 0.5 * m_v.dot(Mv);
}

double Simulation::max_penalty_violation() const {
  double worst = 0.0;
  for (const Prescribed& p : m_prescribed)
    if (p.penalty)
      worst = std::max(worst, p.penalty->max_violation(m_q));
  return worst;
}

std::size_t Simulation::add_drag_spring(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness) {
  auto spring = std::make_shared<energy::DragSpringEnergy>(m_type, m_frame_positions,
                                                           point_influences(point, "drag spring"), stiffness);
  spring->set_target(target);
  m_springs.push_back(spring);
  m_total->add(spring);
  return m_springs.size() - 1;
}

void Simulation::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  FRAMESIM_CHECK(q.size() == m_q.size() && v.size() == m_v.size(), "state sizes {} {} for {} DOFs", q.size(), v.size(),
                 m_q.size());
  m_q = q;
  m_q_previous.resize(0);
  m_v = v;
}

} // namespace framesim::simulation

namespace framesim::simulation {

void Simulation::build_contact() {
  m_contact = build_obstacle_contact(*this);
  m_contact->set_time(0.0);
  const std::vector<Eigen::Vector3d> x = m_contact->points().map.points(m_q);
  const std::vector<contact::ObstacleContact>& obstacles = m_contact->obstacles();
  for (std::size_t o = 0; o < obstacles.size(); ++o)
    for (std::size_t p = 0; p < x.size(); ++p) {
      const double d = obstacles[o].obstacle->distance(x[p], 0.0).value;
      if (!(d > 0.0))
        throw InputError(fmt::format("{}: the object starts inside obstacle \"{}\": collision point [{:g}, {:g}, "
                                     "{:g}] is at signed distance {:.3g} m (it must be > 0 at t = 0)",
                                     spec().contact.obstacles[o].where, spec().contact.obstacles[o].name, x[p].x(),
                                     x[p].y(), x[p].z(), d));
    }
  m_total->add(m_contact);
}

contact::ContactForces Simulation::contact_forces() const {
  FRAMESIM_CHECK(m_contact != nullptr, "contact_forces() of a scene without contact");
  return m_contact->forces(m_q);
}

} // namespace framesim::simulation
