#include "framesim/energy/frame_coordinates.hpp"

#include <string>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/project_psd.hpp"
#include "framesim/kinematics/rigid_transform.hpp"
#include "framesim/kinematics/rotation_derivatives.hpp"

namespace framesim::energy {

namespace {

using placement::FrameMotion;

int local_dofs(FrameMotion motion) {
  return motion == FrameMotion::RIGID ? 6 : 12;
}

int full_dofs(const ConstrainedFrame& frame) {
  return 3 * (1 + frame.monomials);
}

/// Full index of entry (r, c) of the frame's linear block.
Eigen::Index linear_entry(const ConstrainedFrame& frame, int r, int c) {
  return frame.offset + 3 + r * frame.monomials + c;
}

Eigen::Matrix3d linear_block(const ConstrainedFrame& frame, const Eigen::VectorXd& q) {
  Eigen::Matrix3d A;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      A(r, c) = q[linear_entry(frame, r, c)];
  return A;
}

} // namespace

FrameCoordinates::FrameCoordinates(Eigen::Index full_size, std::vector<ConstrainedFrame> frames, bool infinitesimal)
    : m_full_size(full_size), m_frames(std::move(frames)), m_infinitesimal(infinitesimal) {
  Eigen::Index end = 0;
  Eigen::Index removed = 0;
  for (const ConstrainedFrame& frame : m_frames) {
    FRAMESIM_CHECK(frame.monomials == 3 || frame.monomials == 9, "constrained frame with {} monomials",
                   frame.monomials);
    FRAMESIM_CHECK(frame.motion != FrameMotion::MODEL, "a constrained frame needs a RIGID or AFFINE motion");
    FRAMESIM_CHECK(frame.motion != FrameMotion::AFFINE || frame.monomials == 9,
                   "an AFFINE constraint needs a quadratic frame");
    FRAMESIM_CHECK(frame.offset >= end && frame.offset + full_dofs(frame) <= full_size,
                   "constrained frame at DOF {} overlaps another or leaves the {} DOFs", frame.offset, full_size);
    end = frame.offset + full_dofs(frame);
    m_local_offsets.push_back(frame.offset - removed);
    removed += full_dofs(frame) - local_dofs(frame.motion);
    m_base.push_back(Eigen::Matrix3d::Identity());
    if (frame.motion == FrameMotion::RIGID)
      ++m_rigid_count;
  }
  m_local_size = full_size - removed;
}

FrameCoordinates FrameCoordinates::of_model(kinematics::FrameType type, std::span<const FrameMotion> motions,
                                            bool infinitesimal) {
  const int n = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  std::vector<ConstrainedFrame> frames;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const FrameMotion motion = motions[i];
    if (motion == FrameMotion::MODEL || (motion == FrameMotion::AFFINE && type == kinematics::FrameType::AFFINE))
      continue;
    FRAMESIM_CHECK(type != kinematics::FrameType::NODE, "frame {} has motion {} on mesh nodes", i,
                   placement::frame_motion_name(motion));
    frames.push_back({static_cast<Eigen::Index>(i) * n, monomials, motion});
  }
  return {static_cast<Eigen::Index>(motions.size()) * n, std::move(frames), infinitesimal};
}

void FrameCoordinates::append_shifted(Eigen::Index offset, std::vector<ConstrainedFrame>& out) const {
  for (ConstrainedFrame frame : m_frames) {
    frame.offset += offset;
    out.push_back(frame);
  }
}

void FrameCoordinates::to_full(const Eigen::VectorXd& z, Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(z.size() == m_local_size, "{} coordinates, expected {}", z.size(), m_local_size);
  q.resize(m_full_size);
  Eigen::Index full = 0, local = 0;
  for (std::size_t f = 0; f < m_frames.size(); ++f) {
    const ConstrainedFrame& frame = m_frames[f];
    const Eigen::Index run = frame.offset - full;
    q.segment(full, run) = z.segment(local, run);
    local += run;
    q.segment(frame.offset, full_dofs(frame)).setZero();
    q.segment<3>(frame.offset) = z.segment<3>(local);
    Eigen::Matrix3d A;
    if (frame.motion == FrameMotion::RIGID && m_infinitesimal)
      A = Eigen::Matrix3d::Identity() + kinematics::skew(z.segment<3>(local + 3));
    else if (frame.motion == FrameMotion::RIGID)
      A = kinematics::rotation_exp_matrix(z.segment<3>(local + 3)) * m_base[f];
    else
      for (int r = 0; r < 3; ++r)
        A.row(r) = z.segment<3>(local + 3 + 3 * r).transpose();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        q[linear_entry(frame, r, c)] = A(r, c);
    local += local_dofs(frame.motion);
    full = frame.offset + full_dofs(frame);
  }
  q.segment(full, m_full_size - full) = z.segment(local, m_full_size - full);
}

void FrameCoordinates::to_local(const Eigen::VectorXd& q, Eigen::VectorXd& z) const {
  FRAMESIM_CHECK(q.size() == m_full_size, "{} DOFs, expected {}", q.size(), m_full_size);
  z.resize(m_local_size);
  Eigen::Index full = 0, local = 0;
  for (std::size_t f = 0; f < m_frames.size(); ++f) {
    const ConstrainedFrame& frame = m_frames[f];
    const Eigen::Index run = frame.offset - full;
    z.segment(local, run) = q.segment(full, run);
    local += run;
    z.segment<3>(local) = q.segment<3>(frame.offset);
    const Eigen::Matrix3d A = linear_block(frame, q);
    if (frame.motion == FrameMotion::RIGID && m_infinitesimal) {
      // The skew part of A: the infinitesimal rotation closest to it.
      const Eigen::Matrix3d W = 0.5 * (A - A.transpose());
      z.segment<3>(local + 3) = Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0));
    } else if (frame.motion == FrameMotion::RIGID) {
      const Eigen::Matrix3d R = kinematics::nearest_rotation(A) * m_base[f].transpose();
      z.segment<3>(local + 3) = kinematics::rotation_log(Eigen::Quaterniond(R));
    } else {
      for (int r = 0; r < 3; ++r)
        z.segment<3>(local + 3 + 3 * r) = A.row(r).transpose();
    }
    local += local_dofs(frame.motion);
    full = frame.offset + full_dofs(frame);
  }
  z.segment(local, m_full_size - full) = q.segment(full, m_full_size - full);
}

void FrameCoordinates::rebase(const Eigen::VectorXd& q) {
  FRAMESIM_CHECK(q.size() == m_full_size, "{} DOFs, expected {}", q.size(), m_full_size);
  if (m_infinitesimal)
    return; // θ is absolute
  for (std::size_t f = 0; f < m_frames.size(); ++f)
    if (m_frames[f].motion == FrameMotion::RIGID) {
      const Eigen::Matrix3d A = linear_block(m_frames[f], q);
      FRAMESIM_CHECK(A.allFinite(), "rigid frame at DOF {} has a non-finite linear block", m_frames[f].offset);
      m_base[f] = kinematics::nearest_rotation(A);
    }
}

std::vector<std::uint8_t> FrameCoordinates::local_mask(std::span<const std::uint8_t> full,
                                                       const std::string& where) const {
  FRAMESIM_CHECK(static_cast<Eigen::Index>(full.size()) == m_full_size, "{} mask entries for {} DOFs", full.size(),
                 m_full_size);
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(m_local_size));
  Eigen::Index next = 0;
  for (const ConstrainedFrame& frame : m_frames) {
    out.insert(out.end(), full.begin() + next, full.begin() + frame.offset);
    // The DOFs the coordinates move: t and the linear block (the quadratic block is 0 whatever the mask says, so
    // fixing it, as the relaxed stiffness does for region frames, is no conflict).
    int fixed = 0;
    for (int d = 0; d < 3; ++d)
      fixed += full[static_cast<std::size_t>(frame.offset + d)] != 0 ? 1 : 0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        fixed += full[static_cast<std::size_t>(linear_entry(frame, r, c))] != 0 ? 1 : 0;
    if (fixed != 0 && fixed != 12)
      throw InputError(fmt::format("{}: the {} frame at DOF {} is fixed in part ({} of the 12 DOFs of its translation "
                                   "and linear block); a constrained frame is held whole or not at all",
                                   where, placement::frame_motion_name(frame.motion), frame.offset, fixed));
    out.insert(out.end(), static_cast<std::size_t>(local_dofs(frame.motion)), fixed != 0 ? 1 : 0);
    next = frame.offset + full_dofs(frame);
  }
  out.insert(out.end(), full.begin() + next, full.end());
  return out;
}

Eigen::SparseMatrix<double> FrameCoordinates::jacobian(const Eigen::VectorXd& z) const {
  FRAMESIM_CHECK(z.size() == m_local_size, "{} coordinates, expected {}", z.size(), m_local_size);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(m_local_size) + 27 * m_frames.size());
  Eigen::Index full = 0, local = 0;
  const auto copy_run = [&](Eigen::Index run) {
    for (Eigen::Index k = 0; k < run; ++k)
      triplets.emplace_back(full + k, local + k, 1.0);
    full += run;
    local += run;
  };
  for (std::size_t f = 0; f < m_frames.size(); ++f) {
    const ConstrainedFrame& frame = m_frames[f];
    copy_run(frame.offset - full);
    for (int k = 0; k < 3; ++k)
      triplets.emplace_back(frame.offset + k, local + k, 1.0);
    if (frame.motion == FrameMotion::RIGID && m_infinitesimal) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Matrix3d dA = kinematics::skew(Eigen::Vector3d::Unit(k));
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            triplets.emplace_back(linear_entry(frame, r, c), local + 3 + k, dA(r, c));
      }
    } else if (frame.motion == FrameMotion::RIGID) {
      const kinematics::RotationDerivatives d = kinematics::rotation_exp_derivatives(z.segment<3>(local + 3));
      for (int k = 0; k < 3; ++k) {
        const Eigen::Matrix3d dA = d.first[k] * m_base[f];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            triplets.emplace_back(linear_entry(frame, r, c), local + 3 + k, dA(r, c));
      }
    } else {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          triplets.emplace_back(linear_entry(frame, r, c), local + 3 + 3 * r + c, 1.0);
    }
    local += local_dofs(frame.motion);
    full = frame.offset + full_dofs(frame);
  }
  copy_run(m_full_size - full);
  Eigen::SparseMatrix<double> G(m_full_size, m_local_size);
  G.setFromTriplets(triplets.begin(), triplets.end()); // no duplicates: every (row, column) appears once
  return G;
}

void FrameCoordinates::add_curvature(const Eigen::VectorXd& z, const Eigen::VectorXd& full_gradient, bool project,
                                     std::vector<Eigen::Triplet<double>>& out) const {
  FRAMESIM_CHECK(z.size() == m_local_size && full_gradient.size() == m_full_size,
                 "curvature of {} coordinates with a gradient of {} entries", z.size(), full_gradient.size());
  for (std::size_t f = 0; f < m_frames.size(); ++f) {
    const ConstrainedFrame& frame = m_frames[f];
    if (frame.motion != FrameMotion::RIGID || m_infinitesimal)
      continue;
    const Eigen::Index theta = m_local_offsets[f] + 3;
    const Eigen::Matrix3d gA = linear_block(frame, full_gradient);
    const kinematics::RotationDerivatives d = kinematics::rotation_exp_derivatives(z.segment<3>(theta));
    Eigen::Matrix3d C;
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l)
        C(k, l) = gA.cwiseProduct(d.second[k][l] * m_base[f]).sum();
    if (project)
      C = core::project_psd<3>(C);
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l)
        out.emplace_back(theta + k, theta + l, C(k, l));
  }
}

} // namespace framesim::energy
