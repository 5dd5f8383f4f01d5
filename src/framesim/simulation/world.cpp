// Several bodies in one implicit solve: stacked DOFs, each body's energy, the body–body barrier.
#include "framesim/simulation/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/energy/stacked_term.hpp"
#include "framesim/simulation/contact_model.hpp"
#include "framesim/simulation/contact_step.hpp"

namespace framesim::simulation {

namespace {

/// Whether rest point `p` lies strictly inside the material of `material`: every voxel whose closed box holds it
/// (up to 8 when it lies on a voxel corner) is an inside voxel, so it is not on the material's surface.
bool strictly_inside(const material::MaterialImage& material, const Eigen::Vector3d& p) {
  const geometry::VoxelGrid& grid = material.grid;
  const Eigen::Vector3d local = (p - grid.origin).cwiseQuotient(grid.spacing);
  Eigen::Vector3i low, high;
  for (int k = 0; k < 3; ++k) {
    const double nearest = std::round(local[k]);
    if (std::abs(local[k] - nearest) < 1e-9) { // on a voxel face along this axis: both sides touch it
      low[k] = static_cast<int>(nearest) - 1;
      high[k] = static_cast<int>(nearest);
    } else {
      low[k] = high[k] = static_cast<int>(std::floor(local[k]));
    }
  }
  for (int i = low.x(); i <= high.x(); ++i)
    for (int j = low.y(); j <= high.y(); ++j)
      for (int k = low.z(); k <= high.z(); ++k) {
        const Eigen::Vector3i ijk(i, j, k);
        if (!grid.contains(ijk) || material.inside[static_cast<std::size_t>(grid.index(ijk))] == 0)
          return false;
      }
  return true;
}

/// μ between every pair of bodies (#bodies², row-major): /contact/body_friction when it is a number (else
/// /contact/friction), then the pairs its list names. InputError for an unknown body name or a pair listed twice.
std::vector<double> body_friction_coefficients(const scenefile::WorldScene& world) {
  const std::size_t n = world.body_names.size();
  std::vector<double> mu(n * n, world.contact.body_friction.value_or(world.contact.friction));
  for (std::size_t b = 0; b < n; ++b)
    mu[b * n + b] = 0.0;               // a body does not rub on itself
  std::vector<std::string> set(n * n); // where each pair was set
  const auto index_of = [&](const std::string& name, const std::string& where) {
    const auto it = std::find(world.body_names.begin(), world.body_names.end(), name);
    if (it == world.body_names.end())
      throw InputError(
          fmt::format("{}: no body is named \"{}\" (bodies: {})", where, name, fmt::join(world.body_names, ", ")));
    return static_cast<std::size_t>(it - world.body_names.begin());
  };
  for (const scenefile::BodyPairFriction& pair : world.contact.body_pair_friction) {
    const std::size_t a = index_of(pair.first, pair.where);
    const std::size_t b = index_of(pair.second, pair.where);
    if (!set[a * n + b].empty())
      throw InputError(fmt::format("{}: the pair \"{}\", \"{}\" is already given at {}", pair.where, pair.first,
                                   pair.second, set[a * n + b]));
    set[a * n + b] = set[b * n + a] = pair.where;
    mu[a * n + b] = mu[b * n + a] = pair.friction;
  }
  return mu;
}

} // namespace

World::World(const scenefile::WorldScene& world, const std::vector<const model::Precomputation*>& pre)
    : m_world(&world), m_solver(world.bodies.front().simulation.solver.linear_solver) {
  FRAMESIM_CHECK(pre.size() == world.bodies.size(), "{} precomputations for {} bodies", pre.size(),
                 world.bodies.size());
  for (std::size_t b = 0; b < world.bodies.size(); ++b) {
    m_bodies.push_back(std::make_unique<Simulation>(world.bodies[b], *pre[b]));
    m_offsets.push_back(m_total_dofs);
    m_total_dofs += m_bodies.back()->dof_count();
    const auto& fixed = m_bodies.back()->fixed_dofs();
    m_fixed.insert(m_fixed.end(), fixed.begin(), fixed.end());
  }
  for (std::size_t b = 1; b < m_bodies.size(); ++b)
    if (m_bodies[b]->model().frame_type() != m_bodies[0]->model().frame_type())
      throw InputError(fmt::format("{}: /bodies/{}/model/frame_type: every body of a world takes the same frame type "
                                   "(body \"{}\" has {}, body \"{}\" {})",
                                   world.file.string(), b, world.body_names[b],
                                   kinematics::frame_type_name(m_bodies[b]->model().frame_type()), world.body_names[0],
                                   kinematics::frame_type_name(m_bodies[0]->model().frame_type())));
  m_total = std::make_shared<energy::TotalEnergy>(m_total_dofs);
  for (std::size_t b = 0; b < m_bodies.size(); ++b)
    m_total->add(std::make_shared<energy::StackedTerm>(m_bodies[b]->total_energy(), m_offsets[b], m_total_dofs));
  Eigen::VectorXd q = this->q();
  if (m_bodies.size() >= 2 && world.contact.between_bodies) {
    std::vector<contact::ContactSurface> surfaces;
    contact::ContactParameters parameters;
    parameters.dhat = parameters.stiffness = parameters.friction_smoothing = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < m_bodies.size(); ++b) {
      contact::ContactSurface surface = contact_surface(*m_bodies[b], world.contact);
      surface.dof_offset = m_offsets[b];
      surfaces.push_back(std::move(surface));
      // The finest reach and the softest barrier of the bodies' own defaults (or the world's values).
      const contact::ContactParameters own = contact_parameters(world.contact, *m_bodies[b]);
      parameters.dhat = std::min(parameters.dhat, own.dhat);
      parameters.stiffness = std::min(parameters.stiffness, own.stiffness);
      parameters.friction_smoothing = std::min(parameters.friction_smoothing, own.friction_smoothing);
    }
    // No body may start inside another: a collision point strictly inside another body's material, or touching it.
    for (std::size_t a = 0; a < m_bodies.size(); ++a)
      for (std::size_t b = 0; b < m_bodies.size(); ++b) {
        if (a == b)
          continue;
        const contact::CollisionPoints& points = surfaces[a].points;
        for (std::size_t p = 0; p < points.size(); ++p)
          if (strictly_inside(m_bodies[b]->precomputation().material, points.map.rest_position(p))) {
            const Eigen::Vector3d& x = points.map.rest_position(p);
            throw InputError(fmt::format("{}: /bodies: body \"{}\" starts inside body \"{}\" (its surface point "
                                         "[{:g}, {:g}, {:g}] lies in the other's material)",
                                         world.file.string(), world.body_names[a], world.body_names[b], x.x(), x.y(),
                                         x.z()));
          }
      }
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t a = 0; a < m_bodies.size(); ++a)
      for (std::size_t b = a + 1; b < m_bodies.size(); ++b)
        pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
    std::size_t points = 0;
    for (const auto& s : surfaces)
      points += s.points.size();
    m_body_contact = std::make_shared<contact::BodyContactEnergy>(std::move(surfaces), m_total_dofs, pairs, parameters,
                                                                  world.contact.edge_edge);
    if (!(m_body_contact->min_distance(q, parameters.dhat) > 0.0))
      throw InputError(fmt::format("{}: /bodies: two bodies start touching (a collision point at distance 0 from "
                                   "another body's surface); separate them",
                                   world.file.string()));
    m_total->add(m_body_contact);
    const std::vector<double> mu = body_friction_coefficients(world);
    if (std::any_of(mu.begin(), mu.end(), [](double m) { return m > 0.0; })) {
      m_body_friction =
          std::make_shared<contact::BodyFrictionEnergy>(*m_body_contact, mu, parameters.friction_smoothing);
      m_total->add(m_body_friction);
    }
    logger().info("body contact: {} bodies, {} collision points, dhat {:.3g} m, stiffness {:.3g} Pa/m", m_bodies.size(),
                  points, parameters.dhat, parameters.stiffness);
  }
  // The bodies' constrained frames (rigid, affine in a quadratic model), stacked at their DOF offsets.
  std::vector<energy::ConstrainedFrame> constrained;
  std::optional<bool> infinitesimal;
  for (std::size_t b = 0; b < m_bodies.size(); ++b)
    if (const energy::FrameCoordinates* coordinates = m_bodies[b]->reduced_objective().coordinates()) {
      if (infinitesimal && *infinitesimal != coordinates->infinitesimal())
        throw InputError(fmt::format("{}: /bodies: body \"{}\" has rigid frames under {} law than an earlier body "
                                     "with rigid frames; in one world they take the linear law in every body or in "
                                     "none",
                                     world.file.string(), world.body_names[b],
                                     coordinates->infinitesimal() ? "the linear" : "a nonlinear"));
      infinitesimal = coordinates->infinitesimal();
      coordinates->append_shifted(m_offsets[b], constrained);
    }
  std::shared_ptr<energy::FrameCoordinates> coordinates;
  if (!constrained.empty())
    coordinates =
        std::make_shared<energy::FrameCoordinates>(m_total_dofs, std::move(constrained), infinitesimal.value_or(false));
  m_reduced = std::make_unique<energy::ReducedObjective>(*m_total, m_fixed, q, coordinates);
}

Eigen::VectorXd World::q() const {
  Eigen::VectorXd q(m_total_dofs);
  for (std::size_t b = 0; b < m_bodies.size(); ++b)
    q.segment(m_offsets[b], m_bodies[b]->dof_count()) = m_bodies[b]->q();
  return q;
}

WorldStepReport World::step() {
  const auto start = std::chrono::steady_clock::now();
  WorldStepReport report;
  Eigen::VectorXd q_start(m_total_dofs);
  solve::NewtonOptions options;
  for (std::size_t b = 0; b < m_bodies.size(); ++b) {
    Eigen::VectorXd body_start;
    solve::NewtonOptions body_options;
    report.bodies.push_back(m_bodies[b]->begin_step(body_start, body_options));
    q_start.segment(m_offsets[b], body_start.size()) = body_start;
    if (b == 0)
      options = body_options;
  }
  report.step = report.bodies.front().step;
  report.time = report.bodies.front().time;
  const double from = time();
  const Eigen::VectorXd q_previous = q();
  if (m_body_friction)
    m_body_friction->lag(q_previous); // lagged once per step at the accepted state, as the obstacles' friction
  m_reduced->set_full_values(q_start);
  Eigen::VectorXd q_reduced = m_reduced->to_reduced(q_start);
  ContactSolveHooks hooks;
  hooks.set_time = [this](double t) {
    for (auto& body : m_bodies)
      if (contact::ObstacleContactEnergy* c = body->mutable_contact())
        c->set_time(t);
  };
  hooks.min_obstacle_distance = [this](const Eigen::VectorXd& q) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < m_bodies.size(); ++b)
      if (const contact::ObstacleContactEnergy* c = m_bodies[b]->contact())
        d = std::min(d, c->min_distance(q.segment(m_offsets[b], m_bodies[b]->dof_count())));
    return d;
  };
  hooks.dhat = std::numeric_limits<double>::infinity();
  for (const auto& body : m_bodies)
    if (const contact::ObstacleContactEnergy* c = body->contact())
      hooks.dhat = std::min(hooks.dhat, c->parameters().dhat);
  if (m_body_contact) {
    hooks.move_bound = [this](const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
      return m_body_contact->max_step(q, dq);
    };
    hooks.dhat = std::min(hooks.dhat, m_body_contact->parameters().dhat);
  }
  if (!std::isfinite(hooks.dhat))
    hooks.dhat = 0.0;
  hooks.point_motion = [this](const Eigen::VectorXd& dq) {
    double largest = 0.0;
    for (std::size_t b = 0; b < m_bodies.size(); ++b) {
      const Eigen::VectorXd segment = dq.segment(m_offsets[b], m_bodies[b]->dof_count());
      if (const contact::ObstacleContactEnergy* c = m_bodies[b]->contact())
        largest = std::max(largest, max_motion(c->points().map, segment));
      if (m_body_contact)
        largest = std::max(largest, max_motion(m_body_contact->surfaces()[b].points.map, segment));
    }
    return largest;
  };
  const scenefile::AnalysisSpec& analysis = m_world->bodies.front().simulation.analysis;
  const bool capped = analysis.accept_iteration_cap;
  report.solve = solve_with_contact(*m_reduced, hooks, from, report.time, q_previous, capped, options, m_solver,
                                    m_newton, q_reduced, report.contact_substeps);
  const Eigen::VectorXd q_new = m_reduced->to_full(q_reduced);
  if (!q_new.allFinite())
    report.solve.status = solve::SolveStatus::NOT_FINITE; // every body rejects alike
  report.accepted = true;
  for (std::size_t b = 0; b < m_bodies.size(); ++b) {
    StepReport& body = report.bodies[b];
    body.solve = report.solve;
    body.contact_substeps = report.contact_substeps;
    m_bodies[b]->end_step(q_new.segment(m_offsets[b], m_bodies[b]->dof_count()), body);
    report.accepted = report.accepted && body.accepted;
  }
  for (const StepReport& body : report.bodies)
    FRAMESIM_CHECK(body.accepted == report.accepted, "the bodies of a world disagree on accepting step {}",
                   report.step);
  const Eigen::VectorXd q_now = q();
  if (m_body_contact) {
    report.min_body_distance = m_body_contact->min_distance(q_now, m_body_contact->parameters().dhat);
    report.body_contact_energy = m_body_contact->value(q_now);
  }
  report.seconds = seconds_since(start);
  return report;
}

} // namespace framesim::simulation
