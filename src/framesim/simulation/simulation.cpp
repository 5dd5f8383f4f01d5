// Simulation: building the samples, energy terms and constraints of a scene.
#include "framesim/simulation/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/energy/corotated_fine_load.hpp"
#include "framesim/energy/corotated_parts_energy.hpp"
#include "framesim/energy/dqs_point_load.hpp"
#include "framesim/energy/gravity_energy.hpp"
#include "framesim/energy/mass_matrix.hpp"
#include "framesim/energy/quadratic_energy.hpp"
#include "framesim/energy/region_force_energy.hpp"
#include "framesim/energy/relaxed_stiffness.hpp"
#include "framesim/energy/sample_parts.hpp"
#include "framesim/model/fem_fine_model.hpp"
#include "framesim/simulation/contact_model.hpp"

namespace framesim::simulation {

namespace {

/// Penalty stiffness per unit mass (1/s²) when the scene gives none: the springs of a voxel are PENALTY_RATIO
/// times as stiff as the voxel's own axial stiffness E·h (k ρ h³ = ratio · E h), so the held points drift by
/// about 1/ratio of the strain the neighbouring material sees. docs/design/005-boundary-conditions.md measures it.
constexpr double PENALTY_RATIO = 1e4;

} // namespace

Simulation::Simulation(const scenefile::Scene& scene, const model::Precomputation& pre)
    : m_scene(&scene), m_pre(&pre), m_model(model::make_model(scene, pre)), m_type(m_model->frame_type()),
      m_frame_positions(m_model->rest_positions()), m_solver(scene.simulation.solver.linear_solver) {
  const scenefile::SimulationSpec& spec = scene.simulation;
  m_timings = m_model->timings();
  const auto assembly = std::chrono::steady_clock::now();
  energy::ElasticEnergyOptions elastic;
  elastic.law = spec.elasticity.law;
  elastic.project_psd = spec.elasticity.project_psd == scenefile::ElasticitySpec::Projection::ALWAYS;
  elastic.moment_integration = spec.elasticity.moment_integration_for(spec.samples.mode);
  m_model->configure_elastic(elastic);
  for (const placement::FrameMotion motion : m_model->frame_motions())
    elastic.rigid_frames.push_back(motion == placement::FrameMotion::RIGID ? 1 : 0);
  configure_blending(elastic);
  build_mass();
  m_elastic_options = elastic;
  m_rest = m_model->rest_dofs();
  m_total = std::make_shared<energy::TotalEnergy>(m_rest.size());
  m_time_step = spec.analysis.time_step;
  m_mass_damping_alpha = spec.analysis.damping_mass;
  m_fixed.assign(static_cast<std::size_t>(m_rest.size()), 0);
  if (relaxation_wanted(elastic)) {
    // The relaxed stiffness depends on which frames are prescribed, and the loads on it.
    build_boundary_conditions();
    m_elastic = build_relaxed_elastic(elastic);
    m_elastic_term = m_total->add(m_elastic);
    build_loads();
  } else {
    if (std::optional<model::Model::ConstantStiffness> K = m_model->constant_stiffness(elastic)) {
      const auto centred = [this](auto term) -> std::shared_ptr<const energy::EnergyTerm> {
        term->set_centre(m_rest);
        return term;
      };
      m_elastic =
          K->elements
              ? centred(std::make_shared<energy::ElementQuadraticEnergy>(std::move(*K->elements), std::move(K->matrix)))
              : centred(std::make_shared<energy::QuadraticEnergy>(std::move(K->matrix)));
      m_constant_stiffness = true;
    } else if (!m_dqs_rigid.empty()) {
      build_blended_elastic(elastic);
    } else {
      const auto& samples = m_model->samples().samples;
      m_sample_elastic = std::make_shared<energy::ElasticEnergy>(m_type, m_frame_positions, samples, elastic);
      if (spec.elasticity.rotation_per_sample())
        m_elastic = std::make_shared<energy::CorotatedPartsEnergy>(
            m_type, m_rest, energy::sample_parts(*m_sample_elastic, m_frame_positions, samples), false);
      else
        m_elastic = m_sample_elastic;
    }
    m_elastic_term = m_total->add(m_elastic);
    build_loads();
    build_boundary_conditions();
  }
  build_dynamics();
  m_q = m_rest;
  m_v = Eigen::VectorXd::Zero(m_rest.size());
  apply_time(0.0, m_q);
  if (spec.contact.enabled())
    build_contact();
  if (const std::vector<placement::FrameMotion> motions = m_model->frame_motions(); !motions.empty())
    // The linear law's rigid motions are infinitesimal (energy::FrameCoordinates).
    m_coordinates = std::make_shared<energy::FrameCoordinates>(
        energy::FrameCoordinates::of_model(m_type, motions, spec.elasticity.law == constitutive::LawKind::LINEAR));
  m_reduced = std::make_unique<energy::ReducedObjective>(*m_total, m_fixed, m_q, m_coordinates);
  build_coarse_space();
  m_timings.push_back({"assembly", seconds_since(assembly)});
  logger().info("{} DOFs ({} free), {} energy terms", m_rest.size(), m_reduced->size(), m_total->term_count());
}

void Simulation::build_coarse_space() {
  using Kind = solve::LinearSolverKind;
  const Kind kind = m_scene->simulation.solver.linear_solver;
  if (kind != Kind::AUTO && kind != Kind::TWO_LEVEL_CG)
    return;
  if (kind == Kind::AUTO && m_reduced->size() < solve::LinearSolver::TWO_LEVEL_MIN_UNKNOWNS)
    return; // AUTO factorises systems this small
  std::optional<Eigen::SparseMatrix<double>> P = m_model->coarse_space();
  if (!P) {
    if (kind == Kind::TWO_LEVEL_CG)
      throw InputError(fmt::format("{}: /solver/linear_solver: \"two_level_cg\" needs a model with a coarse space "
                                   "(/model/kind \"fem\"; it is \"{}\")",
                                   m_scene->file.string(), scenefile::model_kind_name(m_scene->simulation.model.kind)));
    return;
  }
  // The free rows, and the coarse DOFs that keep an entry there, renumbered; the smoother's blocks are the free
  // DOFs of each carrier.
  const int per_frame = kinematics::dof_count(m_type);
  std::vector<Eigen::Index> row(m_fixed.size(), -1);
  solve::CoarseSpace space;
  Eigen::Index rows = 0;
  for (std::size_t d = 0; d < m_fixed.size(); ++d)
    if (m_fixed[d] == 0)
      row[d] = rows++;
  std::vector<Eigen::Index> column(static_cast<std::size_t>(P->cols()), -1);
  Eigen::Index columns = 0;
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index c = 0; c < P->outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(*P, c); it; ++it) {
      const Eigen::Index r = row[static_cast<std::size_t>(it.row())];
      if (r < 0)
        continue;
      Eigen::Index& k = column[static_cast<std::size_t>(c)];
      if (k < 0)
        k = columns++;
      triplets.emplace_back(r, k, it.value());
    }
  space.prolongation.resize(rows, columns);
  space.prolongation.setFromTriplets(triplets.begin(), triplets.end());
  for (std::size_t d = 0; d < m_fixed.size();) {
    const std::size_t end =
        std::min(m_fixed.size(), (d / static_cast<std::size_t>(per_frame) + 1) * static_cast<std::size_t>(per_frame));
    std::int8_t free = 0;
    for (std::size_t e = d; e < end; ++e)
      free = static_cast<std::int8_t>(free + (m_fixed[e] == 0 ? 1 : 0));
    for (std::int8_t b = free; b > 0; b = static_cast<std::int8_t>(b - 3))
      space.blocks.push_back(std::min<std::int8_t>(b, 3));
    d = end;
  }
  logger().info("two-level solver: coarse space of {} DOFs for {} free DOFs", columns, rows);
  m_solver.set_coarse_space(std::move(space));
}

bool Simulation::relaxation_wanted(const energy::ElasticEnergyOptions& elastic) const {
  using Mode = scenefile::ElasticitySpec::Relaxation::Mode;
  const scenefile::ElasticitySpec::Relaxation& spec = m_scene->simulation.elasticity.relaxation;
  if (spec.mode == Mode::ON)
    return true; // build_relaxed_elastic() reports what does not allow it
  if (!m_dqs_rigid.empty())
    return false; // a quadratic form of linearly blended frames
  const bool corotated = elastic.law == constitutive::LawKind::COROTATIONAL;
  if (spec.mode == Mode::OFF || (elastic.law != constitutive::LawKind::LINEAR && !corotated) ||
      m_model->voxel_shape_functions() == nullptr)
    return false;
  const std::int64_t inside = m_pre->material.inside_count();
  const auto dofs = static_cast<std::int64_t>(m_rest.size());
  if (inside > energy::MAX_AUTO_RELAXATION_VOXELS || dofs > energy::MAX_AUTO_RELAXATION_DOFS) {
    logger().info("relaxed stiffness: not used ({} voxels, {} DOFs; the automatic choice takes at most {} and {}; "
                  "/elasticity/relaxation = true forces it)",
                  inside, dofs, energy::MAX_AUTO_RELAXATION_VOXELS, energy::MAX_AUTO_RELAXATION_DOFS);
    return false;
  }
  if (corotated) {
    // The dense fine field X and the parts' matrices are held while the parts are built.
    const std::int64_t fine = (relaxation_hex20() ? 12 : 4) * inside; // about 4 (hex20) or 1.3 (hex8) nodes a voxel
    const std::int64_t bytes = energy::relaxed_parts_bytes(fine, dofs, relaxation_part_limit());
    if (bytes > energy::MAX_AUTO_COROTATED_BYTES) {
      logger().info("relaxed stiffness: not used for the corotational law (its parts need about {:.1f} GB; the "
                    "automatic choice takes at most {:.1f} GB; /elasticity/relaxation = true forces it)",
                    1e-9 * static_cast<double>(bytes), 1e-9 * static_cast<double>(energy::MAX_AUTO_COROTATED_BYTES));
      return false;
    }
  }
  return true;
}

bool Simulation::relaxation_hex20() const {
  using Element = scenefile::ElasticitySpec::Relaxation::Element;
  const Element element = m_scene->simulation.elasticity.relaxation.element;
  return element == Element::HEX20 ||
         (element == Element::AUTO && m_pre->material.inside_count() <= model::MAX_AUTO_HEX20_VOXELS);
}

std::int32_t Simulation::relaxation_part_limit() const {
  const auto dofs = static_cast<double>(m_rest.size());
  const auto frames = static_cast<std::int32_t>(m_frame_positions.size());
  const int split = m_scene->simulation.elasticity.relaxation.parts_per_frame;
  const double fit = static_cast<double>(energy::MAX_COROTATED_PART_BYTES) / (8.0 * dofs * dofs);
  return std::clamp(static_cast<std::int32_t>(std::min(fit, 1e6)), 1, std::max(frames * split, 1));
}

std::shared_ptr<const energy::EnergyTerm>
Simulation::build_relaxed_elastic(const energy::ElasticEnergyOptions& elastic) {
  const scenefile::ElasticitySpec::Relaxation& spec = m_scene->simulation.elasticity.relaxation;
  const bool corotated = elastic.law == constitutive::LawKind::COROTATIONAL;
  if (elastic.law != constitutive::LawKind::LINEAR && !corotated)
    throw InputError(fmt::format("{}: the relaxed stiffness is that of the linear law, or corotated for the "
                                 "corotational law; set /elasticity/law to \"linear\" or \"corotational\" (it is "
                                 "\"{}\")",
                                 spec.where, constitutive::to_string(elastic.law)));
  const shape_functions::ShapeFunctions* shape_functions = m_model->voxel_shape_functions();
  if (shape_functions == nullptr)
    throw InputError(fmt::format("{}: applies to the frame model only (/model/kind is \"{}\")", spec.where,
                                 scenefile::model_kind_name(m_scene->simulation.model.kind)));
  const auto start = std::chrono::steady_clock::now();
  energy::RelaxationOptions options;
  options.fixed_dofs = m_fixed;
  options.where = spec.where;
  // Under the corotational law each frame's cell (or group of cells) of the fine model rotates as one part.
  energy::VoxelParts parts;
  if (corotated)
    parts = energy::voxel_parts(*shape_functions, m_frame_positions, m_pre->material.inside, relaxation_part_limit(),
                                spec.parts_per_frame);
  energy::FineModel fine =
      relaxation_hex20()
          ? model::fem_fine_model(m_type, m_frame_positions, m_pre->material, *shape_functions, 1, parts.part_of_voxel)
          : energy::voxel_fine_model(m_type, m_frame_positions, m_pre->material, *shape_functions,
                                     options.rigid_stiffening, parts.part_of_voxel);
  energy::RelaxedStiffness relaxed = energy::relaxed_stiffness(m_type, m_frame_positions, std::move(fine), options);
  logger().info("relaxed stiffness: {} fine model, {} fine DOFs, factor {} entries{}, {:.2f} s", relaxed.element,
                relaxed.fine_dofs, relaxed.factor_entries,
                corotated ? fmt::format(", corotated in {} parts", relaxed.parts.size()) : std::string(),
                seconds_since(start));
  m_relaxed_field = relaxed.field;
  for (std::size_t d = 0; d < relaxed.held_dofs.size(); ++d)
    if (relaxed.held_dofs[d] != 0)
      m_fixed[d] = 1; // held at rest: m_q starts at m_rest
  if (corotated) {
    m_corotated = std::make_shared<energy::CorotatedPartsEnergy>(m_type, m_rest, relaxed.parts);
    return m_corotated;
  }
  auto term = std::make_shared<energy::QuadraticEnergy>(std::move(relaxed.matrix));
  term->set_centre(m_rest);
  return term;
}

Eigen::VectorXd Simulation::load_force(const std::vector<kinematics::PointInfluences>& points,
                                       std::span<const Eigen::Vector3d> forces) const {
  if (m_relaxed_field) {
    std::vector<Eigen::Vector3d> positions(points.size());
    for (std::size_t p = 0; p < points.size(); ++p)
      positions[p] = points[p].rest_position;
    return m_relaxed_field->generalised_force(positions, forces);
  }
  const kinematics::LinearMap map(m_type, m_frame_positions, points, kinematics::MapOrder::POINT);
  return map.points_transpose_times(forces);
}

std::shared_ptr<const energy::EnergyTerm> Simulation::load_term(const std::vector<kinematics::PointInfluences>& points,
                                                                std::span<const Eigen::Vector3d> forces) const {
  if (m_corotated) {
    std::vector<Eigen::Vector3d> positions(points.size());
    for (std::size_t p = 0; p < points.size(); ++p)
      positions[p] = points[p].rest_position;
    return std::make_shared<energy::CorotatedFineLoad>(m_type, m_rest, m_corotated, *m_relaxed_field,
                                                       m_relaxed_field->spread(positions, forces));
  }
  if (!m_dqs_rigid.empty()) {
    std::vector<kinematics::PointInfluences> linear;
    std::vector<Eigen::Vector3d> linear_forces;
    std::vector<kinematics::PointInfluences> blended;
    std::vector<Eigen::Vector3d> blended_forces;
    for (std::size_t p = 0; p < points.size(); ++p) {
      const bool dqs = kinematics::DqsMap::blends(points[p], m_dqs_rigid);
      (dqs ? blended : linear).push_back(points[p]);
      (dqs ? blended_forces : linear_forces).push_back(forces[p]);
    }
    if (!blended.empty())
      return std::make_shared<energy::DqsPointLoad>(load_force(linear, linear_forces),
                                                    kinematics::DqsMap(m_type, m_frame_positions, m_dqs_rigid, blended),
                                                    std::move(blended_forces));
  }
  return std::make_shared<energy::LinearEnergy>(load_force(points, forces));
}

double Simulation::load_energy(const Eigen::VectorXd& q) const {
  double e = 0.0;
  for (const RampedLoad& load : m_ramped)
    e += m_total->weight(load.term) * m_total->term(load.term).value(q);
  return e;
}

const energy::ElasticEnergy& Simulation::sample_elastic() const {
  if (!m_sample_elastic)
    m_sample_elastic = std::make_shared<energy::ElasticEnergy>(m_type, m_frame_positions, m_model->samples().samples,
                                                               m_elastic_options);
  return *m_sample_elastic;
}

std::size_t Simulation::integration_point_count() const {
  if (m_constant_stiffness && !m_sample_elastic)
    return m_model->sample_count();
  const std::size_t blended = m_dqs_elastic ? m_dqs_elastic->map().point_count() : 0;
  return static_cast<std::size_t>(sample_elastic().map().point_count()) + blended;
}

std::vector<Eigen::Vector3d> Simulation::displacements_at(const Eigen::VectorXd& q,
                                                          std::span<const Eigen::Vector3d> points,
                                                          const std::function<std::string(std::size_t)>& where) const {
  FRAMESIM_CHECK(q.size() == m_rest.size(), "{} DOFs for a model of {}", q.size(), m_rest.size());
  if (m_relaxed_field) {
    if (m_fine_cache.u.size() == 0 || m_fine_cache.q != q) {
      m_fine_cache.u = m_corotated
                           ? m_relaxed_field->rotated_fine_displacement(m_type, q, m_rest, m_corotated->rotations(q))
                           : m_relaxed_field->fine_displacement(q - m_rest, {});
      m_fine_cache.q = q;
    }
    return m_relaxed_field->interpolate(m_fine_cache.u, points, where);
  }
  std::vector<kinematics::PointInfluences> influences;
  influences.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    influences.push_back(m_model->point_influences(points[i], where(i)));
  const kinematics::SkinningMap map = skinning_map(influences, kinematics::MapOrder::POINT);
  const std::vector<Eigen::Vector3d> x = map.points(q);
  const std::vector<Eigen::Vector3d> x0 = map.points(m_rest);
  std::vector<Eigen::Vector3d> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    u[i] = x[i] - x0[i];
  return u;
}

void Simulation::build_loads() {
  const scenefile::SimulationSpec& spec = m_scene->simulation;
  for (const scenefile::LoadSpec& load : spec.loads) {
    std::shared_ptr<const energy::EnergyTerm> term;
    switch (load.kind) {
    case scenefile::LoadSpec::Kind::GRAVITY: {
      const energy::MassPoints& mass_points = m_model->mass_points();
      if (m_relaxed_field || !m_dqs_rigid.empty()) {
        std::vector<Eigen::Vector3d> forces(mass_points.size());
        for (std::size_t p = 0; p < forces.size(); ++p)
          forces[p] = mass_points.masses[p] * load.vector;
        term = load_term(mass_points.points, forces);
      } else {
        term =
            std::make_shared<energy::LinearEnergy>(energy::gravity_energy(mass_map(), mass_points.masses, load.vector));
      }
      break;
    }
    case scenefile::LoadSpec::Kind::REGION_FORCE: {
      const energy::MassPoints& mass_points = m_model->mass_points();
      // The material whose voxel centres lie in the box (the FEM's mass points are Gauss points of those voxels).
      std::vector<std::uint8_t> selected(mass_points.size(), 0);
      for (std::size_t p = 0; p < selected.size(); ++p)
        selected[p] = load.box.contains(m_pre->material.grid.centre(mass_points.voxels[p])) ? 1 : 0;
      const std::vector<double>& amounts =
          load.distribution == scenefile::LoadSpec::Distribution::MASS ? mass_points.masses : mass_points.volumes;
      if (m_relaxed_field || !m_dqs_rigid.empty()) {
        double total = 0.0;
        for (std::size_t p = 0; p < selected.size(); ++p)
          total += selected[p] != 0 ? amounts[p] : 0.0;
        std::vector<kinematics::PointInfluences> points;
        std::vector<Eigen::Vector3d> forces;
        for (std::size_t p = 0; p < selected.size(); ++p)
          if (selected[p] != 0) {
            points.push_back(mass_points.points[p]);
            forces.push_back((amounts[p] / total) * load.vector);
          }
        if (points.empty()) // the same message as region_force_energy's
          (void)energy::region_force_energy(mass_map(), amounts, selected, load.box, load.vector, load.where);
        term = load_term(points, forces);
      } else {
        term = std::make_shared<energy::LinearEnergy>(
            energy::region_force_energy(mass_map(), amounts, selected, load.box, load.vector, load.where));
      }
      break;
    }
    case scenefile::LoadSpec::Kind::TRACTION: {
      const geometry::VoxelGrid& grid = m_pre->material.grid;
      // Faces lie on voxel boundaries, often exactly on a flat region (min = max along the axis): a round-off
      // margin keeps a face at origin + n·h (which is not exactly representable) inside it.
      const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1e-9 * grid.spacing.maxCoeff());
      const Eigen::AlignedBox3d box(load.box.min() - margin, load.box.max() + margin);
      model::FaceLoadPoints face = m_model->face_load_points(load.face_axis, load.face_sign, box);
      std::vector<Eigen::Vector3d> forces;
      for (double area : face.areas)
        forces.push_back(area * load.vector);
      if (face.points.empty())
        throw InputError(fmt::format("{}: no boundary face with outward normal {}{} has its centre in the region",
                                     load.where, load.face_sign > 0 ? '+' : '-', "xyz"[load.face_axis]));
      term = load_term(face.points, forces);
      Eigen::Vector3d total = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& f : forces)
        total += f;
      logger().debug("{}: traction on {} points, total force [{:g}, {:g}, {:g}] N", load.where, face.points.size(),
                     total.x(), total.y(), total.z());
      break;
    }
    case scenefile::LoadSpec::Kind::POINT_FORCE:
      term = load_term({m_model->point_influences(load.point, load.where)}, std::span(&load.vector, 1));
      break;
    case scenefile::LoadSpec::Kind::SPRING: {
      // A spring's force depends on q: it acts through the frames' field.
      auto spring = std::make_shared<energy::DragSpringEnergy>(
          m_type, m_frame_positions, m_model->point_influences(load.point, load.where), load.stiffness, m_dqs_rigid);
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
  const int n = kinematics::dof_count(m_type);
  const auto fix_frames = [&](const std::vector<std::int32_t>& frames) {
    for (std::int32_t frame : frames)
      for (int d = 0; d < n; ++d)
        m_fixed[static_cast<std::size_t>(frame * n + d)] = 1;
  };
  for (std::size_t b = 0; b < spec.boundary_conditions.size(); ++b) {
    const scenefile::BoundaryConditionSpec& bc = spec.boundary_conditions[b];
    if (bc.kind == scenefile::BoundaryConditionSpec::Kind::FIXED_FRAMES) {
      for (const std::string& name : bc.frames)
        fix_frames(m_model->named_frames(name, bc.where));
      continue;
    }
    Prescribed prescribed;
    prescribed.bc = b;
    if (bc.method == scenefile::ConstraintMethod::FRAME) {
      prescribed.frames = m_model->region_frames(bc);
      fix_frames(prescribed.frames);
    } else {
      const geometry::VoxelGrid& grid = m_pre->material.grid;
      const energy::MassPoints& mass_points = m_model->mass_points();
      std::vector<kinematics::PointInfluences> points;
      std::vector<double> masses;
      double max_ratio = 0.0; // E / (ρ h²) over the held voxels
      const double h = grid.spacing.minCoeff();
      for (std::size_t p = 0; p < mass_points.size(); ++p) {
        // Selected by the centre of the voxel the mass point lies in (itself for frames, not for Gauss points).
        if (!bc.box.contains(grid.centre(mass_points.voxels[p])))
          continue;
        points.push_back(mass_points.points[p]);
        masses.push_back(mass_points.masses[p]);
        const auto v = static_cast<std::size_t>(mass_points.voxels[p]);
        max_ratio = std::max(max_ratio, m_pre->material.youngs_modulus[v] / (m_pre->material.density[v] * h * h));
      }
      if (points.empty())
        throw InputError(fmt::format("{}: the region holds no voxel centre of the object", bc.where));
      for (const kinematics::PointInfluences& point : points)
        require_linearly_blended(point, bc.where);
      const double k = bc.penalty > 0.0 ? bc.penalty : PENALTY_RATIO * max_ratio;
      kinematics::LinearMap map(m_type, m_frame_positions, points, kinematics::MapOrder::POINT);
      prescribed.penalty = std::make_shared<energy::PointTargetsEnergy>(std::move(map), masses, k);
      m_total->add(prescribed.penalty);
      logger().debug("{}: penalty on {} points, stiffness {:g} /s²", bc.where, points.size(), k);
    }
    m_prescribed.push_back(std::move(prescribed));
  }
}

const kinematics::LinearMap& Simulation::mass_map() {
  if (!m_mass_map) {
    const energy::MassPoints& mass_points = m_model->mass_points();
    m_mass_map.emplace(m_type, m_frame_positions, mass_points.points, kinematics::MapOrder::POINT);
  }
  return *m_mass_map;
}

void Simulation::build_mass() {
  if (m_scene->simulation.analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC)
    m_mass = energy::mass_matrix(mass_map(), m_model->mass_points().masses, m_scene->simulation.analysis.mass);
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
  // stiffness scale), so that changing the step parameters changes weights, not matrices.
  if (analysis.damping_mass > 0.0)
    add_mass_damping();
  if (analysis.damping_stiffness > 0.0) {
    m_damping = std::make_shared<energy::QuadraticEnergy>(analysis.damping_stiffness * m_elastic->hessian(m_rest));
    m_damping_term = m_total->add(m_damping, 1.0 / analysis.time_step);
  }
}

void Simulation::add_mass_damping() {
  m_mass_damping = std::make_shared<energy::QuadraticEnergy>(m_mass);
  m_mass_damping_term = m_total->add(m_mass_damping, m_mass_damping_alpha / m_time_step);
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
  auto spring = std::make_shared<energy::DragSpringEnergy>(
      m_type, m_frame_positions, m_model->point_influences(point, "drag spring"), stiffness, m_dqs_rigid);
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
