#include "framesim/fem/fem_discretization.hpp"

#include <limits>

#include <Eigen/LU>

#include "framesim/core/error.hpp"
#include "framesim/fem/gauss_rule.hpp"
#include "framesim/fem/hex20_element.hpp"

namespace framesim::fem {

namespace {

// The isoparametric map of one element at one point: x(ξ), det J and the node influences.
struct ElementEvaluation {
  Eigen::Vector3d position;
  double det_jacobian = 0.0;
  std::vector<shape_functions::Influence> influences;
};

ElementEvaluation evaluate_element(const HexMesh& mesh, std::int32_t e, const Eigen::Vector3d& xi) {
  const auto ue = static_cast<std::size_t>(e);
  const std::array<std::int32_t, HEX20_NODES>& element = mesh.elements[ue];
  const Eigen::Vector3d& origin = mesh.element_origin[ue];
  // Node positions relative to the element's corner: J = Σ x_a ∂N_a/∂ξ without cancellation against |origin|.
  Eigen::Matrix<double, HEX20_NODES, 3> x;
  for (int a = 0; a < HEX20_NODES; ++a)
    x.row(a) = (mesh.nodes[static_cast<std::size_t>(element[static_cast<std::size_t>(a)])] - origin).transpose();
  const Eigen::Matrix<double, HEX20_NODES, 1> n = hex20_shape_functions(xi);
  const Eigen::Matrix<double, HEX20_NODES, 3> dn = hex20_shape_gradients(xi);
  const Eigen::Matrix3d jacobian = x.transpose() * dn; // J_ij = ∂x_i/∂ξ_j
  ElementEvaluation out;
  out.position = origin + x.transpose() * n;
  out.det_jacobian = jacobian.determinant();
  FRAMESIM_CHECK(out.det_jacobian > 0.0, "element {} has det J = {} at ξ = ({}, {}, {})", e, out.det_jacobian, xi.x(),
                 xi.y(), xi.z());
  // Row a of dn·J⁻¹ is (J⁻ᵀ ∂N_a/∂ξᵀ)ᵀ = ∇N_aᵀ.
  const Eigen::Matrix<double, HEX20_NODES, 3> gradients = dn * jacobian.inverse();
  out.influences.resize(HEX20_NODES);
  for (int a = 0; a < HEX20_NODES; ++a) {
    shape_functions::Influence& f = out.influences[static_cast<std::size_t>(a)];
    f.frame = element[static_cast<std::size_t>(a)];
    f.weight = n[a];
    f.gradient = gradients.row(a).transpose();
  }
  return out;
}

void check_same_grid(const HexMesh& mesh, const material::MaterialImage& material) {
  FRAMESIM_CHECK(mesh.grid.dims == material.grid.dims && mesh.grid.spacing == material.grid.spacing &&
                     mesh.grid.origin == material.grid.origin,
                 "the mesh was not built from this material image (different grids)");
}

} // namespace

std::vector<shape_functions::Influence> fem_point_influences(const HexMesh& mesh, const ElementPoint& point) {
  FRAMESIM_CHECK(point.element >= 0 && point.element < mesh.element_count(), "element {} out of range [0, {})",
                 point.element, mesh.element_count());
  return evaluate_element(mesh, point.element, point.xi).influences;
}

quadrature::Samples gauss_samples(const HexMesh& mesh, const material::MaterialImage& material, int gauss_points) {
  check_same_grid(mesh, material);
  const HexGaussRule rule = hex_gauss_rule(gauss_points);
  const auto per_element = static_cast<std::int64_t>(rule.points.size());
  FRAMESIM_CHECK(per_element * mesh.element_count() <= std::numeric_limits<std::int32_t>::max(),
                 "{} Gauss points overflow int32", per_element * mesh.element_count());
  quadrature::Samples out;
  out.mode = quadrature::SampleMode::VOXEL;
  out.grid = mesh.grid;
  out.samples.reserve(static_cast<std::size_t>(per_element * mesh.element_count()));
  for (std::int32_t e = 0; e < mesh.element_count(); ++e) {
    const std::int64_t v = mesh.element_voxel[static_cast<std::size_t>(e)];
    const auto u = static_cast<std::size_t>(v);
    for (std::size_t g = 0; g < rule.points.size(); ++g) {
      ElementEvaluation point = evaluate_element(mesh, e, rule.points[g]);
      quadrature::Sample s;
      s.position = point.position;
      s.volume = rule.weights[g] * point.det_jacobian;
      s.youngs_modulus = material.youngs_modulus[u];
      s.poisson_ratio = material.poisson_ratio[u];
      s.density = material.density[u];
      s.label = material.label[u];
      s.influences = std::move(point.influences);
      s.voxel = v;
      s.voxel_count = 1;
      out.samples.push_back(std::move(s));
    }
  }
  out.voxel_sample.assign(static_cast<std::size_t>(mesh.grid.voxel_count()), -1);
  for (std::size_t v = 0; v < out.voxel_sample.size(); ++v) {
    const std::int32_t first = mesh.voxel_first_element[v];
    if (first >= 0)
      out.voxel_sample[v] = static_cast<std::int32_t>(first * per_element);
  }
  out.region_count = static_cast<int>(out.samples.size());
  return out;
}

energy::MassPoints fem_mass_points(const HexMesh& mesh, const material::MaterialImage& material, int gauss_points) {
  check_same_grid(mesh, material);
  const HexGaussRule rule = hex_gauss_rule(gauss_points);
  energy::MassPoints out;
  const std::size_t count = rule.points.size() * static_cast<std::size_t>(mesh.element_count());
  out.points.reserve(count);
  out.masses.reserve(count);
  out.volumes.reserve(count);
  out.voxels.reserve(count);
  for (std::int32_t e = 0; e < mesh.element_count(); ++e) {
    const std::int64_t v = mesh.element_voxel[static_cast<std::size_t>(e)];
    const double density = material.density[static_cast<std::size_t>(v)];
    for (std::size_t g = 0; g < rule.points.size(); ++g) {
      ElementEvaluation point = evaluate_element(mesh, e, rule.points[g]);
      const double volume = rule.weights[g] * point.det_jacobian;
      out.points.push_back({point.position, std::move(point.influences)});
      out.masses.push_back(density * volume);
      out.volumes.push_back(volume);
      out.voxels.push_back(v);
    }
  }
  return out;
}

std::vector<std::int64_t> boundary_face_voxels(const material::MaterialImage& material, int axis, int sign,
                                               const Eigen::AlignedBox3d& box) {
  FRAMESIM_CHECK(axis >= 0 && axis < 3, "axis {} is not 0, 1 or 2", axis);
  FRAMESIM_CHECK(sign == 1 || sign == -1, "sign {} is not +1 or -1", sign);
  const geometry::VoxelGrid& grid = material.grid;
  Eigen::Vector3i step = Eigen::Vector3i::Zero();
  step[axis] = sign;
  std::vector<std::int64_t> out;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    if (!material.inside[static_cast<std::size_t>(v)])
      continue;
    const Eigen::Vector3i across = grid.coords(v) + step;
    if (grid.contains(across) && material.inside[static_cast<std::size_t>(grid.index(across))])
      continue;
    Eigen::Vector3d face_centre = grid.centre(v);
    face_centre[axis] += 0.5 * sign * grid.spacing[axis];
    if (box.contains(face_centre))
      out.push_back(v);
  }
  return out;
}

FacePoints boundary_face_points(const HexMesh& mesh, const material::MaterialImage& material, int axis, int sign,
                                const Eigen::AlignedBox3d& box, int gauss_points) {
  check_same_grid(mesh, material);
  const QuadGaussRule rule = quad_gauss_rule(gauss_points);
  const int s = mesh.subdivision;
  const int t1 = (axis + 1) % 3; // the face's tangential axes
  const int t2 = (axis + 2) % 3;
  // Area of an element face over the reference square's area 4.
  const double face_jacobian = 0.25 * mesh.element_size[t1] * mesh.element_size[t2];
  FacePoints out;
  for (const std::int64_t v : boundary_face_voxels(material, axis, sign, box)) {
    const std::int32_t first = mesh.voxel_first_element[static_cast<std::size_t>(v)];
    Eigen::Vector3i sub = Eigen::Vector3i::Zero();
    sub[axis] = sign > 0 ? s - 1 : 0;
    for (int b = 0; b < s; ++b)
      for (int a = 0; a < s; ++a) {
        sub[t1] = a;
        sub[t2] = b;
        const std::int32_t e = first + sub.x() + s * (sub.y() + s * sub.z());
        for (std::size_t g = 0; g < rule.points.size(); ++g) {
          Eigen::Vector3d xi;
          xi[axis] = sign;
          xi[t1] = rule.points[g].x();
          xi[t2] = rule.points[g].y();
          ElementEvaluation point = evaluate_element(mesh, e, xi);
          out.points.push_back({point.position, std::move(point.influences)});
          out.areas.push_back(rule.weights[g] * face_jacobian);
        }
      }
  }
  return out;
}

} // namespace framesim::fem
