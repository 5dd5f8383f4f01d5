// The model interface's shared parts and the factory that picks the discretisation.
#include "framesim/model/model.hpp"

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::model {

Eigen::Index Model::dof_count() const {
  return static_cast<Eigen::Index>(m_rest_positions.size()) * kinematics::dof_count(m_type);
}

Eigen::VectorXd Model::rest_dofs() const {
  return kinematics::rest_dofs(m_type, m_rest_positions);
}

const quadrature::Samples& Model::samples() const {
  if (m_build_samples) {
    m_samples = m_build_samples();
    m_build_samples = nullptr;
  }
  return m_samples;
}

std::size_t Model::sample_count() const {
  return m_build_samples ? m_deferred_sample_count : m_samples.size();
}

const energy::MassPoints& Model::mass_points() const {
  if (m_build_mass_points) {
    m_mass_points = m_build_mass_points();
    m_build_mass_points = nullptr;
  }
  return m_mass_points;
}

void Model::defer_samples(std::size_t count, quadrature::SampleMode mode, std::function<quadrature::Samples()> build) {
  m_deferred_sample_count = count;
  m_samples.mode = mode;
  m_build_samples = std::move(build);
}

void Model::defer_mass_points(std::function<energy::MassPoints()> build) {
  m_build_mass_points = std::move(build);
}

std::unique_ptr<Model> make_model(const scenefile::Scene& scene, const Precomputation& pre) {
  switch (scene.simulation.model.kind) {
  case scenefile::ModelSpec::Kind::FEM:
    return make_fem_model(scene, pre);
  case scenefile::ModelSpec::Kind::COMPOSITE_FEM:
    return make_composite_model(scene, pre);
  case scenefile::ModelSpec::Kind::FRAMES:
    return make_frame_model(scene, pre);
  }
  throw InternalError("make_model: unknown model kind");
}

void throw_outside(const Eigen::Vector3d& point, const std::string& where) {
  throw InputError(fmt::format("{}: point [{:g}, {:g}, {:g}] lies outside the object (more than one voxel from "
                               "any inside voxel centre)",
                               where, point.x(), point.y(), point.z()));
}

} // namespace framesim::model
