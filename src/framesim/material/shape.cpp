#include "framesim/material/shape.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/geometry/winding_number.hpp"

namespace framesim::material {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

} // namespace

bool Shape::contains(const Eigen::Vector3d& p) const {
  return std::visit(
      Overloaded{
          [&](const Box& s) { return (p.array() >= s.min.array()).all() && (p.array() <= s.max.array()).all(); },
          [&](const Sphere& s) { return (p - s.centre).squaredNorm() <= s.radius * s.radius; },
          [&](const Cylinder& s) {
            const Eigen::Vector3d axis = s.b - s.a;
            const double length2 = axis.squaredNorm();
            const double t = (p - s.a).dot(axis) / length2;
            if (t < 0.0 || t > 1.0)
              return false;
            return (p - (s.a + t * axis)).squaredNorm() <= s.radius * s.radius;
          },
          [&](const MeshSolid& s) { return geometry::winding_number(*s.mesh, p) >= 0.5; },
      },
      m_shape);
}

Eigen::AlignedBox3d Shape::bounding_box() const {
  return std::visit(Overloaded{
                        [](const Box& s) { return Eigen::AlignedBox3d(s.min, s.max); },
                        [](const Sphere& s) {
                          const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.radius);
                          return Eigen::AlignedBox3d(s.centre - r, s.centre + r);
                        },
                        [](const Cylinder& s) {
                          // The end disks bound the solid; a disk of radius r with unit normal n extends
                          // r·sqrt(1 − n_k²) along axis k.
                          const Eigen::Vector3d n = (s.b - s.a).normalized();
                          Eigen::Vector3d extent;
                          for (int k = 0; k < 3; ++k)
                            extent[k] = s.radius * std::sqrt(std::max(0.0, 1.0 - n[k] * n[k]));
                          return Eigen::AlignedBox3d(s.a.cwiseMin(s.b) - extent, s.a.cwiseMax(s.b) + extent);
                        },
                        [](const MeshSolid& s) { return s.mesh->bounds(); },
                    },
                    m_shape);
}

std::string_view Shape::type_name() const {
  return std::visit(Overloaded{
                        [](const Box&) { return std::string_view("box"); },
                        [](const Sphere&) { return std::string_view("sphere"); },
                        [](const Cylinder&) { return std::string_view("cylinder"); },
                        [](const MeshSolid&) { return std::string_view("mesh"); },
                    },
                    m_shape);
}

} // namespace framesim::material
