// numpy <-> ViSP conversions of the Python module, with the checks that keep a bad array from reaching the library:
// every array argument is converted to float64 (pybind11's forcecast), its shape checked, and a wrong shape raises
// ValueError naming the argument and both shapes. Values (NaN, Z <= 0) are the library's to check: it throws
// hvs::Exception naming them, which the module turns into ValueError. Arrays out are fresh float64 copies.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

namespace hvs_py {

namespace py = pybind11;

/// A float64 array in C order, converted from whatever the caller passed (lists too).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// "(2, 6)" for the shape of `a`.
std::string shapeText(const Array &a);

/// Raises ValueError "<name>: expected shape <expected>, got <shape>" unless `ok`.
void requireShape(bool ok, const Array &a, const std::string &name, const std::string &expected);

/// A (rows, cols) array as a vpMatrix; rows or cols < 0 accept any size in that dimension (at least 1).
vpMatrix toMatrix(const Array &a, const std::string &name, long rows = -1, long cols = -1);
/// A (n,) array as a vpColVector; n < 0 accepts any length >= 1.
vpColVector toColVector(const Array &a, const std::string &name, long n = -1);
/// A (4, 4) homogeneous matrix: finite, last row (0, 0, 0, 1), rotation orthonormal to 1e-6 (ViSP's own test).
vpHomogeneousMatrix toPose(const Array &a, const std::string &name);
/// An (n, 2) array as n (x, y) pairs; n < 0 accepts any n >= 1.
std::vector<std::array<double, 2>> toXY(const Array &a, const std::string &name, long n = -1);
/// An (n, 3) array as n rows of 3; n < 0 accepts any n >= 1.
std::vector<std::array<double, 3>> toRows3(const Array &a, const std::string &name, long n = -1);
/// A (k, 6, 6) array as k 6 x 6 matrices; k < 0 accepts any k >= 1.
std::vector<vpMatrix> toMatrixStack(const Array &a, const std::string &name, long k = -1);

/// A Python int as an unsigned whole number of `bits` bits (32 or 64). pybind11's own conversion of a negative int
/// raises TypeError quoting the whole signature; this raises ValueError "<name>: must be an integer in [0, 2^bits),
/// got <value>", as the rest of the package does.
std::uint64_t unsignedArg(const py::int_ &value, const std::string &name, unsigned int bits);

/// The getter of an unsigned field of C, for def_property().
template <class C, class T> auto fieldGetter(T C::*field)
{
  return [field](const C &c) { return c.*field; };
}

/// The setter of an unsigned field of C through unsignedArg() (`name` as the messages show it), for def_property():
/// a negative or too large int raises ValueError naming the field and its range.
template <class C, class T> auto unsignedSetter(T C::*field, const std::string &name)
{
  static_assert(std::is_unsigned<T>::value, "an unsigned field");
  return [field, name](C &c, const py::int_ &value) {
    c.*field = static_cast<T>(unsignedArg(value, name, 8 * sizeof(T)));
  };
}

/// Copies into a new (rows, cols) array.
py::array_t<double> fromMatrix(const vpMatrix &m);
/// Copies into a new (n,) array.
py::array_t<double> fromColVector(const vpColVector &v);
/// Copies into a new (4, 4) array.
py::array_t<double> fromPose(const vpHomogeneousMatrix &M);
/// Copies k matrices of the same shape (r, c) into a new (k, r, c) array; (0, 6, 6) when empty.
py::array_t<double> fromMatrixStack(const std::vector<vpMatrix> &ms);
/// Copies into a new (n,) array.
py::array_t<double> fromVector(const std::vector<double> &v);

} // namespace hvs_py
