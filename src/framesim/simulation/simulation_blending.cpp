// Simulation: dual-quaternion blending (/model/blending): which rigid frames it blends, the elastic term split
// between the samples each blending moves, and the maps of the outputs.
#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/energy/stacked_term.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::simulation {

void Simulation::configure_blending(const energy::ElasticEnergyOptions& elastic) {
  const scenefile::SimulationSpec& spec = m_scene->simulation;
  if (spec.model.blending != scenefile::ModelSpec::Blending::DUAL_QUATERNION || spec.model.is_mesh())
    return;
  // The frames that move rigidly: rigid frames, and frames a boundary condition holds whole (clamped, fixed or
  // driven by a FRAME-method motion: their DOFs are a rigid motion [t | R | 0] at every time).
  std::vector<std::uint8_t> rigid = elastic.rigid_frames;
  rigid.resize(m_model->frame_count(), 0);
  for (const scenefile::BoundaryConditionSpec& bc : spec.boundary_conditions) {
    std::vector<std::int32_t> held;
    if (bc.kind == scenefile::BoundaryConditionSpec::Kind::FIXED_FRAMES) {
      for (const std::string& name : bc.frames)
        for (const std::int32_t f : m_model->named_frames(name, bc.where))
          held.push_back(f);
    } else if (bc.method == scenefile::ConstraintMethod::FRAME) {
      held = m_model->region_frames(bc);
    }
    for (const std::int32_t f : held)
      rigid[static_cast<std::size_t>(f)] = 1;
  }
  if (std::count(rigid.begin(), rigid.end(), std::uint8_t{1}) < 2) {
    logger().info("/model/blending \"dual_quaternion\": fewer than two rigid or held frames, so no point is blended "
                  "by dual quaternions (it is linear blending everywhere)");
    return;
  }
  const auto refuse = [&](const std::string& why) {
    throw InputError(fmt::format("{}: /model/blending: \"dual_quaternion\" {}", m_scene->file.string(), why));
  };
  using Mode = scenefile::ElasticitySpec::Relaxation::Mode;
  if (elastic.law == constitutive::LawKind::LINEAR)
    refuse("needs finite rotations, and the linear law turns rigid frames infinitesimally (/elasticity/law "
           "\"linear\"); use \"corotational\" or a hyperelastic law");
  if (spec.elasticity.relaxation.mode == Mode::ON)
    refuse("cannot be combined with /elasticity/relaxation true: the relaxed stiffness is a quadratic form of "
           "linearly blended frames");
  if (spec.elasticity.rotation_per_sample())
    refuse("cannot be combined with /elasticity/rotation \"sample\" (the corotated parts are linearly blended)");
  m_dqs_rigid = std::move(rigid);
}

void Simulation::build_blended_elastic(const energy::ElasticEnergyOptions& elastic) {
  const std::vector<quadrature::Sample>& samples = m_model->samples().samples;
  std::vector<quadrature::Sample> linear;
  std::vector<quadrature::Sample> blended;
  energy::ElasticEnergyOptions linear_options = elastic;
  energy::ElasticEnergyOptions blended_options = elastic;
  linear_options.sample_cubature.clear();
  blended_options.sample_cubature.clear();
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const quadrature::Sample& sample = samples[s];
    const bool dqs =
        sample.rigid_frame < 0 && kinematics::DqsMap::blends({sample.position, sample.influences}, m_dqs_rigid);
    (dqs ? m_dqs_samples : m_linear_samples).push_back(s);
    (dqs ? blended : linear).push_back(sample);
    if (!elastic.sample_cubature.empty())
      (dqs ? blended_options : linear_options).sample_cubature.push_back(elastic.sample_cubature[s]);
  }
  logger().info("dual-quaternion blending: {} of {} samples lie under two or more rigid frames", blended.size(),
                samples.size());
  m_sample_elastic = std::make_shared<energy::ElasticEnergy>(m_type, m_frame_positions, linear, linear_options);
  m_blended_elastic = std::make_shared<energy::TotalEnergy>(m_rest.size());
  m_blended_elastic->add(m_sample_elastic);
  if (!blended.empty()) {
    m_dqs_elastic =
        std::make_shared<energy::DqsElasticEnergy>(m_type, m_frame_positions, m_dqs_rigid, blended, blended_options);
    m_blended_elastic->add(m_dqs_elastic);
  }
  m_elastic = std::make_shared<energy::StackedTerm>(*m_blended_elastic, 0, m_rest.size());
}

std::vector<double> Simulation::sample_energies(const Eigen::VectorXd& q) const {
  if (m_dqs_rigid.empty())
    return sample_elastic().sample_energies(q);
  std::vector<double> out(m_linear_samples.size() + m_dqs_samples.size(), 0.0);
  const std::vector<double> linear = m_sample_elastic->sample_energies(q);
  for (std::size_t k = 0; k < linear.size(); ++k)
    out[m_linear_samples[k]] = linear[k];
  if (m_dqs_elastic) {
    const std::vector<double> blended = m_dqs_elastic->sample_energies(q);
    for (std::size_t k = 0; k < blended.size(); ++k)
      out[m_dqs_samples[k]] = blended[k];
  }
  return out;
}

kinematics::SkinningMap Simulation::skinning_map(std::span<const kinematics::PointInfluences> points,
                                                 kinematics::MapOrder order) const {
  return {m_type, m_frame_positions, points, order, m_dqs_rigid};
}

void Simulation::require_linearly_blended(const kinematics::PointInfluences& point, const std::string& where) const {
  if (!m_dqs_rigid.empty() && kinematics::DqsMap::blends(point, m_dqs_rigid))
    throw InputError(fmt::format("{}: the point [{:g}, {:g}, {:g}] m lies under two or more rigid frames, which "
                                 "/model/blending \"dual_quaternion\" blends; penalty targets move their points by "
                                 "linear blending only (use \"method\": \"frame\")",
                                 where, point.rest_position.x(), point.rest_position.y(), point.rest_position.z()));
}

} // namespace framesim::simulation
