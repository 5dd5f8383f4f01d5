#pragma once
/// NumPy conversions of the Python module: shape-checked inputs (ValueError naming the argument and the shape it
/// needs), zero-copy views of C++ storage where the layout allows, and SciPy sparse arrays.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace framesim::python {

namespace py = pybind11;

/// A float64 array of any layout (converted, copied only when it is not already float64 C-contiguous).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The shape of `a` as "(2, 3)".
std::string shape_of(const py::array& a);

/// `value` as an (m, 3) float64 array of points, metres; also accepts one point of shape (3,) (m = 1).
/// ValueError "<what>: expected an array of shape (m, 3), got (…)" otherwise, and for non-finite entries.
std::vector<Eigen::Vector3d> points_from(const py::handle& value, const std::string& what);

/// `value` as a float64 vector of exactly `rows` × `columns` entries, given as an array of shape (rows, columns)
/// or (rows·columns,). ValueError naming `what` and the expected shape otherwise (and for non-finite entries).
Eigen::VectorXd matrix_from(const py::handle& value, Eigen::Index rows, Eigen::Index columns, const std::string& what);

/// Points as a new (m, 3) array.
py::array_t<double> points_array(std::span<const Eigen::Vector3d> points);
/// 3×3 matrices as a new (m, 3, 3) array, [i, r, c] = M_i(r, c).
py::array_t<double> matrices_array(std::span<const Eigen::Matrix3d> matrices);

/// A read-only view of `size` doubles at `data` with `shape` (C order), kept alive by `owner`: no copy.
py::array_t<double> view(const double* data, std::vector<py::ssize_t> shape, py::handle owner);

/// A per-voxel vector (x fastest) as a read-only (nx, ny, nz) view indexed [i, j, k], kept alive by `owner`.
template <class T>
py::array_t<T> voxel_view(const std::vector<T>& values, const Eigen::Vector3i& dims, py::handle owner) {
  const auto s = static_cast<py::ssize_t>(sizeof(T));
  py::array_t<T> a(
      {static_cast<py::ssize_t>(dims.x()), static_cast<py::ssize_t>(dims.y()), static_cast<py::ssize_t>(dims.z())},
      {s, s * dims.x(), s * dims.x() * dims.y()}, values.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// `matrix` as a scipy.sparse.csr_array (copies).
py::object csr_array(const Eigen::SparseMatrix<double, Eigen::RowMajor>& matrix);

} // namespace framesim::python
