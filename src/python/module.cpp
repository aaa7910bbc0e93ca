// The compiled part of the Python package halleyvs (src/python/halleyvs/__init__.py re-exports it).
// Errors: hvs::Exception (a broken contract: the caller's) becomes ValueError, any other vpException (ViSP failing
// inside) RuntimeError, with the message; pybind11 maps std::exception to RuntimeError.
#include <pybind11/pybind11.h>

#include <visp3/core/vpException.h>

#include <halleyvs/exception.h>
#include <halleyvs/version.h>

#include "bindings.h"

PYBIND11_MODULE(_halleyvs, m)
{
  m.doc() = "halleyvs: second-order (Halley) image-based visual servoing on ViSP, numpy arrays in and out.";
  m.attr("__version__") = HALLEYVS_VERSION_STRING;
  // NOLINTNEXTLINE(performance-unnecessary-value-param): pybind11's ExceptionTranslator takes it by value.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p)
        std::rethrow_exception(p);
    } catch (const hvs::Exception &e) {
      PyErr_SetString(PyExc_ValueError, e.getStringMessage().c_str());
    } catch (const vpException &e) {
      PyErr_SetString(PyExc_RuntimeError, e.getStringMessage().c_str());
    }
  });
  hvs_py::bindFeatures(m);
  hvs_py::bindLaws(m);
  hvs_py::bindServo(m);
  hvs_py::bindReachTask(m);
  hvs_py::bindPose(m);
  hvs_py::bindSimulation(m);
  hvs_py::bindDotTracker(m);
}
