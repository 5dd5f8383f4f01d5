#include "arrays.hpp"

#include <cmath>

#include <fmt/format.h>

namespace framesim::python {

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d)
    s += fmt::format("{}{}", d > 0 ? ", " : "", a.shape(d));
  if (a.ndim() == 1)
    s += ",";
  return s + ")";
}

namespace {

/// `value` as a float64 array; ValueError naming `what` when it is not numeric.
DoubleArray as_doubles(const py::handle& value, const std::string& what, const std::string& expected) {
  py::array raw;
  try {
    raw = py::array::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!raw)
    throw py::value_error(fmt::format("{}: expected an array of shape {}, got a {}", what, expected,
                                      std::string(py::str(py::type::handle_of(value).attr("__name__")))));
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(fmt::format("{}: expected a float array of shape {}, got dtype {}", what, expected,
                                      std::string(py::str(raw.dtype()))));
  return DoubleArray::ensure(raw);
}

void check_finite(const double* data, py::ssize_t n, const std::string& what) {
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(data[i]))
      throw py::value_error(fmt::format("{}: entry {} is {} (every entry must be finite)", what, i, data[i]));
}

} // namespace

std::vector<Eigen::Vector3d> points_from(const py::handle& value, const std::string& what) {
  const DoubleArray a = as_doubles(value, what, "(m, 3)");
  const bool one = a.ndim() == 1 && a.shape(0) == 3;
  if (!one && !(a.ndim() == 2 && a.shape(1) == 3))
    throw py::value_error(fmt::format("{}: expected an array of shape (m, 3), got {}", what, shape_of(a)));
  check_finite(a.data(), a.size(), what);
  const py::ssize_t m = one ? 1 : a.shape(0);
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(m));
  for (py::ssize_t i = 0; i < m; ++i)
    out[static_cast<std::size_t>(i)] = Eigen::Vector3d(a.data()[3 * i], a.data()[3 * i + 1], a.data()[3 * i + 2]);
  return out;
}

Eigen::VectorXd matrix_from(const py::handle& value, Eigen::Index rows, Eigen::Index columns, const std::string& what) {
  const std::string expected = fmt::format("({}, {})", rows, columns);
  const DoubleArray a = as_doubles(value, what, expected);
  const bool flat = a.ndim() == 1 && a.shape(0) == rows * columns;
  if (!flat && !(a.ndim() == 2 && a.shape(0) == rows && a.shape(1) == columns))
    throw py::value_error(fmt::format("{}: expected an array of shape {}, got {}", what, expected, shape_of(a)));
  check_finite(a.data(), a.size(), what);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), rows * columns);
}

py::array_t<double> points_array(std::span<const Eigen::Vector3d> points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  double* out = a.mutable_data();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c)
      out[3 * i + static_cast<std::size_t>(c)] = points[i][c];
  return a;
}

py::array_t<double> matrices_array(std::span<const Eigen::Matrix3d> matrices) {
  py::array_t<double> a({static_cast<py::ssize_t>(matrices.size()), py::ssize_t{3}, py::ssize_t{3}});
  double* out = a.mutable_data();
  for (std::size_t i = 0; i < matrices.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out[9 * i + static_cast<std::size_t>(3 * r + c)] = matrices[i](r, c);
  return a;
}

py::array_t<double> view(const double* data, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array_t<double> a(shape, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::object csr_array(const Eigen::SparseMatrix<double, Eigen::RowMajor>& matrix) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> m = matrix;
  m.makeCompressed();
  const auto nnz = static_cast<py::ssize_t>(m.nonZeros());
  py::array_t<double> data(nnz);
  py::array_t<std::int32_t> indices(nnz);
  py::array_t<std::int32_t> indptr(static_cast<py::ssize_t>(m.rows() + 1));
  std::copy(m.valuePtr(), m.valuePtr() + nnz, data.mutable_data());
  std::copy(m.innerIndexPtr(), m.innerIndexPtr() + nnz, indices.mutable_data());
  std::copy(m.outerIndexPtr(), m.outerIndexPtr() + m.rows() + 1, indptr.mutable_data());
  const py::module_ sparse = py::module_::import("scipy.sparse");
  return sparse.attr("csr_array")(py::make_tuple(data, indices, indptr),
                                  py::arg("shape") = py::make_tuple(m.rows(), m.cols()));
}

} // namespace framesim::python
