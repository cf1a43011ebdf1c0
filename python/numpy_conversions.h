#pragma once
// Eigen vectors and matrices of the plant (plant/types.h) to and from numpy arrays, copying:
// a DofVector has a fixed capacity of kMaxDof entries, and a Python caller must never hold a
// view into a C++ temporary.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

#include "plant/types.h"

namespace uvms::python {

/// A 1-D float64 array holding v.
template <typename Vector>
pybind11::array_t<double> ToNumpy(const Vector& v) {
  pybind11::array_t<double> out(static_cast<pybind11::ssize_t>(v.size()));
  double* data = out.mutable_data();
  for (Eigen::Index i = 0; i < v.size(); ++i) data[i] = v[i];
  return out;
}

/// A 2-D float64 array (rows x cols, C order) holding m.
template <typename Matrix>
pybind11::array_t<double> MatrixToNumpy(const Matrix& m) {
  pybind11::array_t<double> out(
      {static_cast<pybind11::ssize_t>(m.rows()), static_cast<pybind11::ssize_t>(m.cols())});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) view(r, c) = m(r, c);
  }
  return out;
}

/// `object` (any sequence of numbers numpy takes) as a DofVector of `size` entries; throws
/// std::invalid_argument "<what> N values: expected <size>" (a ValueError in Python) for another
/// shape, or for entries that are not numbers.
inline DofVector FromNumpy(const pybind11::handle& object, int size, const std::string& what) {
  // ensure() returns an empty array, the Python error cleared, for what numpy cannot convert.
  const auto array =
      pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>::ensure(
          object);
  if (!array) {
    throw std::invalid_argument(what + " " + pybind11::repr(object).cast<std::string>() +
                                ": expected " + std::to_string(size) + " numbers");
  }
  if (array.ndim() != 1 || array.shape(0) != size) {
    std::string shape;
    for (pybind11::ssize_t d = 0; d < array.ndim(); ++d) {
      shape += (d ? " x " : "") + std::to_string(array.shape(d));
    }
    throw std::invalid_argument(what + " an array of shape " + (shape.empty() ? "()" : shape) +
                                ": expected " + std::to_string(size) + " numbers");
  }
  if (size > kMaxDof) throw std::invalid_argument(what + ": more than kMaxDof entries");
  DofVector v(size);
  for (int i = 0; i < size; ++i) v[i] = array.at(i);
  return v;
}

}  // namespace uvms::python
