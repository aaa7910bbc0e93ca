#include "convert.h"

#include <algorithm>
#include <cmath>

#include <halleyvs/excerpt.h>

namespace hvs_py {

std::string shapeText(const Array &a)
{
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d)
    s += (d ? ", " : "") + std::to_string(a.shape(d));
  if (a.ndim() == 1)
    s += ",";
  return s + ")";
}

void requireShape(bool ok, const Array &a, const std::string &name, const std::string &expected)
{
  if (!ok)
    throw py::value_error(name + ": expected shape " + expected + ", got " + shapeText(a));
}

namespace {
std::string dim(long n, const char *letter)
{
  return n < 0 ? std::string(letter) : std::to_string(n);
}
bool fits(py::ssize_t got, long want)
{
  return want < 0 ? got >= 1 : got == want;
}
} // namespace

std::uint64_t unsignedArg(const py::int_ &value, const std::string &name, unsigned int bits)
{
  const auto fail = [&]() {
    throw py::value_error(name + ": must be an integer in [0, 2^" + std::to_string(bits) + "), got " +
                          hvs::excerpt(std::string(py::repr(value))));
  };
  if (PyObject_RichCompareBool(value.ptr(), py::int_(0).ptr(), Py_LT) == 1)
    fail();
  const unsigned long long v = PyLong_AsUnsignedLongLong(value.ptr());
  if (PyErr_Occurred() != nullptr) { // larger than 2^64 - 1
    PyErr_Clear();
    fail();
  }
  if (bits < 64 && v >> bits != 0)
    fail();
  return v;
}

vpMatrix toMatrix(const Array &a, const std::string &name, long rows, long cols)
{
  requireShape(a.ndim() == 2 && fits(a.shape(0), rows) && fits(a.shape(1), cols), a, name,
               "(" + dim(rows, "m") + ", " + dim(cols, "n") + ")");
  vpMatrix m(static_cast<unsigned int>(a.shape(0)), static_cast<unsigned int>(a.shape(1)));
  const double *p = a.data();
  for (unsigned int i = 0; i < m.getRows(); ++i)
    for (unsigned int j = 0; j < m.getCols(); ++j)
      m[i][j] = *p++;
  return m;
}

vpColVector toColVector(const Array &a, const std::string &name, long n)
{
  requireShape(a.ndim() == 1 && fits(a.shape(0), n), a, name, "(" + dim(n, "n") + ",)");
  vpColVector v(static_cast<unsigned int>(a.shape(0)));
  for (unsigned int i = 0; i < v.size(); ++i)
    v[i] = a.data()[i];
  return v;
}

vpHomogeneousMatrix toPose(const Array &a, const std::string &name)
{
  requireShape(a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4, a, name, "(4, 4)");
  vpHomogeneousMatrix M;
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j) {
      const double x = a.data()[4 * i + j];
      if (!std::isfinite(x))
        throw py::value_error(name + ": entry (" + std::to_string(i) + ", " + std::to_string(j) + ") is " +
                              std::to_string(x) + ", expected a finite number");
      M[i][j] = x;
    }
  if (M[3][0] != 0.0 || M[3][1] != 0.0 || M[3][2] != 0.0 || M[3][3] != 1.0)
    throw py::value_error(name + ": the last row must be (0, 0, 0, 1)");
  if (!M.isAnHomogeneousMatrix())
    throw py::value_error(name + ": the upper-left 3 x 3 block is not a rotation (orthonormal, determinant 1)");
  return M;
}

std::vector<std::array<double, 2>> toXY(const Array &a, const std::string &name, long n)
{
  requireShape(a.ndim() == 2 && fits(a.shape(0), n) && a.shape(1) == 2, a, name, "(" + dim(n, "N") + ", 2)");
  std::vector<std::array<double, 2>> out(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {a.data()[2 * i], a.data()[2 * i + 1]};
  return out;
}

std::vector<std::array<double, 3>> toRows3(const Array &a, const std::string &name, long n)
{
  requireShape(a.ndim() == 2 && fits(a.shape(0), n) && a.shape(1) == 3, a, name, "(" + dim(n, "N") + ", 3)");
  std::vector<std::array<double, 3>> out(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {a.data()[3 * i], a.data()[3 * i + 1], a.data()[3 * i + 2]};
  return out;
}

std::vector<vpMatrix> toMatrixStack(const Array &a, const std::string &name, long k)
{
  requireShape(a.ndim() == 3 && fits(a.shape(0), k) && a.shape(1) == 6 && a.shape(2) == 6, a, name,
               "(" + dim(k, "k") + ", 6, 6)");
  std::vector<vpMatrix> out(static_cast<std::size_t>(a.shape(0)), vpMatrix(6, 6));
  const double *p = a.data();
  for (vpMatrix &m : out)
    for (unsigned int i = 0; i < 6; ++i)
      for (unsigned int j = 0; j < 6; ++j)
        m[i][j] = *p++;
  return out;
}

py::array_t<double> fromMatrix(const vpMatrix &m)
{
  py::array_t<double> a({static_cast<py::ssize_t>(m.getRows()), static_cast<py::ssize_t>(m.getCols())});
  double *p = a.mutable_data();
  for (unsigned int i = 0; i < m.getRows(); ++i)
    for (unsigned int j = 0; j < m.getCols(); ++j)
      *p++ = m[i][j];
  return a;
}

py::array_t<double> fromColVector(const vpColVector &v)
{
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (unsigned int i = 0; i < v.size(); ++i)
    a.mutable_data()[i] = v[i];
  return a;
}

py::array_t<double> fromPose(const vpHomogeneousMatrix &M)
{
  py::array_t<double> a({4, 4});
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      a.mutable_data()[4 * i + j] = M[i][j];
  return a;
}

py::array_t<double> fromMatrixStack(const std::vector<vpMatrix> &ms)
{
  const py::ssize_t r = ms.empty() ? 6 : ms.front().getRows(), c = ms.empty() ? 6 : ms.front().getCols();
  py::array_t<double> a({static_cast<py::ssize_t>(ms.size()), r, c});
  double *p = a.mutable_data();
  for (const vpMatrix &m : ms)
    for (unsigned int i = 0; i < m.getRows(); ++i)
      for (unsigned int j = 0; j < m.getCols(); ++j)
        *p++ = m[i][j];
  return a;
}

py::array_t<double> fromVector(const std::vector<double> &v)
{
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

} // namespace hvs_py
